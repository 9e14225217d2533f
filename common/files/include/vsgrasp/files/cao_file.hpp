#pragma once
// A ViSP .cao CAD model (V1) read into its sections, every index checked,
// errors as "name:line: problem". The object tracker checks its model with it
// before ViSP reads the file; the viewer draws the model's edges from it.
#include <array>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace vsgrasp {

class CaoFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct CaoFile {
  struct Cylinder {
    int a = 0, b = 0;  // point indices of the axis
    double radius = 0;
  };
  struct Circle {
    double radius = 0;
    int centre = 0, p1 = 0, p2 = 0;  // point indices: the centre and two points of its plane
  };
  std::vector<std::array<double, 3>> points;     // object frame (m)
  std::vector<std::pair<int, int>> lines;        // point indices
  std::vector<std::vector<int>> faces_from_lines;   // line indices
  std::vector<std::vector<int>> faces_from_points;  // point indices (at least 2)
  std::vector<Cylinder> cylinders;
  std::vector<Circle> circles;
};

// '#' starts a comment. With skip_attributes, words holding '=' (ViSP's
// name=..., useLod=... on a face line) are ignored; without, they are errors.
CaoFile parse_cao_file(const std::string& text, const std::string& name, bool skip_attributes);
// Reads the file ("path: cannot open the CAD model" if it cannot).
CaoFile read_cao_file(const std::string& path, bool skip_attributes);

}  // namespace vsgrasp
