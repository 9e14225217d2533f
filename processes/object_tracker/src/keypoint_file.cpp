#include "vsgrasp/object_tracker/keypoint_file.hpp"

namespace vsgrasp::object {

// VSGRASP_BOX_KEYPOINTS: set by processes/object_tracker/CMakeLists.txt.
std::string box_keypoints_path() { return VSGRASP_BOX_KEYPOINTS; }

}  // namespace vsgrasp::object
