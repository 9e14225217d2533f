#include "vsgrasp/object_tracker/hand_silhouette.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <urdf_model/model.h>

#include "vsgrasp/robot_model/robot_model.hpp"
#include "vsgrasp/robot_model/urdf_pose.hpp"

namespace vsgrasp::object {

namespace {

constexpr double kNearPlane = 0.02;  // m: shape points nearer the camera plane are not projected

// link_M_shape of each collision shape of `link` that is a box, cylinder or sphere.
void collision_shapes(const urdf::Link& link, const Eigen::Isometry3d& hMl, bool spheres_only, std::vector<HandShape>& out) {
  for (const auto& c : link.collision_array) {
    if (!c || !c->geometry) continue;
    HandShape s;
    s.link = link.name;
    s.hMs = hMl * urdf_pose(c->origin);
    if (const auto* b = dynamic_cast<const urdf::Box*>(c->geometry.get())) {
      if (spheres_only) continue;
      s.kind = HandShape::Kind::Box;
      s.size = Eigen::Vector3d(b->dim.x, b->dim.y, b->dim.z);
    } else if (const auto* cy = dynamic_cast<const urdf::Cylinder*>(c->geometry.get())) {
      if (spheres_only) continue;
      s.kind = HandShape::Kind::Cylinder;
      s.size = Eigen::Vector3d(cy->radius, cy->length, 0);
    } else if (const auto* sp = dynamic_cast<const urdf::Sphere*>(c->geometry.get())) {
      s.kind = HandShape::Kind::Sphere;
      s.size = Eigen::Vector3d(sp->radius, 0, 0);
    } else {
      continue;  // meshes: none on the arm of models/pepper.urdf
    }
    out.push_back(s);
  }
}

// Points on the surface of the shape grown by margin, in the shape's frame,
// enough for the convex hull of their projection to cover its silhouette.
std::vector<Eigen::Vector3d> hull_points(const HandShape& s, double margin) {
  std::vector<Eigen::Vector3d> p;
  switch (s.kind) {
    case HandShape::Kind::Box: {
      const Eigen::Vector3d h = 0.5 * s.size + Eigen::Vector3d::Constant(margin);
      for (int i = 0; i < 8; ++i) p.emplace_back(i & 1 ? h.x() : -h.x(), i & 2 ? h.y() : -h.y(), i & 4 ? h.z() : -h.z());
      break;
    }
    case HandShape::Kind::Cylinder: {
      constexpr int n = 24;
      const double r = (s.size[0] + margin) / std::cos(M_PI / n), half = 0.5 * s.size[1] + margin;
      for (int i = 0; i < n; ++i) {
        const double a = 2 * M_PI * i / n;
        for (double z : {-half, half}) p.emplace_back(r * std::cos(a), r * std::sin(a), z);
      }
      break;
    }
    case HandShape::Kind::Sphere: {
      constexpr int nlat = 8, nlon = 16;
      const double r = (s.size[0] + margin) / (std::cos(M_PI / nlon) * std::cos(M_PI / (2 * nlat)));
      for (int i = 0; i <= nlat; ++i) {
        const double lat = -M_PI / 2 + M_PI * i / nlat;
        for (int j = 0; j < nlon; ++j) {
          const double lon = 2 * M_PI * j / nlon;
          p.emplace_back(r * std::cos(lat) * std::cos(lon), r * std::cos(lat) * std::sin(lon), r * std::sin(lat));
        }
      }
      break;
    }
  }
  return p;
}

Eigen::Isometry3d to_eigen_vp(const vpHomogeneousMatrix& M) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) T.linear()(r, c) = M[r][c];
    T.translation()[r] = M[r][3];
  }
  return T;
}

// Fills the convex hull of the projected points (camera frame) into mask.
void fill_projected(const std::vector<Eigen::Vector3d>& cP, const vpCameraParameters& cam, cv::Mat& mask) {
  std::vector<cv::Point2f> uv;
  uv.reserve(cP.size());
  for (const auto& X : cP) {
    if (!(X.z() > kNearPlane)) continue;
    uv.emplace_back(static_cast<float>(cam.get_u0() + cam.get_px() * X.x() / X.z()),
                    static_cast<float>(cam.get_v0() + cam.get_py() * X.y() / X.z()));
  }
  if (uv.size() < 3) return;
  std::vector<cv::Point2f> hull;
  cv::convexHull(uv, hull);
  // Far outside the image the polygon is clipped by OpenCV; keep the numbers sane.
  std::vector<cv::Point> poly;
  poly.reserve(hull.size());
  const float lim = 1e5f;
  for (const auto& q : hull)
    poly.emplace_back(cvRound(std::max(-lim, std::min(lim, q.x))), cvRound(std::max(-lim, std::min(lim, q.y))));
  cv::fillConvexPoly(mask, poly, cv::Scalar(255), cv::LINE_8);
}

}  // namespace

