# vsgrasp-lcm-relay: user-space network faults (drop, delay, duplicate,
# reorder) between a robot-side and a computer-side LCM URL. Plain logic in
# the library (tested directly), LCM only in main.cpp.
add_library(vsgrasp_lcm_relay
  src/channel_pattern.cpp
  src/fault_spec.cpp
  src/fault_model.cpp
  src/delay_queue.cpp
  src/relay_routes.cpp
  src/relay_stats.cpp
  src/relay.cpp)
target_include_directories(vsgrasp_lcm_relay PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vsgrasp_lcm_relay PRIVATE vsgrasp_report)

add_executable(vsgrasp-lcm-relay src/main.cpp)
target_link_libraries(vsgrasp-lcm-relay PRIVATE vsgrasp_lcm_relay vsgrasp_lcm CLI11::CLI11)
