# Logging, the SIGINT / SIGTERM flag, the wall / sim clock and where a
# program finds its data files (data_paths): the standard library only, so
# that anything can link it.
add_library(vsgrasp_base src/log.cpp src/shutdown.cpp src/clock.cpp src/data_paths.cpp)
target_include_directories(vsgrasp_base PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(vsgrasp_base PUBLIC Threads::Threads)
