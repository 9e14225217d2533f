# The checked decode of every LCM type (vsgrasp's and libbot2's bot_procman):
# the generated headers and nothing else, so that the fuzz targets and any
# process link it without ViSP or OpenCV.
add_library(vsgrasp_checked_decode
  src/checked_decode.cpp
  src/checked_decode_vsgrasp.cpp
  src/checked_decode_procman.cpp)
target_include_directories(vsgrasp_checked_decode PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(vsgrasp_checked_decode PRIVATE vsgrasp_lcmtypes bot_procman_lcmtypes)
