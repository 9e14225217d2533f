#pragma once
// The taught object-to-desired-hand transform oMh* (models/grasp_offset.yaml),
// read tolerantly, since the servo owns the file's format. Accepted, at the
// root or under one of the keys oMh, oMh*, oMh_star, oMhd, grasp_offset, offset:
//   {t|translation|position: [x, y, z], thetau|theta_u|tu: [a, b, c]}
//   {t: [...], quaternion|q: [w, x, y, z]}     {t: [...], rotation: 3x3 or thetau}
//   {matrix|M|data: 4x4}                        a 4x4 as 16 numbers or 4 rows of 4
//   6 numbers (tx ty tz tux tuy tuz, ViSP .pos)  7 numbers (t, quaternion w x y z)
// Translation in m, rotations in rad; a missing rotation is the identity.
#include <optional>
#include <string>
#include <visp3/core/vpHomogeneousMatrix.h>

#include "vsgrasp/common/config.hpp"

namespace vsgrasp::viewer {

// Throws ConfigError naming the file, line and key if nothing above matches.
vpHomogeneousMatrix grasp_offset_from_config(const ConfigNode& root);
// Nothing if the file does not exist; throws ConfigError if it is malformed.
std::optional<vpHomogeneousMatrix> load_grasp_offset(const std::string& path);

}  // namespace vsgrasp::viewer
