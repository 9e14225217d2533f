// A ViSP .pos pose (the object tracker's --init-pose): processes/object_tracker's
// load_pos on a file. Documented error: object::ModelFileError.
#include <cmath>

#include "contract.hpp"
#include "vsgrasp/object_tracker/model_files.hpp"

namespace vsgrasp::fuzz {

void check_pos_file(const std::uint8_t* data, std::size_t size) {
  const std::string path = scratch_file(data, size, "pose", ".pos");
  vpHomogeneousMatrix cMo;
  if (!value_or_documented_error<object::ModelFileError>("pos_file", [&] { cMo = object::load_pos(path); })) return;
  for (unsigned i = 0; i < 4; ++i)
    for (unsigned j = 0; j < 4; ++j) require(std::isfinite(cMo[i][j]), "pos_file", "non-finite pose accepted");
  require(cMo.getRotationMatrix().isARotationMatrix(1e-6), "pos_file", "pose without a rotation accepted");
}

}  // namespace vsgrasp::fuzz
