add_executable(vsgrasp-grasp main.cpp)
target_link_libraries(vsgrasp-grasp PRIVATE vsgrasp_sim_scenario vsgrasp_lcm CLI11::CLI11)
