#include "vsgrasp/servo/object_follow.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <visp3/core/vpThetaUVector.h>

#include "text.hpp"

namespace vsgrasp::servo {

void ObjectFollowOptions::validate() const {
  auto non_negative = [](double v, const char* what) {
    if (!std::isfinite(v) || v < 0) throw std::invalid_argument(std::string(what) + " must be >= 0");
  };
  non_negative(filter_time, "follow_filter_time");
  non_negative(max_speed, "follow_max_speed");
  non_negative(max_angular_speed, "follow_max_angular_speed");
  if (!std::isfinite(gate_translation) || !(gate_translation > 0))
    throw std::invalid_argument("follow_gate_translation must be > 0");
  if (!std::isfinite(gate_rotation) || !(gate_rotation > 0))
    throw std::invalid_argument("follow_gate_rotation must be > 0");
  if (reanchor_images < 1) throw std::invalid_argument("follow_reanchor_images must be >= 1");
}

double ObjectFollow::distance(const vpHomogeneousMatrix& a, const vpHomogeneousMatrix& b) {
  return std::sqrt(std::pow(a[0][3] - b[0][3], 2) + std::pow(a[1][3] - b[1][3], 2) + std::pow(a[2][3] - b[2][3], 2));
}

double ObjectFollow::angle(const vpHomogeneousMatrix& a, const vpHomogeneousMatrix& b) {
  const vpThetaUVector tu((a.inverse() * b).getRotationMatrix());
  return std::sqrt(tu[0] * tu[0] + tu[1] * tu[1] + tu[2] * tu[2]);
}

void ObjectFollow::anchor(const vpHomogeneousMatrix& tMo, int64_t utime) {
  anchored_ = true;
  contradicted_ = false;
  why_.clear();
  tMo_ = tMo;
  accepted_utime_ = last_utime_ = utime;
  candidates_ = 0;
}

void ObjectFollow::clear() {
  anchored_ = contradicted_ = false;
  why_.clear();
  candidates_ = 0;
  accepted_utime_ = last_utime_ = 0;
}

bool ObjectFollow::within_gate(const vpHomogeneousMatrix& from, const vpHomogeneousMatrix& to, double dt, double* d,
                               double* bound) const {
  *d = distance(from, to);
  *bound = o_.gate_translation + o_.max_speed * dt;
  return *d <= *bound && angle(from, to) <= o_.gate_rotation + o_.max_angular_speed * dt;
}

ObjectFollow::Verdict ObjectFollow::update(const vpHomogeneousMatrix& tMo_m, int64_t utime, std::string* why) {
  if (why) why->clear();
  if (!anchored_) {
    anchor(tMo_m, utime);
    return Verdict::Anchored;
  }
  last_utime_ = utime;
  // The time the box may have moved for: since the last accepted image, up to
  // the first of the contradicting ones (they are evidence, not time to drift).
  if (!contradicted_) contradicted_since_ = utime;
  const double dt = std::max(0.0, static_cast<double>(contradicted_since_ - accepted_utime_) * 1e-6);
  double d = 0, bound = 0;
  if (within_gate(tMo_, tMo_m, dt, &d, &bound)) {
    const double a = o_.filter_time > 0 ? 1.0 - std::exp(-dt / o_.filter_time) : 1.0;
    const vpThetaUVector tu((tMo_.inverse() * tMo_m).getRotationMatrix());
    const vpRotationMatrix R = tMo_.getRotationMatrix() * vpRotationMatrix(vpThetaUVector(a * tu[0], a * tu[1], a * tu[2]));
    const vpTranslationVector t(tMo_[0][3] + a * (tMo_m[0][3] - tMo_[0][3]), tMo_[1][3] + a * (tMo_m[1][3] - tMo_[1][3]),
                                tMo_[2][3] + a * (tMo_m[2][3] - tMo_[2][3]));
    tMo_.buildFrom(t, R);
    accepted_utime_ = utime;
    contradicted_ = false;
    why_.clear();
    candidates_ = 0;
    return Verdict::Accepted;
  }
  contradicted_ = true;
  why_ = "object pose contradicts the followed one: " + fixed(d * 1e3, 0) + " mm, " +
           fixed(angle(tMo_, tMo_m) * 180 / M_PI, 1) + " deg after " + fixed(dt * 1e3, 0) + " ms (bound " +
           fixed(bound * 1e3, 0) + " mm)";
  if (why) *why = why_;
  // A run of contradicting poses that agree among themselves: the box is there now.
  double dc = 0, bc = 0;
  const double dtc = std::max(0.0, static_cast<double>(utime - candidate_utime_) * 1e-6);
  if (candidates_ > 0 && within_gate(candidate_, tMo_m, dtc, &dc, &bc))
    ++candidates_;
  else
    candidates_ = 1;
  candidate_ = tMo_m;
  candidate_utime_ = utime;
  if (candidates_ >= o_.reanchor_images) {
    anchor(tMo_m, utime);
    return Verdict::Reanchored;
  }
  return Verdict::Contradicted;
}

}  // namespace vsgrasp::servo
