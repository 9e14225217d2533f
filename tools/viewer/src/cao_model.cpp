#include "vsgrasp/viewer/cao_model.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

namespace vsgrasp::viewer {

namespace {

struct Tokens {
  std::vector<std::pair<std::string, int>> t;  // token, line
  std::size_t i = 0;
  std::string name;

  [[noreturn]] void fail(const std::string& what) const {
    const int line = i < t.size() ? t[i].second : (t.empty() ? 0 : t.back().second);
    throw CaoError(name + ":" + std::to_string(line) + ": " + what);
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

CaoModel parse_cao(const std::string& text, const std::string& name) {
  Tokens tk;
  tk.name = name;
  std::istringstream in(text);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream is(line);
    std::string w;
    while (is >> w)
      if (w.find('=') == std::string::npos) tk.t.emplace_back(w, n);  // name=..., useLod=... attributes
  }
  if (tk.t.empty()) throw CaoError(name + ": empty CAD model");
  if (tk.t[0].first != "V1") tk.fail("expected 'V1' (ViSP .cao version) on the first line");
  tk.i = 1;

  CaoModel m;
  std::map<std::pair<int, int>, int> edge_index;
  auto add_edge = [&](int a, int b, int face = -1) {
    if (a == b) return;
    const auto key = std::minmax(a, b);
    auto [it, fresh] = edge_index.emplace(key, static_cast<int>(m.edges.size()));
    if (fresh) {
      m.edges.emplace_back(a, b);
      m.edge_faces.emplace_back();
    }
    if (face >= 0) m.edge_faces[static_cast<std::size_t>(it->second)].push_back(face);
  };

  const int np = tk.count("the number of 3D points");
  for (int k = 0; k < np; ++k) {
    cv::Point3d p;
    p.x = tk.number("a point coordinate");
    p.y = tk.number("a point coordinate");
    p.z = tk.number("a point coordinate");
    m.points.push_back(p);
  }
  m.declared_points = np;
  const int nl = tk.count("the number of 3D lines");
  std::vector<std::pair<int, int>> lines;
  for (int k = 0; k < nl; ++k) {
    const int a = tk.index("a point index", np);
    const int b = tk.index("a point index", np);
    lines.emplace_back(a, b);
    add_edge(a, b);
  }
  const int nfl = tk.count("the number of faces from lines");
  for (int k = 0; k < nfl; ++k) {
    const int c = tk.count("the number of lines of a face");
    const int face = static_cast<int>(m.faces.size());
    std::vector<int> loop;
    for (int j = 0; j < c; ++j) {
      const auto& l = lines[static_cast<std::size_t>(tk.index("a line index", nl))];
      add_edge(l.first, l.second, face);
      for (int q : {l.first, l.second})
        if (std::find(loop.begin(), loop.end(), q) == loop.end()) loop.push_back(q);
    }
    m.faces.push_back(loop);
  }
  const int nfp = tk.count("the number of faces from points");
  for (int k = 0; k < nfp; ++k) {
    const int c = tk.count("the number of points of a face");
    if (c < 2) {
      --tk.i;
      tk.fail("a face needs at least 2 points");
    }
    std::vector<int> idx;
    for (int j = 0; j < c; ++j) idx.push_back(tk.index("a point index", np));
    const int face = c > 2 ? static_cast<int>(m.faces.size()) : -1;
    for (int j = 0; j + 1 < c; ++j) add_edge(idx[static_cast<std::size_t>(j)], idx[static_cast<std::size_t>(j + 1)], face);
    if (c > 2) {
      add_edge(idx.back(), idx.front(), face);
      m.faces.push_back(idx);
    }
  }
  if (!tk.done()) {
    const int ncyl = tk.count("the number of cylinders");
    for (int k = 0; k < ncyl; ++k) {
      const int a = tk.index("a point index", np);
      const int b = tk.index("a point index", np);
      tk.number("a radius");
      add_edge(a, b);  // the axis: enough to see where the cylinder is
    }
  }
  if (!tk.done()) {
    const int nc = tk.count("the number of circles");
    for (int k = 0; k < nc; ++k) {
      const double r = tk.number("a radius");
      const int c = tk.index("a point index", np), p1 = tk.index("a point index", np), p2 = tk.index("a point index", np);
      // Centre c; p1 and p2 on the circle's plane: sample the circle in that plane.
      const cv::Point3d C = m.points[static_cast<std::size_t>(c)];
      cv::Vec3d u(m.points[static_cast<std::size_t>(p1)] - C), w(m.points[static_cast<std::size_t>(p2)] - C);
      cv::Vec3d nrm = u.cross(w);
      if (cv::norm(u) < 1e-12 || cv::norm(nrm) < 1e-12) continue;
      u /= cv::norm(u);
      nrm /= cv::norm(nrm);
      const cv::Vec3d v = nrm.cross(u);
      const int first = static_cast<int>(m.points.size());
      const int samples = 24;
      for (int s = 0; s < samples; ++s) {
        const double a = 2 * M_PI * s / samples;
        const cv::Vec3d q = cv::Vec3d(C) + r * (std::cos(a) * u + std::sin(a) * v);
        m.points.emplace_back(q[0], q[1], q[2]);
      }
      for (int s = 0; s < samples; ++s) add_edge(first + s, first + (s + 1) % samples);
    }
  }
  if (m.edges.empty()) throw CaoError(name + ": the model has no edges to draw");
  return m;
}

cv::Vec3d face_normal(const CaoModel& m, int face) {
  const auto& f = m.faces[static_cast<std::size_t>(face)];
  // Newell's method: robust for any planar polygon.
  cv::Vec3d n(0, 0, 0), c(0, 0, 0);
  for (std::size_t i = 0; i < f.size(); ++i) {
    const cv::Point3d& a = m.points[static_cast<std::size_t>(f[i])];
    const cv::Point3d& b = m.points[static_cast<std::size_t>(f[(i + 1) % f.size()])];
    n += cv::Vec3d((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
    c += cv::Vec3d(a);
  }
  c /= static_cast<double>(f.size());
  cv::Vec3d centroid(0, 0, 0);
  for (int i = 0; i < m.declared_points; ++i) centroid += cv::Vec3d(m.points[static_cast<std::size_t>(i)]);
  if (m.declared_points > 0) centroid /= static_cast<double>(m.declared_points);
  if (n.dot(c - centroid) < 0) n = -n;
  const double len = cv::norm(n);
  return len > 0 ? n / len : n;
}

bool face_visible(const CaoModel& m, int face, const cv::Point3d& eye) {
  const cv::Vec3d n = face_normal(m, face);
  const cv::Point3d& p = m.points[static_cast<std::size_t>(m.faces[static_cast<std::size_t>(face)][0])];
  return n.dot(cv::Vec3d(eye - p)) > 0;
}

CaoModel load_cao(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw CaoError(path + ": cannot open the CAD model");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_cao(ss.str(), path);
}

}  // namespace vsgrasp::viewer
