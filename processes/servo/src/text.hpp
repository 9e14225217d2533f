#pragma once
// Numbers in the servo's reasons and status texts. Own helper: C++17 has no
// std::format and {fmt} is not among this build's packages.
#include <sstream>
#include <string>

namespace vsgrasp::servo {

// v with `decimals` digits after the point ("12.5").
inline std::string fixed(double v, int decimals = 1) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(decimals);
  os << v;
  return os.str();
}

}  // namespace vsgrasp::servo
