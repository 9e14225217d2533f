// The taught grasp (models/grasp_offset.yaml): load_grasp_offset as the
// servo calls it at start; what it accepts must survive the teach mode's
// save_grasp_offset and load back the same. Documented error: ConfigError.
#include <cmath>

#include "contract.hpp"
#include "vsgrasp/files/config.hpp"
#include "vsgrasp/grasp_offset/grasp_offset.hpp"

namespace vsgrasp::fuzz {

namespace {
bool finite_pose(const vpHomogeneousMatrix& M) {
  for (unsigned i = 0; i < 4; ++i)
    for (unsigned j = 0; j < 4; ++j)
      if (!std::isfinite(M[i][j])) return false;
  return M.getRotationMatrix().isARotationMatrix(1e-6);
}
bool near(const vpHomogeneousMatrix& A, const vpHomogeneousMatrix& B) {
  for (unsigned i = 0; i < 4; ++i)
    for (unsigned j = 0; j < 4; ++j)
      if (std::abs(A[i][j] - B[i][j]) > 1e-6) return false;
  return true;
}
}  // namespace

void check_grasp_offset(const std::uint8_t* data, std::size_t size) {
  const std::string path = scratch_file(data, size, "grasp_offset", ".yaml");
  const char* s = "grasp_offset";
  servo::GraspOffset g;
  if (!value_or_documented_error<ConfigError>(s, [&] { g = servo::load_grasp_offset(path); })) return;
  require(finite_pose(g.oMh_star) && finite_pose(g.cMdBox), s, "a pose that is not a finite rigid motion accepted");
  require(g.symmetry_order >= 0 && g.symmetry_order <= 8, s, "symmetry_order accepted");
  require(g.arm_taught.empty() || g.arm_taught.size() == 5, s, "arm with a wrong joint count accepted");
  // Teach writes what the servo reads: the file it saves must load back.
  const std::string again = scratch_path("grasp_offset_saved.yaml");
  servo::save_grasp_offset(g, again);
  servo::GraspOffset h;
  try {
    h = servo::load_grasp_offset(again);
  } catch (const ConfigError& e) {
    throw ContractViolation(std::string(s) + ": save_grasp_offset wrote a file load_grasp_offset refuses: " + e.what());
  }
  require(near(g.oMh_star, h.oMh_star) && near(g.cMdBox, h.cMdBox), s, "saved poses load back different");
  require(g.symmetry_order == h.symmetry_order && g.arm_taught.size() == h.arm_taught.size(), s,
          "saved settings load back different");
  require(g.taught == h.taught, s, "saved taught text loads back different");
  require(std::abs(g.head_yaw - h.head_yaw) < 1e-6 && std::abs(g.head_pitch - h.head_pitch) < 1e-6, s,
          "saved head angles load back different");
}

}  // namespace vsgrasp::fuzz
