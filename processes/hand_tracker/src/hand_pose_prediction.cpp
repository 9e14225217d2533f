#include "vsgrasp/hand_tracker/hand_pose_prediction.hpp"

#include <cmath>
#include <cstdlib>

namespace vsgrasp::hand {

namespace {
vpHomogeneousMatrix vp_of(const Eigen::Isometry3d& T) {
  vpHomogeneousMatrix M;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) M[r][c] = T.matrix()(r, c);
  return M;
}
constexpr int64_t kKeepUs = 2000000;
}  // namespace

HandPosePrediction::HandPosePrediction(std::shared_ptr<const RobotModel> model, const std::string& camera_link,
                                       const std::string& hand_link, const std::string& torso_link)
    : model_(std::move(model)), head_(model_->chain(torso_link, camera_link)), arm_(model_->chain(torso_link, hand_link)) {}

HandPrediction HandPosePrediction::from_joints(const Eigen::VectorXd& head_q, const Eigen::VectorXd& arm_q, int64_t utime) const {
  HandPrediction p;
  p.tMc = vp_of(head_.fk(head_q));
  p.tMh = vp_of(arm_.fk(arm_q));
  p.utime = utime;
  return p;
}

bool HandPosePrediction::add(const joint_state_t& js, std::string* why) {
  auto read = [&](const KinematicChain& chain, Eigen::VectorXd& q) {
    q.resize(static_cast<Eigen::Index>(chain.dof()));
    for (std::size_t i = 0; i < chain.dof(); ++i) {
      const std::string& name = chain.joint_names()[i];
      bool found = false;
      const std::size_t n = std::min<std::size_t>(js.name.size(), js.position.size());
      for (std::size_t k = 0; k < n && !found; ++k)
        if (js.name[k] == name) {
          if (!std::isfinite(js.position[k])) {
            if (why) *why = "joint " + name + " is not finite";
            return false;
          }
          q[static_cast<Eigen::Index>(i)] = js.position[k];
          found = true;
        }
      if (!found) {
        if (why) *why = "no joint " + name + " in the joint state";
        return false;
      }
    }
    return true;
  };
  Eigen::VectorXd hq, aq;
  if (!read(head_, hq) || !read(arm_, aq)) return false;
  // Readings arrive in order; one from before the last (a restarted source) starts the history again.
  if (!history_.empty() && js.utime < history_.back().utime) history_.clear();
  history_.push_back(from_joints(hq, aq, js.utime));
  while (!history_.empty() && history_.front().utime < js.utime - kKeepUs) history_.pop_front();
  return true;
}

std::optional<HandPrediction> HandPosePrediction::at(int64_t utime, int64_t max_gap_us) const {
  const HandPrediction* best = nullptr;
  for (const auto& p : history_)
    if (!best || std::llabs(p.utime - utime) < std::llabs(best->utime - utime)) best = &p;
  if (!best || std::llabs(best->utime - utime) > max_gap_us) return std::nullopt;
  return *best;
}

}  // namespace vsgrasp::hand
