#include "vsgrasp/files/cao_file.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

namespace vsgrasp {

namespace {

// Tokens of a .cao file with their line numbers.
struct Tokens {
  std::vector<std::pair<std::string, int>> t;  // token, line
  std::size_t i = 0;
  std::string name;

  [[noreturn]] void fail(const std::string& what) const {
    const int line = i < t.size() ? t[i].second : (t.empty() ? 0 : t.back().second);
    throw CaoFileError(name + ":" + std::to_string(line) + ": " + what);
  }
  bool done() const { return i >= t.size(); }
  double number(const char* what) {
    if (done()) fail(std::string("file ends where ") + what + " was expected");
    const std::string& s = t[i].first;
    try {
      std::size_t used = 0;
      const double v = std::stod(s, &used);
      if (used == s.size() && std::isfinite(v)) {
        ++i;
        return v;
      }
    } catch (const std::logic_error&) {
    }
    fail(std::string("expected ") + what + ", got '" + s + "'");
  }
  int count(const char* what) {
    const double v = number(what);
    if (v < 0 || v != std::floor(v) || v > 1e7) {
      --i;
      fail(std::string("expected ") + what + " (a count), got '" + t[i].first + "'");
    }
    return static_cast<int>(v);
  }
  int index(const char* what, int size) {
    const int v = count(what);
    if (v >= size) {
      --i;
      fail(std::string(what) + " " + std::to_string(v) + " out of range (0.." + std::to_string(size - 1) + ")");
    }
    return v;
  }
};

}  // namespace

CaoFile parse_cao_file(const std::string& text, const std::string& name, bool skip_attributes) {
  Tokens tk;
  tk.name = name;
  std::istringstream in(text);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream is(line);
    std::string w;
    while (is >> w)
      if (!skip_attributes || w.find('=') == std::string::npos) tk.t.emplace_back(w, n);
  }
  if (tk.t.empty()) throw CaoFileError(name + ": empty CAD model");
  if (tk.t[0].first != "V1") tk.fail("expected 'V1' (ViSP .cao version) on the first line");
  tk.i = 1;

  CaoFile m;
  const int np = tk.count("the number of 3D points");
  for (int k = 0; k < np; ++k) {
    std::array<double, 3> p{};
    for (double& c : p) c = tk.number("a point coordinate");
    m.points.push_back(p);
  }
  const int nl = tk.count("the number of 3D lines");
  for (int k = 0; k < nl; ++k) {
    const int a = tk.index("a point index", np);
    m.lines.emplace_back(a, tk.index("a point index", np));
  }
  const int nfl = tk.count("the number of faces from lines");
  for (int k = 0; k < nfl; ++k) {
    const int c = tk.count("the number of lines of a face");
    std::vector<int> face;
    for (int j = 0; j < c; ++j) face.push_back(tk.index("a line index", nl));
    m.faces_from_lines.push_back(face);
  }
  const int nfp = tk.count("the number of faces from points");
  for (int k = 0; k < nfp; ++k) {
    const int c = tk.count("the number of points of a face");
    if (c < 2) {
      --tk.i;
      tk.fail("a face needs at least 2 points");
    }
    std::vector<int> face;
    for (int j = 0; j < c; ++j) face.push_back(tk.index("a point index", np));
    m.faces_from_points.push_back(face);
  }
  // Cylinders and circles are optional sections at the end.
  if (!tk.done()) {
    const int ncyl = tk.count("the number of cylinders");
    for (int k = 0; k < ncyl; ++k) {
      CaoFile::Cylinder c;
      c.a = tk.index("a point index", np);
      c.b = tk.index("a point index", np);
      c.radius = tk.number("a radius");
      m.cylinders.push_back(c);
    }
  }
  if (!tk.done()) {
    const int nc = tk.count("the number of circles");
    for (int k = 0; k < nc; ++k) {
      CaoFile::Circle c;
      c.radius = tk.number("a radius");
      c.centre = tk.index("a point index", np);
      c.p1 = tk.index("a point index", np);
      c.p2 = tk.index("a point index", np);
      m.circles.push_back(c);
    }
  }
  return m;
}

CaoFile read_cao_file(const std::string& path, bool skip_attributes) {
  std::ifstream in(path);
  if (!in) throw CaoFileError(path + ": cannot open the CAD model");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_cao_file(ss.str(), path, skip_attributes);
}

}  // namespace vsgrasp
