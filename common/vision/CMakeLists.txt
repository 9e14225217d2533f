# Messages <-> ViSP / OpenCV / Eigen: image_t <-> cv::Mat <-> vpImage, pose_t
# <-> vpHomogeneousMatrix / Eigen, camera_info_t <-> vpCameraParameters / K, D,
# and the camera calibration files (OpenCV's YAML / XML, ViSP's XML). The only
# common library with ViSP and OpenCV in its headers.
add_library(vsgrasp_vision src/image_convert.cpp src/pose_convert.cpp src/camera_model.cpp src/calibration_file.cpp
  src/ellipse_of_points.cpp)
target_include_directories(vsgrasp_vision PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_include_directories(vsgrasp_vision SYSTEM PUBLIC ${VISP_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})
target_link_libraries(vsgrasp_vision PUBLIC vsgrasp_lcmtypes visp_core opencv_core Eigen3::Eigen
  PRIVATE vsgrasp_files opencv_imgproc opencv_imgcodecs)
