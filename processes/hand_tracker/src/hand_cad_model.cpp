#include "vsgrasp/hand_tracker/hand_cad_model.hpp"

#include <urdf_model/model.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iomanip>
#include <map>
#include <sstream>

#include "vsgrasp/robot_model/urdf_pose.hpp"

namespace vsgrasp::hand {

namespace {

// The 8 corners of a box (bit 0: +x, bit 1: +y, bit 2: +z) and its 6 faces.
void add_box(HandCadModel& m, const Eigen::Isometry3d& hMv, const Eigen::Vector3d& size) {
  const int base = static_cast<int>(m.points.size());
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d c(((i & 1) ? 0.5 : -0.5) * size.x(), ((i & 2) ? 0.5 : -0.5) * size.y(), ((i & 4) ? 0.5 : -0.5) * size.z());
    m.points.push_back(hMv * c);
  }
  const Eigen::Vector3d centre = hMv.translation();
  // Each face's corners in cyclic order; turned so that the normal points out.
  const int quads[6][4] = {{0, 2, 6, 4}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 5, 7, 6}};
  for (const auto& q : quads) {
    std::vector<int> f = {base + q[0], base + q[1], base + q[2], base + q[3]};
    const Eigen::Vector3d &p0 = m.points[f[0]], &p1 = m.points[f[1]], &p2 = m.points[f[2]];
    const Eigen::Vector3d n = (p1 - p0).cross(p2 - p1);
    const Eigen::Vector3d mid = 0.25 * (m.points[f[0]] + m.points[f[1]] + m.points[f[2]] + m.points[f[3]]);
    if (n.dot(mid - centre) < 0) std::reverse(f.begin(), f.end());
    m.faces.push_back(f);
  }
}

void add_cylinder(HandCadModel& m, const Eigen::Isometry3d& hMv, double radius, double length) {
  const int a = static_cast<int>(m.points.size());
  m.points.push_back(hMv * Eigen::Vector3d(0, 0, -0.5 * length));
  m.points.push_back(hMv * Eigen::Vector3d(0, 0, 0.5 * length));
  m.cylinders.push_back({a, a + 1, radius});
}

std::string fmt3(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(4) << v.x() << " " << v.y() << " " << v.z();
  return s.str();
}

}  // namespace

