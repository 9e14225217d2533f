add_executable(vsgrasp-make-hand-model main.cpp)
target_link_libraries(vsgrasp-make-hand-model PRIVATE CLI11::CLI11 vsgrasp_hand_tracker vsgrasp_robot_model)