HandSilhouette HandSilhouette::from_model(const RobotModel& model, const std::string& hand_link,
                                          const std::string& forearm_link) {
  const auto urdf = model.urdf();
  if (!urdf) throw RobotModelError(model.source() + ": no URDF");
  const urdf::LinkConstSharedPtr forearm = urdf->getLink(forearm_link);
  if (!forearm) throw RobotModelError(model.source() + ": no link " + forearm_link);
  if (!model.has_link(hand_link)) throw RobotModelError(model.source() + ": no link " + hand_link);

  // The hand's opening: the joint the finger joints mimic (RHand), at its
  // limits and half way.
  std::vector<std::pair<std::string, double>> openings;  // mimicked joint, value
  std::string mimicked;
  for (const auto& [name, j] : model.joints())
    if (!j.mimic_joint.empty()) mimicked = j.mimic_joint;
  if (!mimicked.empty() && model.has_joint(mimicked)) {
    const JointInfo& h = model.joint(mimicked);
    for (double f : {0.0, 0.5, 1.0}) openings.emplace_back(mimicked, h.lower + f * (h.upper - h.lower));
  } else {
    openings.emplace_back("", 0.0);
  }

  // forearm_M_link at an opening; *moves: a mimic joint lies on the way.
  auto pose_in_forearm = [&](const std::string& link, double opening, bool* moves) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    std::string l = link;
    if (moves) *moves = false;
    while (l != forearm_link) {
      const JointInfo* j = model.parent_joint(l);
      if (!j) throw RobotModelError(model.source() + ": " + link + " is not below " + forearm_link);
      double q = 0;
      if (!j->mimic_joint.empty()) {
        q = j->mimic_multiplier * opening + j->mimic_offset;
        if (moves) *moves = true;
      }
      T = j->origin * (j->moving() ? joint_motion(*j, q) : Eigen::Isometry3d::Identity()) * T;
      l = j->parent_link;
    }
    return T;
  };
  const Eigen::Isometry3d fMh = pose_in_forearm(hand_link, openings.front().second, nullptr);
  const Eigen::Isometry3d hMf = fMh.inverse();

  std::vector<HandShape> shapes;
  // The forearm's subtree, depth first.
  std::vector<urdf::LinkConstSharedPtr> stack{forearm};
  while (!stack.empty()) {
    const urdf::LinkConstSharedPtr link = stack.back();
    stack.pop_back();
    for (const auto& c : link->child_links) stack.push_back(c);
    bool moves = false;
    pose_in_forearm(link->name, openings.front().second, &moves);
    for (std::size_t k = 0; k < (moves ? openings.size() : 1); ++k)
      collision_shapes(*link, hMf * pose_in_forearm(link->name, openings[k].second, nullptr), false, shapes);
  }
  // The elbow: the forearm's parent link, its spheres (symmetric about any
  // axis through their centre: the elbow roll does not move them).
  if (const JointInfo* j = model.parent_joint(forearm_link)) {
    if (const urdf::LinkConstSharedPtr elbow = urdf->getLink(j->parent_link)) {
      const Eigen::Isometry3d fMe = (j->origin * (j->moving() ? joint_motion(*j, 0) : Eigen::Isometry3d::Identity())).inverse();
      collision_shapes(*elbow, hMf * fMe, true, shapes);
    }
  }
  if (shapes.empty()) throw RobotModelError(model.source() + ": no collision shapes below " + forearm_link);
  return HandSilhouette(std::move(shapes));
}

cv::Mat HandSilhouette::mask(const vpHomogeneousMatrix& cMh, const vpCameraParameters& cam, int width, int height,
                             double margin_m, int margin_px) const {
  cv::Mat m(height, width, CV_8UC1, cv::Scalar(0));
  const Eigen::Isometry3d cTh = to_eigen_vp(cMh);
  for (const HandShape& s : shapes_) {
    const Eigen::Isometry3d cTs = cTh * s.hMs;
    std::vector<Eigen::Vector3d> pts = hull_points(s, margin_m);
    for (auto& p : pts) p = cTs * p;
    fill_projected(pts, cam, m);
  }
  if (margin_px > 0)
    cv::dilate(m, m, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * margin_px + 1, 2 * margin_px + 1)));
  return m;
}

double visible_fraction(const vpHomogeneousMatrix& cMo, const vpCameraParameters& cam, const Eigen::Vector3d& bbox_min,
                        const Eigen::Vector3d& bbox_max, const cv::Mat& hand) {
  if (hand.empty()) return 1.0;
  const Eigen::Isometry3d cTo = to_eigen_vp(cMo);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 8; ++i)
    pts.push_back(cTo * Eigen::Vector3d(i & 1 ? bbox_max.x() : bbox_min.x(), i & 2 ? bbox_max.y() : bbox_min.y(),
                                        i & 4 ? bbox_max.z() : bbox_min.z()));
  cv::Mat box(hand.size(), CV_8UC1, cv::Scalar(0));
  fill_projected(pts, cam, box);
  const int all = cv::countNonZero(box);
  if (all == 0) return 0.0;
  cv::Mat seen;
  cv::bitwise_and(box, ~hand, seen);
  return static_cast<double>(cv::countNonZero(seen)) / all;
}

}  // namespace vsgrasp::object
