// A camera calibration: vsgrasp_vision's load_calibration (vsgrasp/vision/calibration_file.hpp) as
// vsgrasp-camera --camera and the offline trackers call it (OpenCV YAML/XML
// or ViSP's camera XML). The first byte chooses the file's extension.
// Documented error: CameraModelError.
#include "contract.hpp"
#include "vsgrasp/vision/calibration_file.hpp"
#include "vsgrasp/vision/camera_model.hpp"

namespace vsgrasp::fuzz {

void check_calibration(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return;
  static const char* const extensions[] = {".yaml", ".xml", ".yml"};
  const std::string path = scratch_file(data + 1, size - 1, "camera", extensions[data[0] % 3]);
  const char* s = "calibration";
  camera_info_t info;
  if (!value_or_documented_error<CameraModelError>(s, [&] { info = load_calibration(path); })) return;
  try {
    validate_camera_info(info);
  } catch (const CameraModelError& e) {
    throw ContractViolation(std::string(s) + ": accepted a calibration that does not validate: " + e.what());
  }
}

}  // namespace vsgrasp::fuzz
