#include "vsgrasp/hand_tracker/plate_detector.hpp"

#include <stdexcept>

#include "vsgrasp/hand_tracker/dot2_plate_detector.hpp"
#include "vsgrasp/hand_tracker/qr_plate_detector.hpp"
#include "vsgrasp/hand_tracker/roundel_plate_detector.hpp"

namespace vsgrasp::hand {

std::unique_ptr<PlateDetector> make_plate_detector(const std::string& kind, const HandPlateLayout& layout) {
  if (kind == "roundel") return std::make_unique<RoundelPlateDetector>(layout);
  if (kind == "qr") return std::make_unique<QrPlateDetector>(layout);
  if (kind == "dot2") return std::make_unique<Dot2PlateDetector>(layout);
  throw std::invalid_argument("unknown detector '" + kind + "' (roundel, qr or dot2)");
}

}  // namespace vsgrasp::hand
