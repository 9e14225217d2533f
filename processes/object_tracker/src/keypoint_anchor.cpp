#include "vsgrasp/object_tracker/keypoint_anchor.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "vsgrasp/vision/pose_convert.hpp"

namespace vsgrasp::object {

namespace {
std::string mm_deg(const vpHomogeneousMatrix& a, const vpHomogeneousMatrix& b) {
  const long mm = std::lround(1000 * translation_distance(a, b));
  const long deg = std::lround(180 / M_PI * rotation_distance(a, b));
  return std::to_string(mm) + " mm, " + std::to_string(deg) + " deg";
}
}  // namespace

KeypointAnchor::KeypointAnchor(const AnchorParams& params) : params_(params) {
  if (params_.every_frames < 0) throw std::invalid_argument("anchor every_frames must be >= 0");
  if (!(params_.max_tilt_rad > 0)) throw std::invalid_argument("anchor max_tilt_rad must be positive");
  if (!(params_.agree_m > 0 && params_.agree_rad > 0 && params_.confirm_m > 0 && params_.confirm_rad > 0))
    throw std::invalid_argument("anchor bounds must be positive");
}

bool KeypointAnchor::due(bool departed) {
  if (params_.every_frames <= 0) return false;
  ++since_;
  const bool early = departed && params_.early_m > 0 && since_ >= std::max(1, params_.early_min_frames);
  if (retry_ || since_ >= params_.every_frames || early) {
    if (early && !retry_ && since_ < params_.every_frames) ++counts_.early;
    since_ = 0;
    retry_ = false;
    return true;
  }
  return false;
}

double tilt_between(const vpHomogeneousMatrix& a, const vpHomogeneousMatrix& b) {
  // The model's z axis of each, in the camera frame: the third columns.
  const double dot = a[0][2] * b[0][2] + a[1][2] * b[1][2] + a[2][2] * b[2][2];
  return std::acos(std::clamp(dot, -1.0, 1.0));
}

AnchorVerdict KeypointAnchor::decide(const std::optional<vpHomogeneousMatrix>& found, const vpHomogeneousMatrix& tracked) {
  ++counts_.searches;
  const std::optional<vpHomogeneousMatrix> waiting = candidate_;
  candidate_.reset();
  if (!found) {
    ++counts_.not_found;
    reason_.clear();
    return AnchorVerdict::Kept;
  }
  if (const double tilt = tilt_between(*found, tracked); tilt > params_.max_tilt_rad) {
    // Not the box standing on the table: refused, and not waited for either.
    ++counts_.tilted;
    reason_ = "keypoints " + mm_deg(*found, tracked) + " from the tracked pose, tilted " +
              std::to_string(std::lround(180 / M_PI * tilt)) + " deg: refused";
    return AnchorVerdict::Kept;
  }
  if (translation_distance(*found, tracked) <= params_.agree_m && rotation_distance(*found, tracked) <= params_.agree_rad) {
    ++counts_.anchored;
    reason_ = "keypoints " + mm_deg(*found, tracked) + " from the tracked pose";
    return AnchorVerdict::Anchored;
  }
  if (waiting && translation_distance(*found, *waiting) <= params_.confirm_m &&
      rotation_distance(*found, *waiting) <= params_.confirm_rad) {
    ++counts_.moved;
    reason_ = "keypoints twice " + mm_deg(*found, tracked) + " from the tracked pose";
    return AnchorVerdict::Moved;
  }
  ++counts_.disagreed;
  candidate_ = found;
  retry_ = true;
  reason_ = "keypoints " + mm_deg(*found, tracked) + " from the tracked pose, waiting for the next image";
  return AnchorVerdict::Kept;
}

AnchorWindow anchor_window(const vpImage<unsigned char>& I, const vpCameraParameters& cam, const vpHomogeneousMatrix& cMo,
                           const Eigen::Vector3d& bbox_min, const Eigen::Vector3d& bbox_max, double margin, int min_side) {
  AnchorWindow w;
  w.cam = cam;
  const int W = static_cast<int>(I.getWidth()), H = static_cast<int>(I.getHeight());
  double umin = 1e9, umax = -1e9, vmin = 1e9, vmax = -1e9;
  bool in_front = margin > 0;
  for (int i = 0; i < 8 && in_front; ++i) {
    const vpColVector X{i & 1 ? bbox_max.x() : bbox_min.x(), i & 2 ? bbox_max.y() : bbox_min.y(),
                        i & 4 ? bbox_max.z() : bbox_min.z(), 1.0};
    const vpColVector c = cMo * X;
    in_front = c[2] > 0.01;
    const double u = cam.get_u0() + cam.get_px() * c[0] / c[2], v = cam.get_v0() + cam.get_py() * c[1] / c[2];
    umin = std::min(umin, u), umax = std::max(umax, u), vmin = std::min(vmin, v), vmax = std::max(vmax, v);
  }
  if (!in_front || !(umax > 0 && vmax > 0 && umin < W && vmin < H)) {
    w.image = I;
    return w;
  }
  const double mu = std::max(margin * (umax - umin), 0.5 * (min_side - (umax - umin)));
  const double mv = std::max(margin * (vmax - vmin), 0.5 * (min_side - (vmax - vmin)));
  const int u0 = std::clamp(static_cast<int>(std::floor(umin - mu)), 0, W - 1);
  const int v0 = std::clamp(static_cast<int>(std::floor(vmin - mv)), 0, H - 1);
  const int u1 = std::clamp(static_cast<int>(std::ceil(umax + mu)), u0 + 1, W);
  const int v1 = std::clamp(static_cast<int>(std::ceil(vmax + mv)), v0 + 1, H);
  w.image.resize(static_cast<unsigned>(v1 - v0), static_cast<unsigned>(u1 - u0));
  for (int r = v0; r < v1; ++r) std::copy(I[r] + u0, I[r] + u1, w.image[r - v0]);
  w.cam.initPersProjWithoutDistortion(cam.get_px(), cam.get_py(), cam.get_u0() - u0, cam.get_v0() - v0);
  w.u0 = u0;
  w.v0 = v0;
  w.whole = u0 == 0 && v0 == 0 && u1 == W && v1 == H;
  return w;
}

void KeypointAnchor::reset() {
  since_ = 0;
  retry_ = false;
  candidate_.reset();
}

}  // namespace vsgrasp::object
