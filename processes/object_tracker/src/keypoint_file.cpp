#include "vsgrasp/object_tracker/keypoint_file.hpp"

#include "vsgrasp/base/data_paths.hpp"

namespace vsgrasp::object {

// The build writes it to VSGRASP_BOX_KEYPOINTS (processes/object_tracker/CMakeLists.txt),
// in the folder the build tree's vsgrasp-data-paths.txt calls generated_models;
// cmake --install copies it beside the other models.
std::string box_keypoints_path() { return generated_model_file("box_keypoints.bin"); }

}  // namespace vsgrasp::object
