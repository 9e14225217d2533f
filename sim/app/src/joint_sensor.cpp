#include "vsgrasp/sim_app/joint_sensor.hpp"

#include <algorithm>

namespace vsgrasp::sim {

void JointSensor::reset(const std::vector<std::string>& joints, double sigma, double noise, uint64_t seed,
                        const std::vector<std::string>& exact) {
  rng_.seed(seed ^ 0x9e3779b97f4a7c15ULL);
  offsets_.clear();
  std::normal_distribution<double> n(0.0, 1.0);
  for (const auto& j : joints) {
    const double draw = n(rng_);
    const bool is_exact = std::find(exact.begin(), exact.end(), j) != exact.end();
    offsets_[j] = is_exact ? 0.0 : sigma * draw;
  }
  noise_ = noise;
}

double JointSensor::offset(const std::string& joint) const {
  auto it = offsets_.find(joint);
  return it == offsets_.end() ? 0.0 : it->second;
}

double JointSensor::read(const std::string& joint, double truth) {
  const double n = noise_ > 0 ? std::normal_distribution<double>(0.0, noise_)(rng_) : 0.0;
  return truth + offset(joint) + (joint == "RHand" ? 0.0 : n);
}

}  // namespace vsgrasp::sim
