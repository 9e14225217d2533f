#pragma once
// The robot's inaccurate proprioception: each joint reads its true angle plus
// a fixed calibration offset (drawn per episode) plus encoder noise (drawn per
// reading). This is why the hand is tracked by vision.
#include <map>
#include <random>
#include <string>
#include <vector>

namespace vsgrasp::sim {

class JointSensor {
 public:
  // Offsets ~ N(0, calibration_sigma) for every joint in `joints` except
  // those in `exact` (the hand's closure is read from the fingers).
  void reset(const std::vector<std::string>& joints, double calibration_sigma, double encoder_noise, uint64_t seed,
             const std::vector<std::string>& exact = {"RHand"});
  double offset(const std::string& joint) const;
  double read(const std::string& joint, double truth);

 private:
  std::map<std::string, double> offsets_;
  double noise_ = 0;
  std::mt19937_64 rng_;
};

}  // namespace vsgrasp::sim
