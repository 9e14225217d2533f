# Readers of the configuration and model files: the config tree (YAML / XML
# with file:line errors), ViSP .cao CAD models, the hand's marker plate layout.
add_library(vsgrasp_files src/config.cpp src/cao_file.cpp src/hand_plate_layout.cpp)
target_include_directories(vsgrasp_files PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(vsgrasp_files PUBLIC Eigen3::Eigen PRIVATE yaml-cpp PkgConfig::TINYXML2)
