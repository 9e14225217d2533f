// The hand's marker plate (models/hand_plate.yaml): vsgrasp_files' hand_plate_layout
// loader as the hand tracker and the simulator call it. Documented error:
// ConfigError.
#include <cmath>

#include "contract.hpp"
#include "vsgrasp/files/config.hpp"
#include "vsgrasp/files/hand_plate_layout.hpp"

namespace vsgrasp::fuzz {

void check_hand_plate(const std::uint8_t* data, std::size_t size) {
  const std::string path = scratch_file(data, size, "hand_plate", ".yaml");
  const char* s = "hand_plate";
  HandPlateLayout L;
  if (!value_or_documented_error<ConfigError>(s, [&] { L = load_hand_plate_layout(path); })) return;
  require(L.centres.size() == 4, s, "layout without 4 roundels accepted");
  require(std::isfinite(L.size_x) && std::isfinite(L.size_y) && L.size_x > 0 && L.size_y > 0, s, "plate size accepted");
  require(L.inner_diameter > 0 && L.inner_diameter < L.outer_diameter && std::isfinite(L.outer_diameter), s,
          "roundel diameters accepted");
  require(L.qr_size > 0 && std::isfinite(L.qr_size), s, "QR size accepted");
  require(L.mMh.matrix().allFinite(), s, "non-finite mMh accepted");
  for (const auto& c : L.centres) require(c.allFinite(), s, "non-finite centre accepted");
}

}  // namespace vsgrasp::fuzz
