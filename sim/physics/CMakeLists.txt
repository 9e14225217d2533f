# Bullet physics of the simulated lab (double precision Bullet from Debian).
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
add_library(vsgrasp_sim_physics
  src/bullet_robot.cpp
  src/scenario.cpp
  src/sim_world.cpp)
target_include_directories(vsgrasp_sim_physics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vsgrasp_sim_physics PUBLIC vsgrasp_robot_model vsgrasp_lcmtypes PkgConfig::BULLET PkgConfig::URDFDOM)
