add_subdirectory(camera)
add_subdirectory(hand_tracker)
