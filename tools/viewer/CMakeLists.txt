# vsgrasp-viewer: the camera image with the poses, the desired hand frame and
# the servo state drawn on the image they belong to.
add_library(vsgrasp_viewer
  src/cao_model.cpp
  src/projector.cpp
  src/frame_pairing.cpp
  src/status_panel.cpp
  src/overlay.cpp
  src/frame_sinks.cpp
  src/viewer_inputs.cpp)
target_include_directories(vsgrasp_viewer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vsgrasp_viewer PUBLIC vsgrasp_lcm vsgrasp_lcmtypes ${OpenCV_LIBS} ${VISP_LIBRARIES}
  PRIVATE vsgrasp_vision vsgrasp_files vsgrasp_base fmt::fmt)
add_executable(vsgrasp-viewer src/main.cpp)
target_link_libraries(vsgrasp-viewer PRIVATE vsgrasp_viewer vsgrasp_grasp_offset vsgrasp_files CLI11::CLI11)
