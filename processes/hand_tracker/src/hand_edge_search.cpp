#include "vsgrasp/hand_tracker/hand_edge_search.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <opencv2/imgproc.hpp>
#include <Eigen/Dense>
#include <visp3/core/vpRotationMatrix.h>
#include <visp3/core/vpThetaUVector.h>
#include <visp3/core/vpTranslationVector.h>

namespace vsgrasp::hand {

HandEdgeModel load_hand_edge_model(const std::string& cao) {
  std::ifstream f(cao);
  if (!f) throw HandEdgeModelError(cao + ": cannot read the hand model");
  std::vector<std::string> tokens;
  for (std::string line; std::getline(f, line);) {
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream ls(line);
    for (std::string t; ls >> t;) tokens.push_back(t);
  }
  std::size_t i = 0;
  auto next = [&]() -> double {
    if (i >= tokens.size()) throw HandEdgeModelError(cao + ": the model ends early");
    try {
      return std::stod(tokens[i++]);
    } catch (const std::exception&) {
      throw HandEdgeModelError(cao + ": '" + tokens[i - 1] + "' is not a number");
    }
  };
  if (i < tokens.size() && tokens[i] == "V1") ++i;
  HandEdgeModel m;
  m.points.resize(static_cast<std::size_t>(next()));
  for (auto& p : m.points) p = {next(), next(), next()};
  auto index = [&](double v) {
    const int k = static_cast<int>(v);
    if (k < 0 || static_cast<std::size_t>(k) >= m.points.size()) throw HandEdgeModelError(cao + ": names point " + std::to_string(k));
    return k;
  };
  const int lines = static_cast<int>(next());
  for (int k = 0; k < 2 * lines; ++k) next();
  const int line_faces = static_cast<int>(next());
  for (int k = 0; k < line_faces; ++k) {
    const int n = static_cast<int>(next());
    for (int j = 0; j < n; ++j) next();
  }
  const int faces = static_cast<int>(next());
  std::map<std::pair<int, int>, std::size_t> edge_of;
  for (int k = 0; k < faces; ++k) {
    const int n = static_cast<int>(next());
    std::vector<int> face;
    for (int j = 0; j < n; ++j) face.push_back(index(next()));
    const int fi = static_cast<int>(m.faces.size());
    for (int j = 0; j < n && n >= 2; ++j) {
      const int a = face[static_cast<std::size_t>(j)], b = face[static_cast<std::size_t>((j + 1) % n)];
      const auto key = std::minmax(a, b);
      auto it = edge_of.find(key);
      if (it == edge_of.end()) {
        edge_of[key] = m.edges.size();
        m.edges.push_back({key.first, key.second, {fi}});
      } else {
        m.edges[it->second].faces.push_back(fi);
      }
    }
    m.faces.push_back(face);
  }
  if (i < tokens.size()) {
    const int cylinders = static_cast<int>(next());
    for (int k = 0; k < cylinders; ++k) {
      const int a = index(next()), b = index(next());
      m.cylinders.push_back({a, b, next()});
    }
  }
  return m;
}

void HandEdgeSearch::set_image(const cv::Mat& gray, const vpCameraParameters& cam) {
  cv::Mat half, smooth;
  cv::pyrDown(gray, half);
  cv::GaussianBlur(half, smooth, cv::Size(5, 5), 1.0);
  cv::Sobel(smooth, gx_, CV_32F, 1, 0, 3);
  cv::Sobel(smooth, gy_, CV_32F, 0, 1, 3);
  full_ = gray;  // refine() takes its gradients around the model only
  fpx_ = cam.get_px();
  fpy_ = cam.get_py();
  fu0_ = cam.get_u0();
  fv0_ = cam.get_v0();
  px_ = cam.get_px() / 2;
  py_ = cam.get_py() / 2;
  u0_ = (cam.get_u0() - 0.5) / 2;
  v0_ = (cam.get_v0() - 0.5) / 2;
}

double HandEdgeSearch::score(const vpHomogeneousMatrix& cMh) const { return score_on(cMh, params_.sample_px); }

std::vector<std::pair<cv::Point3d, cv::Point3d>> HandEdgeSearch::segments(const vpHomogeneousMatrix& cMh) const {
  std::vector<cv::Point3d> c(model_.points.size());
  for (std::size_t k = 0; k < c.size(); ++k) {
    const cv::Point3d& p = model_.points[k];
    c[k] = {cMh[0][0] * p.x + cMh[0][1] * p.y + cMh[0][2] * p.z + cMh[0][3],
            cMh[1][0] * p.x + cMh[1][1] * p.y + cMh[1][2] * p.z + cMh[1][3],
            cMh[2][0] * p.x + cMh[2][1] * p.y + cMh[2][2] * p.z + cMh[2][3]};
  }
  std::vector<char> visible(model_.faces.size(), 0);
  for (std::size_t f = 0; f < model_.faces.size(); ++f) {
    const auto& q = model_.faces[f];
    if (q.size() < 3) continue;
    const cv::Point3d n = (c[q[1]] - c[q[0]]).cross(c[q[2]] - c[q[1]]);
    cv::Point3d centre(0, 0, 0);
    for (int k : q) centre += c[k] * (1.0 / static_cast<double>(q.size()));
    visible[f] = n.dot(centre) < 0;  // turned to the camera at the origin
  }
  std::vector<std::pair<cv::Point3d, cv::Point3d>> out;
  for (const auto& e : model_.edges) {
    bool seen = false;
    for (int f : e.faces) seen = seen || visible[static_cast<std::size_t>(f)];
    if (seen) out.emplace_back(c[e.a], c[e.b]);
  }
  for (const auto& cy : model_.cylinders) {
    const cv::Point3d A = c[cy.a], B = c[cy.b];
    cv::Point3d u = B - A;
    const double ul = std::sqrt(u.dot(u));
    if (ul < 1e-9) continue;
    u *= 1.0 / ul;
    const cv::Point3d mid = (A + B) * 0.5;
    cv::Point3d side = u.cross(mid);
    const double sl = std::sqrt(side.dot(side));
    if (sl < 1e-9) continue;
    side *= cy.radius / sl;
    out.emplace_back(A + side, B + side);
    out.emplace_back(A - side, B - side);
  }
  return out;
}

double HandEdgeSearch::score_on(const vpHomogeneousMatrix& cMh, double sample_px) const {
  if (gx_.empty()) return 0;
  double sum = 0;
  int samples = 0;
  const int W = gx_.cols, H = gx_.rows;
  for (const auto& [A, B] : segments(cMh)) {
    if (!(A.z > 0.02) || !(B.z > 0.02)) continue;
    const cv::Point2d a(u0_ + px_ * A.x / A.z, v0_ + py_ * A.y / A.z), b(u0_ + px_ * B.x / B.z, v0_ + py_ * B.y / B.z);
    const cv::Point2d d = b - a;
    const double len = std::hypot(d.x, d.y);
    if (len < 1) continue;
    const cv::Point2d n(-d.y / len, d.x / len);
    const int count = std::max(1, static_cast<int>(len / sample_px));
    for (int s = 0; s < count; ++s) {
      const cv::Point2d q = a + d * ((s + 0.5) / count);
      ++samples;
      double best = 0;
      for (int o = -1; o <= 1; ++o) {
        const int x = static_cast<int>(std::lround(q.x + o * n.x)), y = static_cast<int>(std::lround(q.y + o * n.y));
        if (x < 1 || y < 1 || x >= W - 1 || y >= H - 1) continue;
        const double g = std::abs(gx_.at<float>(y, x) * n.x + gy_.at<float>(y, x) * n.y);
        best = std::max(best, g);
      }
      sum += best / (best + params_.contrast);
    }
  }
  return samples > 0 ? sum / samples : 0.0;
}

namespace {
// cMh moved by t in the camera frame.
vpHomogeneousMatrix shifted(const vpHomogeneousMatrix& M, double x, double y, double z) {
  vpHomogeneousMatrix T = M;
  T[0][3] += x;
  T[1][3] += y;
  T[2][3] += z;
  return T;
}
// cMh turned about the hand's origin, about camera axis `axis` by a.
double translation_distance_m(const vpHomogeneousMatrix& a, const vpHomogeneousMatrix& b) {
  const double dx = a[0][3] - b[0][3], dy = a[1][3] - b[1][3], dz = a[2][3] - b[2][3];
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}
double rotation_distance_rad(const vpHomogeneousMatrix& a, const vpHomogeneousMatrix& b) {
  const vpThetaUVector tu(a.getRotationMatrix().t() * b.getRotationMatrix());
  return std::sqrt(tu[0] * tu[0] + tu[1] * tu[1] + tu[2] * tu[2]);
}
vpHomogeneousMatrix turned(const vpHomogeneousMatrix& M, int axis, double a) {
  vpThetaUVector tu(0, 0, 0);
  tu[static_cast<unsigned>(axis)] = a;
  const vpRotationMatrix R = vpRotationMatrix(tu) * M.getRotationMatrix();
  return vpHomogeneousMatrix(M.getTranslationVector(), R);
}
}  // namespace

double HandEdgeSearch::climb(vpHomogeneousMatrix& cMh, double start) const {
  double best = start, step = params_.climb_step_m, rot = params_.climb_step_rad;
  while (step >= params_.climb_min_m) {
    vpHomogeneousMatrix best_M = cMh;
    bool better = false;
    for (int axis = 0; axis < 3; ++axis)
      for (int sgn : {-1, 1}) {
        const vpHomogeneousMatrix cand[2] = {
            shifted(cMh, axis == 0 ? sgn * step : 0, axis == 1 ? sgn * step : 0, axis == 2 ? 2 * sgn * step : 0),
            turned(cMh, axis, sgn * rot)};
        for (const auto& M : cand) {
          const double s = score(M);
          if (s > best) {
            best = s;
            best_M = M;
            better = true;
          }
        }
      }
    if (better) {
      cMh = best_M;
    } else {
      step /= 2;
      rot /= 2;
    }
  }
  return best;
}

std::vector<HandEdgeSearch::Hypothesis> HandEdgeSearch::search(const vpHomogeneousMatrix& predicted) const {
  const HandEdgeSearchParams& p = params_;
  // The predicted orientation, and turned each way about each camera axis.
  std::vector<vpHomogeneousMatrix> orientations = {predicted};
  if (p.rot_deg > 0)
    for (int axis = 0; axis < 3; ++axis)
      for (int sgn : {-1, 1}) orientations.push_back(turned(predicted, axis, sgn * p.rot_deg * M_PI / 180));
  struct Cell {
    Hypothesis h;
    int orientation;
  };
  std::vector<Cell> grid;
  const int nxy = static_cast<int>(std::round(p.xy_half_m / p.xy_step_m)), nz = static_cast<int>(std::round(p.z_half_m / p.z_step_m));
  for (int o = 0; o < static_cast<int>(orientations.size()); ++o)
    for (int iz = -nz; iz <= nz; ++iz)
      for (int iy = -nxy; iy <= nxy; ++iy)
        for (int ix = -nxy; ix <= nxy; ++ix) {
          const vpHomogeneousMatrix M =
              shifted(orientations[static_cast<std::size_t>(o)], ix * p.xy_step_m, iy * p.xy_step_m, iz * p.z_step_m);
          if (!(M[2][3] > 0.05)) continue;
          grid.push_back({{M, score_on(M, p.grid_sample_px)}, o});
        }
  std::sort(grid.begin(), grid.end(), [](const Cell& a, const Cell& b) { return a.h.score > b.h.score; });
  // The best cells, each far enough from those already taken (in place, or
  // in orientation: the same place turned is another hypothesis).
  // The best cells of each orientation, well apart: clutter that agrees at
  // one orientation does not crowd out the hand's cells at another.
  std::vector<Cell> taken;
  std::vector<int> per(orientations.size(), 0);
  for (const Cell& c : grid) {
    if (per[static_cast<std::size_t>(c.orientation)] >= p.candidates) continue;
    bool apart = true;
    for (const Cell& k : taken) {
      const double dx = c.h.cMh[0][3] - k.h.cMh[0][3], dy = c.h.cMh[1][3] - k.h.cMh[1][3], dz = c.h.cMh[2][3] - k.h.cMh[2][3];
      apart = apart && (std::sqrt(dx * dx + dy * dy + dz * dz) >= p.separation_m || c.orientation != k.orientation);
    }
    if (!apart) continue;
    taken.push_back(c);
    ++per[static_cast<std::size_t>(c.orientation)];
  }
  std::vector<Hypothesis> kept;
  for (Cell& c : taken) {
    c.h.score = climb(c.h.cMh, score(c.h.cMh));
    kept.push_back(c.h);
  }
  std::sort(kept.begin(), kept.end(), [](const Hypothesis& a, const Hypothesis& b) { return a.score > b.score; });
  // Climbs that ended on the same pose count once.
  std::vector<Hypothesis> out;
  for (const Hypothesis& h : kept) {
    if (static_cast<int>(out.size()) >= p.keep) break;
    bool same = false;
    for (const Hypothesis& o : out) same = same || (translation_distance_m(h.cMh, o.cMh) < 0.002 && rotation_distance_rad(h.cMh, o.cMh) < 0.02);
    if (!same) out.push_back(h);
  }
  return out;
}

HandEdgeSearch::Refinement HandEdgeSearch::refine(vpHomogeneousMatrix& cMh) const {
  Refinement out;
  if (full_.empty()) return out;
  const HandEdgeSearchParams& p = params_;
  const int R = std::max(1, static_cast<int>(std::lround(p.refine_range_px)));
  // The full-size gradients around the model's projection (a tenth of the
  // image at 0.3 m), with room for the search and the pose's steps.
  cv::Rect box;
  for (const auto& [A, B] : segments(cMh))
    for (const cv::Point3d& P : {A, B})
      if (P.z > 0.02) {
        const cv::Point q(static_cast<int>(fu0_ + fpx_ * P.x / P.z), static_cast<int>(fv0_ + fpy_ * P.y / P.z));
        box = box.area() == 0 ? cv::Rect(q, cv::Size(1, 1)) : (box | cv::Rect(q, cv::Size(1, 1)));
      }
  const int margin = R + 16;
  box = cv::Rect(box.x - margin, box.y - margin, box.width + 2 * margin, box.height + 2 * margin) & cv::Rect(0, 0, full_.cols, full_.rows);
  if (box.width < 8 || box.height < 8) return out;
  cv::Mat smooth, fgx, fgy;
  cv::GaussianBlur(full_(box), smooth, cv::Size(3, 3), 0.8);
  cv::Sobel(smooth, fgx, CV_32F, 1, 0, 3);
  cv::Sobel(smooth, fgy, CV_32F, 0, 1, 3);
  const double ox = box.x, oy = box.y;  // image = box + (ox, oy)
  const int W = fgx.cols, H = fgx.rows;
  // The gradient across direction n at (x, y), bilinear between pixels.
  auto across = [&](double x, double y, double nx, double ny) {
    x -= ox;
    y -= oy;
    const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
    const float ax = static_cast<float>(x - x0), ay = static_cast<float>(y - y0);
    auto at = [&](const cv::Mat& g) {
      const float* r0 = g.ptr<float>(y0);
      const float* r1 = g.ptr<float>(y0 + 1);
      return (1 - ay) * ((1 - ax) * r0[x0] + ax * r0[x0 + 1]) + ay * ((1 - ax) * r1[x0] + ax * r1[x0 + 1]);
    };
    return std::abs(at(fgx) * nx + at(fgy) * ny);
  };
  struct Site {
    Eigen::Vector3d X;  // the model point, camera frame
    Eigen::Vector2d n;  // the projected edge's normal (image)
    double r;           // the image edge along n from the projection (px)
  };
  // Sites at pose M: `all` counts those searched, found or not.
  auto sites_at = [&](const vpHomogeneousMatrix& M, int& all) {
    std::vector<Site> found;
    all = 0;
    std::vector<double> g(static_cast<std::size_t>(2 * R + 3));
    for (const auto& [A, B] : segments(M)) {
      if (!(A.z > 0.02) || !(B.z > 0.02)) continue;
      const cv::Point2d a(fu0_ + fpx_ * A.x / A.z, fv0_ + fpy_ * A.y / A.z), b(fu0_ + fpx_ * B.x / B.z, fv0_ + fpy_ * B.y / B.z);
      const cv::Point2d d = b - a;
      const double len = std::hypot(d.x, d.y);
      if (len < 2 * p.refine_sample_px) continue;
      const Eigen::Vector2d n(-d.y / len, d.x / len);
      const int count = static_cast<int>(len / p.refine_sample_px);
      // Not at the corners: there the edge turns and the gradient is another edge's.
      for (int s = 1; s < count; ++s) {
        const double l = static_cast<double>(s) / count;
        const cv::Point3d P = A + (B - A) * l;
        const double u = fu0_ + fpx_ * P.x / P.z, v = fv0_ + fpy_ * P.y / P.z;
        const double reach = R + 2;
        if (u - ox - reach < 2 || v - oy - reach < 2 || u - ox + reach >= W - 3 || v - oy + reach >= H - 3) continue;
        ++all;
        for (int k = -R - 1; k <= R + 1; ++k) g[static_cast<std::size_t>(k + R + 1)] = across(u + k * n.x(), v + k * n.y(), n.x(), n.y());
        // The peak nearest the projection, above the floor.
        int best = 0;
        for (int k = -R; k <= R; ++k) {
          const double c = g[static_cast<std::size_t>(k + R + 1)], lo = g[static_cast<std::size_t>(k + R)], hi = g[static_cast<std::size_t>(k + R + 2)];
          if (c < p.refine_min_gradient || c < lo || !(c > hi)) continue;
          if (best == 0 || std::abs(k) < std::abs(best - (R + 1))) best = k + R + 1;
        }
        if (best == 0) continue;
        const double lo = g[static_cast<std::size_t>(best - 1)], c = g[static_cast<std::size_t>(best)], hi = g[static_cast<std::size_t>(best + 1)];
        const double den = lo - 2 * c + hi;
        const double sub = den < 0 ? std::clamp(0.5 * (lo - hi) / den, -0.5, 0.5) : 0.0;
        found.push_back({Eigen::Vector3d(P.x, P.y, P.z), n, (best - (R + 1)) + sub});
      }
    }
    return found;
  };
  // The fraction of the sites at M within a pixel of an edge, and the median distance of those.
  // cost: the truncated squared distance (2 px) averaged over the sites, those without an edge at the cap.
  auto figures = [&](const vpHomogeneousMatrix& M, std::size_t& found, double& cost) {
    int all = 0;
    const std::vector<Site> s = sites_at(M, all);
    found = s.size();
    cost = 4.0 * static_cast<double>(all - static_cast<int>(s.size()));
    std::vector<double> near;
    for (const Site& q : s) {
      cost += std::min(4.0, q.r * q.r);
      if (std::abs(q.r) < 1) near.push_back(std::abs(q.r));
    }
    cost /= std::max(1, all);
    Refinement f;
    f.sites = all;
    f.matched = all > 0 ? static_cast<double>(near.size()) / all : 0.0;
    if (!near.empty()) {
      std::nth_element(near.begin(), near.begin() + static_cast<long>(near.size() / 2), near.end());
      f.residual_px = near[near.size() / 2];
    }
    return f;
  };
  std::size_t found0 = 0;
  double cost0 = 0;
  out = figures(cMh, found0, cost0);
  vpHomogeneousMatrix M = cMh;
  int all = 0;
  for (int it = 0; it < p.refine_iterations; ++it) {
    const std::vector<Site> s = sites_at(M, all);
    if (static_cast<int>(s.size()) < p.refine_min_sites) return out;
    std::vector<double> absr;
    for (const Site& q : s) absr.push_back(std::abs(q.r));
    std::nth_element(absr.begin(), absr.begin() + static_cast<long>(absr.size() / 2), absr.end());
    const double sigma = std::max(0.3, 1.4826 * absr[absr.size() / 2]), c = 4.685 * sigma;
    Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Zero();
    for (const Site& q : s) {
      if (std::abs(q.r) >= c) continue;
      const double w = std::pow(1 - (q.r / c) * (q.r / c), 2);
      const Eigen::Vector3d& X = q.X;
      const Eigen::Vector3d du(fpx_ / X.z(), 0, -fpx_ * X.x() / (X.z() * X.z())), dv(0, fpy_ / X.z(), -fpy_ * X.y() / (X.z() * X.z()));
      const Eigen::Vector3d j = q.n.x() * du + q.n.y() * dv;
      Eigen::Matrix<double, 6, 1> J;
      J << j, X.cross(j);  // a move t + w x X of the point, camera frame
      A += w * J * J.transpose();
      b += w * J * q.r;
    }
    A.diagonal() += Eigen::Matrix<double, 6, 1>::Constant(1e-9 * A.trace());
    const Eigen::Matrix<double, 6, 1> delta = A.ldlt().solve(b);
    if (!delta.allFinite()) return out;
    const vpRotationMatrix dR(vpThetaUVector(delta[3], delta[4], delta[5]));
    const vpRotationMatrix R = dR * M.getRotationMatrix();
    const vpTranslationVector T = dR * M.getTranslationVector() + vpTranslationVector(delta[0], delta[1], delta[2]);
    M = vpHomogeneousMatrix(T, R);
    if (delta.head<3>().norm() < 1e-5 && delta.tail<3>().norm() < 1e-5) break;
  }
  std::size_t found = 0;
  double cost = 0;
  const Refinement after = figures(M, found, cost);
  // A sub-pixel step: a pose that moved far went to other edges, and one
  // whose sites lie no nearer their edges than before is no better.
  if (static_cast<int>(found) < p.refine_min_sites || !(cost < cost0) ||
      translation_distance_m(M, cMh) > p.refine_max_move_m || rotation_distance_rad(M, cMh) > p.refine_max_turn_deg * M_PI / 180)
    return out;
  out = after;
  cMh = M;
  out.moved = true;
  return out;
}

}  // namespace vsgrasp::hand
