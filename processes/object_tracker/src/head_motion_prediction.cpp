#include "vsgrasp/object_tracker/head_motion_prediction.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "vsgrasp/vision/pose_convert.hpp"

namespace vsgrasp::object {

namespace {
// The planar base's joints of the URDF, read from the joint state's odometry.
int odometry_index(const std::string& joint) {
  if (joint == "BaseX") return 0;
  if (joint == "BaseY") return 1;
  if (joint == "BaseYaw") return 2;
  return -1;
}

const RobotModel& required(const std::shared_ptr<const RobotModel>& model) {
  if (!model) throw std::invalid_argument("HeadMotionPrediction: no robot model");
  return *model;
}
}  // namespace

HeadMotionPrediction::HeadMotionPrediction(std::shared_ptr<const RobotModel> model, HeadMotionParams params)
    : model_(std::move(model)),
      chain_(required(model_).chain("odom", "CameraBottom_optical_frame")),
      params_(params) {
  if (!(params_.state_bound_us >= 0) || !(params_.keep_s > 0))
    throw std::invalid_argument("HeadMotionPrediction: the bound must be >= 0 and the history > 0 s");
}

void HeadMotionPrediction::on_robot_state(const joint_state_t& m) {
  Eigen::VectorXd q(static_cast<Eigen::Index>(chain_.dof()));
  for (std::size_t i = 0; i < chain_.dof(); ++i) {
    const std::string& name = chain_.joint_names()[i];
    double v = NAN;
    if (const int o = odometry_index(name); o >= 0) {
      v = m.base_odometry[o];
    } else {
      for (std::size_t k = 0; k < m.name.size() && k < m.position.size(); ++k)
        if (m.name[k] == name) {
          v = m.position[k];
          break;
        }
    }
    if (!std::isfinite(v)) return;  // without this joint (or not finite): no reading
    q[static_cast<Eigen::Index>(i)] = v;
  }
  if (!states_.empty() && m.utime <= states_.back().utime) {
    if (m.utime == states_.back().utime) return;
    states_.clear();  // time went back: a new episode
  }
  states_.push_back(Reading{m.utime, q});
  const int64_t keep_us = static_cast<int64_t>(params_.keep_s * 1e6);
  while (states_.size() > 2 && states_.front().utime < m.utime - keep_us) states_.pop_front();
  while (states_.size() > std::max<std::size_t>(params_.max_readings, 2)) states_.pop_front();
}

vpHomogeneousMatrix HeadMotionPrediction::fk(const Eigen::VectorXd& q) const { return to_vp(to_pose(chain_.fk(q))); }

std::optional<vpHomogeneousMatrix> HeadMotionPrediction::wMc(int64_t utime) const {
  if (states_.empty()) return std::nullopt;
  // The first reading after utime, and the one at or before it.
  const auto after = std::upper_bound(states_.begin(), states_.end(), utime,
                                      [](int64_t t, const Reading& r) { return t < r.utime; });
  const Reading* b = after != states_.end() && after->utime - utime <= params_.state_bound_us ? &*after : nullptr;
  const Reading* a = nullptr;
  if (after != states_.begin()) {
    const Reading& before = *(after - 1);
    if (utime - before.utime <= params_.state_bound_us) a = &before;
  }
  if (a && b) {
    const double w = static_cast<double>(utime - a->utime) / static_cast<double>(b->utime - a->utime);
    Eigen::VectorXd q = a->q;
    for (std::size_t i = 0; i < chain_.dof(); ++i) {
      const auto k = static_cast<Eigen::Index>(i);
      double d = b->q[k] - a->q[k];
      if (chain_.joint(i).type == JointInfo::Type::Continuous) d = std::remainder(d, 2 * M_PI);  // the short way round
      q[k] = a->q[k] + w * d;
    }
    return fk(q);
  }
  if (a) return fk(a->q);
  if (b) return fk(b->q);
  return std::nullopt;
}

std::optional<vpHomogeneousMatrix> HeadMotionPrediction::cMc(int64_t from_utime, int64_t to_utime) {
  const std::optional<vpHomogeneousMatrix> from = wMc(from_utime), to = wMc(to_utime);
  if (!from || !to) {
    ++counts_.no_state;
    return std::nullopt;
  }
  ++counts_.predicted;
  return to->inverse() * *from;
}

}  // namespace vsgrasp::object