HandCadModel make_hand_cad_model(const RobotModel& model, const HandCadOptions& o) {
  const auto urdf = model.urdf();
  if (!urdf) throw RobotModelError(model.source() + ": no URDF model");
  for (const std::string& l : {o.hand_link, o.wrist_link})
    if (!model.has_link(l)) throw RobotModelError(model.source() + ": no link '" + l + "'");
  const Eigen::Isometry3d wMh = model.fixed_transform(o.wrist_link, o.hand_link);
  const Eigen::Isometry3d hMw = wMh.inverse();
  const JointInfo& hand = model.joint(o.hand_joint);
  const double q_hand = std::clamp(o.opening, hand.lower, hand.upper);

  // Each joint below the wrist at the opening: mimics of the hand joint
  // follow it, fixed joints are fixed, anything else cannot be modelled.
  auto position = [&](const JointInfo& j) -> double {
    if (!j.moving()) return 0;
    if (j.name == o.hand_joint) return q_hand;
    if (j.mimic_joint == o.hand_joint)
      return std::clamp(j.mimic_multiplier * q_hand + j.mimic_offset, j.lower, j.upper);
    throw RobotModelError(model.source() + ": joint '" + j.name + "' below " + o.wrist_link +
                          " moves on its own: the hand model cannot hold it");
  };
  std::map<std::string, std::vector<const JointInfo*>> children;
  for (const auto& [name, j] : model.joints()) children[j.parent_link].push_back(&j);

  HandCadModel m;
  Eigen::AlignedBox3d outline;  // the fingers' visuals, hand frame
  std::vector<std::string> outline_links;
  auto add_visuals = [&](const std::string& link, const Eigen::Isometry3d& wMl, bool finger) {
    const auto it = urdf->links_.find(link);
    if (it == urdf->links_.end()) return;
    for (const std::string& x : o.exclude)
      if (!x.empty() && link.compare(0, x.size(), x) == 0) return;
    for (const auto& v : it->second->visual_array) {
      if (!v || !v->geometry) continue;
      if (v->material_name == "vsgrasp_hand_plate") continue;  // the markers: not part of the hand
      const Eigen::Isometry3d hMv = hMw * wMl * urdf_pose(v->origin);
      if (finger && o.finger_outline) {
        if (v->geometry->type != urdf::Geometry::BOX)
          throw RobotModelError(model.source() + ": link '" + link + "': a finger visual that is not a box");
        const auto& b = static_cast<const urdf::Box&>(*v->geometry);
        for (int i = 0; i < 8; ++i)
          outline.extend(hMv * Eigen::Vector3d(((i & 1) ? 0.5 : -0.5) * b.dim.x, ((i & 2) ? 0.5 : -0.5) * b.dim.y,
                                               ((i & 4) ? 0.5 : -0.5) * b.dim.z));
        if (outline_links.empty() || outline_links.back() != link) outline_links.push_back(link);
        continue;
      }
      switch (v->geometry->type) {
        case urdf::Geometry::BOX: {
          const auto& b = static_cast<const urdf::Box&>(*v->geometry);
          add_box(m, hMv, Eigen::Vector3d(b.dim.x, b.dim.y, b.dim.z));
          m.parts.push_back(link + ": box " + fmt3(Eigen::Vector3d(b.dim.x, b.dim.y, b.dim.z)) + " at " + fmt3(hMv.translation()));
          break;
        }
        case urdf::Geometry::CYLINDER: {
          const auto& c = static_cast<const urdf::Cylinder&>(*v->geometry);
          add_cylinder(m, hMv, c.radius, c.length);
          std::ostringstream s;
          s << link << ": cylinder r " << c.radius << " length " << c.length << " at " << fmt3(hMv.translation());
          m.parts.push_back(s.str());
          break;
        }
        default:
          throw RobotModelError(model.source() + ": link '" + link + "': only box and cylinder visuals go into the hand model");
      }
    }
  };
  // The wrist and everything below it.
  std::function<void(const std::string&, const Eigen::Isometry3d&)> walk = [&](const std::string& link,
                                                                                const Eigen::Isometry3d& wMl) {
    bool moves = false;  // a moving joint between the wrist and this link: a finger
    for (const JointInfo* p = model.parent_joint(link); p && p->child_link != o.wrist_link; p = model.parent_joint(p->parent_link))
      moves = moves || p->moving();
    if (o.fingers || !moves) add_visuals(link, wMl, moves);
    for (const JointInfo* j : children[link]) walk(j->child_link, wMl * j->origin * joint_motion(*j, position(*j)));
  };
  walk(o.wrist_link, Eigen::Isometry3d::Identity());
  if (!outline.isEmpty()) {
    Eigen::Isometry3d hMv = Eigen::Isometry3d::Identity();
    hMv.translation() = outline.center();
    add_box(m, hMv, outline.sizes());
    m.parts.push_back("fingers' outline (" + std::to_string(outline_links.size()) + " links from " + outline_links.front() +
                      " to " + outline_links.back() + "): box " + fmt3(outline.sizes()) + " at " + fmt3(outline.center()));
  }

  if (o.forearm) {
    // The forearm's visuals, if they are cylinders about the wrist joint's
    // axis (the outline RWristYaw does not change).
    const JointInfo* wj = model.parent_joint(o.wrist_link);
    if (!wj) throw RobotModelError(model.source() + ": " + o.wrist_link + " has no parent link");
    const Eigen::Isometry3d fMw = wj->origin;  // at joint 0
    const Eigen::Vector3d axis_w = wj->axis;   // the joint's axis, through the wrist origin
    const auto it = urdf->links_.find(wj->parent_link);
    if (it != urdf->links_.end())
      for (const auto& v : it->second->visual_array) {
        if (!v || !v->geometry) continue;
        if (v->geometry->type != urdf::Geometry::CYLINDER)
          throw RobotModelError(model.source() + ": link '" + wj->parent_link + "': a forearm visual that is not a cylinder");
        const Eigen::Isometry3d wMv = fMw.inverse() * urdf_pose(v->origin);
        const Eigen::Vector3d a = wMv.linear().col(2), c = wMv.translation();
        const double off_axis = (c - c.dot(axis_w) * axis_w).norm();
        if (std::abs(std::abs(a.dot(axis_w)) - 1) > 1e-6 || off_axis > 1e-6)
          throw RobotModelError(model.source() + ": link '" + wj->parent_link + "': a cylinder off the axis of " + wj->name);
        const auto& cy = static_cast<const urdf::Cylinder&>(*v->geometry);
        const Eigen::Isometry3d hMv = hMw * wMv;
        add_cylinder(m, hMv, cy.radius, cy.length);
        std::ostringstream s;
        s << wj->parent_link << ": cylinder r " << cy.radius << " length " << cy.length << " at " << fmt3(hMv.translation());
        m.parts.push_back(s.str());
      }
  }
  if (m.faces.empty() && m.cylinders.empty()) throw RobotModelError(model.source() + ": no visual geometry for the hand model");
  return m;
}

void write_cao(std::ostream& os, const HandCadModel& m, const std::vector<std::string>& comment) {
  os << "V1\n";
  for (const auto& c : comment) os << "# " << c << "\n";
  for (const auto& p : m.parts) os << "#   " << p << "\n";
  os << "# 3D points\n" << m.points.size() << "\n";
  os << std::fixed << std::setprecision(5);
  for (const auto& p : m.points) {
    auto z = [](double v) { return std::abs(v) < 5e-6 ? 0.0 : v; };  // no "-0.00000"
    os << z(p.x()) << " " << z(p.y()) << " " << z(p.z()) << "\n";
  }
  os << "# 3D lines\n0\n# Faces from 3D lines\n0\n";
  os << "# Faces from 3D points\n" << m.faces.size() << "\n";
  for (const auto& f : m.faces) {
    os << f.size();
    for (int i : f) os << " " << i;
    os << "\n";
  }
  os << "# 3D cylinders\n" << m.cylinders.size() << "\n";
  for (const auto& c : m.cylinders) os << c.a << " " << c.b << " " << c.radius << "\n";
  os << "# 3D circles\n0\n";
}

}  // namespace vsgrasp::hand
