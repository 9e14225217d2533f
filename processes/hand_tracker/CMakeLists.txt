add_library(vsgrasp_hand_tracker
  src/roundel_detector.cpp
  src/plate_pose.cpp
  src/plate_layout_fit.cpp
  src/plate_detector.cpp
  src/roundel_plate_detector.cpp
  src/qr_plate_detector.cpp
  src/dot2_plate_detector.cpp
  src/hand_tracker.cpp
  src/hand_cad_model.cpp
  src/hand_pose_prediction.cpp
  src/hand_edge_search.cpp
  src/fused_hand_detector.cpp
  src/mbt_hand_detector.cpp)
target_include_directories(vsgrasp_hand_tracker PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(vsgrasp_hand_tracker PUBLIC vsgrasp_files vsgrasp_lcmtypes vsgrasp_robot_model ${OpenCV_LIBS} ${VISP_LIBRARIES}
  PRIVATE vsgrasp_vision vsgrasp_base)
add_executable(vsgrasp-hand-tracker src/main.cpp)
target_link_libraries(vsgrasp-hand-tracker PRIVATE vsgrasp_hand_tracker vsgrasp_camera vsgrasp_image_loop vsgrasp_lcm vsgrasp_vision)
