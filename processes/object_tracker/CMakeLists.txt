add_library(vsgrasp_object_tracker src/model_files.cpp src/object_tracker.cpp src/keypoint_initialiser.cpp
  src/keypoint_file.cpp src/far_fix.cpp src/far_texture.cpp)
# The hand mask: the hand's silhouette from the robot model, and the hand pose of each image.
target_sources(vsgrasp_object_tracker PRIVATE src/hand_silhouette.cpp src/hand_pose_match.cpp)
# The camera's motion between images from the head's and the base's joints (the box's pose predicted through it).
target_sources(vsgrasp_object_tracker PRIVATE src/head_motion_prediction.cpp)
# The drift correction: the keypoints' pose every so many frames (keypoint_anchor.hpp).
target_sources(vsgrasp_object_tracker PRIVATE src/keypoint_anchor.cpp)
# The box's keypoint learning data is made at build time (tools/learn_box, target
# vsgrasp_box_keypoints) into the build tree's generated models folder
# (cmake/install.cmake names it in vsgrasp-data-paths.txt, and installs the file
# with the models); object::box_keypoints_path() finds it at run time.
set(VSGRASP_BOX_KEYPOINTS ${CMAKE_BINARY_DIR}/models/box_keypoints.bin CACHE INTERNAL "the box's keypoint learning data")
target_include_directories(vsgrasp_object_tracker PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(vsgrasp_object_tracker PUBLIC vsgrasp_lcmtypes vsgrasp_robot_model ${OpenCV_LIBS} ${VISP_LIBRARIES}
  PRIVATE vsgrasp_vision vsgrasp_files vsgrasp_base)
add_executable(vsgrasp-object-tracker src/main.cpp)
target_link_libraries(vsgrasp-object-tracker PRIVATE vsgrasp_object_tracker vsgrasp_camera vsgrasp_image_loop vsgrasp_lcm
  vsgrasp_vision vsgrasp_files)
add_dependencies(vsgrasp-object-tracker vsgrasp_box_keypoints)  # its default --keypoints
