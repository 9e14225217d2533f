#include "vsgrasp/object_tracker/model_files.hpp"

#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>
#include <vector>
#include <visp3/core/vpThetaUVector.h>

#include "vsgrasp/common/config.hpp"

namespace vsgrasp::object {

namespace {

// Tokens of a .cao file with their line numbers; '#' starts a comment.
struct Tokens {
  std::vector<std::pair<std::string, int>> t;
  std::size_t i = 0;
  std::string path;
  [[noreturn]] void fail(const std::string& what) const {
    const int line = i < t.size() ? t[i].second : (t.empty() ? 0 : t.back().second);
    throw ModelFileError(path + ":" + std::to_string(line) + ": " + what);
  }
  const std::string& next(const char* what) {
    if (i >= t.size()) fail(std::string("file ends where ") + what + " was expected");
    return t[i++].first;
  }
  double number(const char* what) {
    const std::string& s = next(what);
    try {
      std::size_t used = 0;
      const double v = std::stod(s, &used);
      if (used != s.size() || !std::isfinite(v)) throw std::invalid_argument(s);
      return v;
    } catch (const std::logic_error&) {
      --i;
      fail(std::string("expected ") + what + ", got '" + s + "'");
    }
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

CaoSummary check_cao(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ModelFileError(path + ": cannot open the CAD model");
  Tokens tk;
  tk.path = path;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream is(line);
    std::string w;
    while (is >> w) tk.t.emplace_back(w, n);
  }
  if (tk.t.empty()) throw ModelFileError(path + ": empty CAD model");
  if (tk.next("the version") != "V1") {
    tk.i = 0;
    tk.fail("expected 'V1' (ViSP .cao version) on the first line");
  }
  CaoSummary s;
  s.points = tk.count("the number of 3D points");
  for (int k = 0; k < 3 * s.points; ++k) tk.number("a point coordinate");
  s.lines = tk.count("the number of 3D lines");
  for (int k = 0; k < s.lines; ++k) {
    tk.index("a point index", s.points);
    tk.index("a point index", s.points);
  }
  s.faces_from_lines = tk.count("the number of faces from lines");
  for (int k = 0; k < s.faces_from_lines; ++k) {
    const int m = tk.count("the number of lines of a face");
    for (int j = 0; j < m; ++j) tk.index("a line index", s.lines);
  }
  s.faces_from_points = tk.count("the number of faces from points");
  for (int k = 0; k < s.faces_from_points; ++k) {
    const int m = tk.count("the number of points of a face");
    if (m < 2) {
      --tk.i;
      tk.fail("a face needs at least 2 points");
    }
    for (int j = 0; j < m; ++j) tk.index("a point index", s.points);
  }
  if (tk.i < tk.t.size()) {
    s.cylinders = tk.count("the number of cylinders");
    for (int k = 0; k < s.cylinders; ++k) {
      tk.index("a point index", s.points);
      tk.index("a point index", s.points);
      tk.number("a radius");
    }
  }
  if (tk.i < tk.t.size()) {
    s.circles = tk.count("the number of circles");
    for (int k = 0; k < s.circles; ++k) {
      tk.number("a radius");
      for (int j = 0; j < 3; ++j) tk.index("a point index", s.points);
    }
  }
  if (s.lines + s.faces_from_points + s.cylinders + s.circles == 0) throw ModelFileError(path + ": the model has no edges to track");
  return s;
}

void check_tracker_xml(const std::string& path) {
  std::shared_ptr<const ConfigNode> root;
  try {
    root = load_config(path);
  } catch (const ConfigError& e) {
    throw ModelFileError(e.what());
  }
  if (!root->has("conf")) throw ModelFileError(path + ": expected a <conf> root element (ViSP tracker configuration)");
  // Every leaf that ViSP reads as a number must be one.
  std::function<void(const ConfigNode&)> walk = [&](const ConfigNode& n) {
    if (n.is_scalar()) {
      try {
        n.as_double();
      } catch (const ConfigError& e) {
        throw ModelFileError(e.what());
      }
      return;
    }
    if (n.is_sequence())
      for (std::size_t k = 0; k < n.size(); ++k) walk(n.at(k));
    if (n.is_map())
      for (const auto& key : n.keys())
        if (key != "version" && key != "name") walk(n.child(key));
  };
  walk(root->child("conf"));
}

vpHomogeneousMatrix load_pos(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ModelFileError(path + ": cannot open the pose file");
  std::vector<double> v;
  std::string w;
  while (in >> w) {
    try {
      std::size_t used = 0;
      v.push_back(std::stod(w, &used));
      if (used != w.size() || !std::isfinite(v.back())) throw std::invalid_argument(w);
    } catch (const std::logic_error&) {
      throw ModelFileError(path + ": expected 6 numbers (tx ty tz thetaux thetauy thetauz), got '" + w + "'");
    }
  }
  if (v.size() != 6) throw ModelFileError(path + ": expected 6 numbers (tx ty tz thetaux thetauy thetauz), got " + std::to_string(v.size()));
  return vpHomogeneousMatrix(v[0], v[1], v[2], v[3], v[4], v[5]);
}

int check_init_file(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw ModelFileError(path + ": cannot open the .init file");
  std::vector<std::pair<int, std::string>> lines;  // non-empty lines without comments
  std::string line;
  for (int n = 1; std::getline(f, line); ++n) {
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    if (line.find_first_not_of(" \t\r") != std::string::npos) lines.emplace_back(n, line);
  }
  if (lines.empty()) throw ModelFileError(path + ": empty .init file");
  std::istringstream head(lines[0].second);
  int count = 0;
  if (!(head >> count) || count < 4)
    throw ModelFileError(path + ":" + std::to_string(lines[0].first) + ": expected the number of points (4 or more)");
  if (static_cast<int>(lines.size()) - 1 < count)
    throw ModelFileError(path + ": " + std::to_string(count) + " points announced, " +
                         std::to_string(lines.size() - 1) + " given");
  for (int i = 1; i <= count; ++i) {
    std::istringstream is(lines[static_cast<std::size_t>(i)].second);
    double x, y, z;
    if (!(is >> x >> y >> z) || !std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
      throw ModelFileError(path + ":" + std::to_string(lines[static_cast<std::size_t>(i)].first) +
                           ": expected 3 numbers x y z");
  }
  return count;
}

}  // namespace vsgrasp::object
