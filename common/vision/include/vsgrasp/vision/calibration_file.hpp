#pragma once
// Camera calibration files: OpenCV's YAML/XML (camera_matrix,
// distortion_coefficients, image_width, image_height, as its calibration tool
// writes them) or ViSP's camera XML (vpXmlParserCamera: px py u0 v0, and kud
// with distortion, which is plumb-bob k1). Errors name the file and the key.
#include <string>

#include "vsgrasp/camera_info_t.hpp"

namespace vsgrasp {

// Throws CameraModelError ("file: problem").
camera_info_t load_calibration(const std::string& path, const std::string& frame_id = "CameraBottom_optical_frame");

}  // namespace vsgrasp
