# vsgrasp-hostile: hostile LCM datagrams for every channel of the contract
# (issue 11), and the report of the processes that receive them.
add_library(vsgrasp_hostile src/battery.cpp)
target_include_directories(vsgrasp_hostile PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vsgrasp_hostile PUBLIC vsgrasp_lcmtypes bot_procman_lcmtypes)

add_executable(vsgrasp-hostile src/main.cpp src/process_report.cpp)
target_link_libraries(vsgrasp-hostile PRIVATE vsgrasp_hostile vsgrasp_lcm vsgrasp_process vsgrasp_report CLI11::CLI11)
