add_subdirectory(camera)
add_subdirectory(hand_tracker)
add_subdirectory(object_tracker)
add_subdirectory(servo)
