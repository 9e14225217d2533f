# Headless OpenGL renderer (EGL surfaceless on Mesa) and the camera's view of the lab.
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
find_library(OPENGL_LIB OpenGL REQUIRED)
add_library(vsgrasp_sim_render src/gl_renderer.cpp src/textures.cpp src/camera_effects.cpp src/scene_renderer.cpp)
target_include_directories(vsgrasp_sim_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(vsgrasp_sim_render SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(vsgrasp_sim_render PUBLIC vsgrasp_sim_physics vsgrasp_common Eigen3::Eigen ${OpenCV_LIBS}
  PRIVATE PkgConfig::EGL ${OPENGL_LIB})
