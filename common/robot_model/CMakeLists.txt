# Nominal kinematic model from the URDF (urdfdom + Eigen): joint limits,
# forward kinematics, Jacobians, IK. The servo's model and the simulator's
# URDF; neither owns it. urdfdom is public: urdf_pose.hpp and
# RobotModel::urdf() hand out its types.
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
add_library(vsgrasp_robot_model src/robot_model.cpp src/inverse_kinematics.cpp)
target_include_directories(vsgrasp_robot_model PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(vsgrasp_robot_model PUBLIC Eigen3::Eigen PkgConfig::URDFDOM PRIVATE PkgConfig::TINYXML2)
