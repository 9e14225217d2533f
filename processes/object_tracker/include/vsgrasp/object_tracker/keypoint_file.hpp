#pragma once
// Where the box's keypoint learning data is (automatic initialisation): the
// file vsgrasp-learn-box writes at build time into the build tree
// (models/README.md). The writer and every reader take the path from here.
#include <string>

namespace vsgrasp::object {

std::string box_keypoints_path();

}  // namespace vsgrasp::object
