// A ViSP .cao CAD model: vsgrasp_files' cao_file reader as the object tracker's
// model check (attributes refused) and the viewer (attributes skipped) call
// it; the first byte chooses which. Documented error: CaoFileError.
#include <cmath>

#include "contract.hpp"
#include "vsgrasp/files/cao_file.hpp"

namespace vsgrasp::fuzz {

void check_cao(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return;
  const bool skip_attributes = data[0] & 1;
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  const char* s = "cao";
  CaoFile m;
  if (!value_or_documented_error<CaoFileError>(s, [&] { m = parse_cao_file(text, "fuzz.cao", skip_attributes); })) return;
  const int np = static_cast<int>(m.points.size()), nl = static_cast<int>(m.lines.size());
  auto point = [&](int i) { return i >= 0 && i < np; };
  for (const auto& p : m.points)
    for (double c : p) require(std::isfinite(c), s, "non-finite coordinate accepted");
  for (const auto& l : m.lines) require(point(l.first) && point(l.second), s, "line index out of range accepted");
  for (const auto& f : m.faces_from_lines)
    for (int i : f) require(i >= 0 && i < nl, s, "face line index out of range accepted");
  for (const auto& f : m.faces_from_points) {
    require(f.size() >= 2, s, "face with fewer than 2 points accepted");
    for (int i : f) require(point(i), s, "face point index out of range accepted");
  }
  for (const auto& c : m.cylinders) require(point(c.a) && point(c.b) && std::isfinite(c.radius), s, "bad cylinder accepted");
  for (const auto& c : m.circles)
    require(point(c.centre) && point(c.p1) && point(c.p2) && std::isfinite(c.radius), s, "bad circle accepted");
}

}  // namespace vsgrasp::fuzz
