add_executable(vsgrasp-teach-grasp main.cpp)
target_link_libraries(vsgrasp-teach-grasp PRIVATE vsgrasp_servo vsgrasp_sim_scenario vsgrasp_lcm CLI11::CLI11)
