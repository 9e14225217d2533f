add_subdirectory(robot_model)
add_subdirectory(physics)
add_subdirectory(render)
add_subdirectory(app)
