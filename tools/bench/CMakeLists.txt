add_executable(vsgrasp-hand-bench hand_bench.cpp)
target_link_libraries(vsgrasp-hand-bench PRIVATE vsgrasp_hand_tracker vsgrasp_sim_app vsgrasp_vision vsgrasp_base vsgrasp_report
  CLI11::CLI11)
add_executable(vsgrasp-object-bench object_bench.cpp)
target_link_libraries(vsgrasp-object-bench PRIVATE vsgrasp_object_tracker vsgrasp_sim_app vsgrasp_vision vsgrasp_base
  vsgrasp_report CLI11::CLI11)
add_dependencies(vsgrasp-object-bench vsgrasp_box_keypoints)
# The hand tracker against wrong poses on renders of its own (tools/plate_renderer, not the simulator's).
add_executable(vsgrasp-hand-robustness-bench hand_robustness_bench.cpp)
target_link_libraries(vsgrasp-hand-robustness-bench PRIVATE vsgrasp_plate_renderer vsgrasp_hand_tracker vsgrasp_vision
  vsgrasp_base vsgrasp_process vsgrasp_report fmt::fmt CLI11::CLI11 Threads::Threads)

add_executable(vsgrasp-lcm-load-bench lcm_load_bench.cpp)
target_link_libraries(vsgrasp-lcm-load-bench PRIVATE vsgrasp_lcm vsgrasp_vision vsgrasp_netns_pair vsgrasp_process
  vsgrasp_report CLI11::CLI11)
