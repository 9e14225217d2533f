#include "vsgrasp/report/json_report.hpp"

#include <cmath>

namespace vsgrasp::report {

Json whole_number(double v) {
  if (!std::isfinite(v)) return nullptr;
  return static_cast<long long>(std::llround(v));
}

void write_json(std::ostream& os, const Json& j) {
  os << j.dump(2, ' ', false, Json::error_handler_t::replace) << "\n";
}

}  // namespace vsgrasp::report
