#pragma once
// Where the box's keypoint learning data is (automatic initialisation): the
// file vsgrasp-learn-box writes at build time into the build tree
// (models/README.md), installed beside the other models (found through
// vsgrasp/base/data_paths.hpp). The writer and every reader take the path from here.
#include <string>

namespace vsgrasp::object {

std::string box_keypoints_path();

}  // namespace vsgrasp::object
