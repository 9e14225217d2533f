# The trackers' loop: the newest CAMERA_BOTTOM image (older ones dropped) with
# its camera_info, handed to the tracker one at a time. LCM only.
add_library(vsgrasp_image_loop src/newest_image_loop.cpp)
target_include_directories(vsgrasp_image_loop PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(vsgrasp_image_loop PUBLIC vsgrasp_lcm vsgrasp_lcmtypes)
