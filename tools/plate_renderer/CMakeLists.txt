# The hand's marker plate rendered on its own (OpenCV warps, not the simulator's
# OpenGL): the hand-robustness bench's and the plate-ambiguity test's frames.
add_library(vsgrasp_plate_renderer STATIC src/plate_renderer.cpp)
target_include_directories(vsgrasp_plate_renderer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vsgrasp_plate_renderer PUBLIC vsgrasp_files ${OpenCV_LIBS} ${VISP_LIBRARIES} PRIVATE vsgrasp_vision)
