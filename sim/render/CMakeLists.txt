# Headless OpenGL renderer (EGL surfaceless on Mesa), the simulator's
# textures and the camera's lens and sensor effects. No physics.
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
find_library(OPENGL_LIB OpenGL REQUIRED)
add_library(vsgrasp_sim_render src/gl_renderer.cpp src/textures.cpp src/camera_effects.cpp)
target_include_directories(vsgrasp_sim_render PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_include_directories(vsgrasp_sim_render SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(vsgrasp_sim_render PUBLIC vsgrasp_files Eigen3::Eigen opencv_core
  PRIVATE opencv_imgproc opencv_calib3d opencv_objdetect PkgConfig::EGL ${OPENGL_LIB})
