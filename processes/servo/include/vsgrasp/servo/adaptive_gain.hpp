#pragma once
// The paper's adaptive gain lambda(|e|) = (l0 - linf) exp(-l0' |e| / (l0 - linf)) + linf,
// as ViSP's vpAdaptiveGain(l0, linf, l0') computes it (on the infinity norm of e).
#include <stdexcept>
#include <string>

namespace vsgrasp::servo {

struct AdaptiveGainParams {
  double l0 = 0.6;     // gain at |e| = 0
  double linf = 0.1;   // gain as |e| -> infinity
  double l0_slope = 3; // l0': slope at |e| = 0
  // Throws std::invalid_argument unless 0 < linf <= l0 and l0' > 0, all finite.
  void validate(const std::string& what) const;
};

}  // namespace vsgrasp::servo
