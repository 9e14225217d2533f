add_executable(vsgrasp-grasp main.cpp)
target_link_libraries(vsgrasp-grasp PRIVATE vsgrasp_sim_physics vsgrasp_common CLI11::CLI11)
