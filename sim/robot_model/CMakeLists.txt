# Nominal kinematic model from the URDF (urdfdom + Eigen), shared by the
# simulator and the servo.
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
add_library(vsgrasp_robot_model src/robot_model.cpp src/inverse_kinematics.cpp)
target_include_directories(vsgrasp_robot_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vsgrasp_robot_model PUBLIC Eigen3::Eigen PRIVATE PkgConfig::URDFDOM PkgConfig::TINYXML2)
