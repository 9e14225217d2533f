#include "vsgrasp/report/figures.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace vsgrasp::report {

double percentile(std::vector<double> sample, double p) {
  if (sample.empty()) return std::nan("");
  std::sort(sample.begin(), sample.end());
  const double index = std::round(std::clamp(p, 0.0, 1.0) * static_cast<double>(sample.size() - 1));
  return sample[static_cast<std::size_t>(index)];
}

double rounded(double v, int decimals) {
  if (!std::isfinite(v)) return v;
  const double scale = std::pow(10.0, decimals);
  return std::round(v * scale) / scale;
}

std::string figure_text(double v, int decimals, const std::string& unit, const std::string& missing) {
  if (!std::isfinite(v)) return missing;
  return unit.empty() ? fmt::format("{:.{}f}", v, decimals) : fmt::format("{:.{}f} {}", v, decimals, unit);
}

}  // namespace vsgrasp::report
