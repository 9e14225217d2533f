# Logging, the SIGINT / SIGTERM flag and the wall / sim clock: the standard
# library only, so that anything can link it.
add_library(vsgrasp_base src/log.cpp src/shutdown.cpp src/clock.cpp)
target_include_directories(vsgrasp_base PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vsgrasp_base PUBLIC Threads::Threads)
