// A ViSP .init file (the object tracker's --init-click points):
// processes/object_tracker's check_init_file on a file. Documented error:
// object::ModelFileError.
#include "contract.hpp"
#include "vsgrasp/object_tracker/model_files.hpp"

namespace vsgrasp::fuzz {

void check_init_file(const std::uint8_t* data, std::size_t size) {
  const std::string path = scratch_file(data, size, "model", ".init");
  int points = 0;
  if (!value_or_documented_error<object::ModelFileError>("init_file", [&] { points = object::check_init_file(path); }))
    return;
  require(points >= 4, "init_file", "accepted with " + std::to_string(points) + " points");
}

}  // namespace vsgrasp::fuzz
