#include "vsgrasp/trials/trial_record.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>

#include "vsgrasp/sim_status_t.hpp"

namespace vsgrasp::trials {

double percentile_of(std::vector<double> v, double q) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const double rank = std::ceil(q * static_cast<double>(v.size()));
  const std::size_t k = static_cast<std::size_t>(std::max(1.0, rank)) - 1;
  return v[std::min(k, v.size() - 1)];
}

int64_t stale_in_vision_states(const TrialRecord& r) {
  int64_t n = 0;
  for (const auto& [state, count] : r.stale_by_state)
    for (const char* v : kVisionStates)
      if (state == v) n += count;
  return n;
}

int64_t stale_in_vision_states(const std::string& list) {
  int64_t n = 0;
  std::size_t start = 0;
  while (start < list.size()) {
    std::size_t end = list.find(';', start);
    if (end == std::string::npos) end = list.size();
    const std::string item = list.substr(start, end - start);
    const std::size_t colon = item.rfind(':');
    if (colon != std::string::npos)
      for (const char* v : kVisionStates)
        if (item.compare(0, colon, v) == 0 && std::char_traits<char>::length(v) == colon)
          n += std::atoll(item.c_str() + colon + 1);
    start = end + 1;
  }
  return n;
}

std::string format_stale_by_state(const TrialRecord& r) {
  std::string out;
  for (const auto& [state, count] : r.stale_by_state)
    out += (out.empty() ? "" : ";") + state + ":" + std::to_string(count);
  return out;
}

double stage_seconds(const TrialRecord& r, const std::string& name) {
  for (const auto& s : r.stages)
    if (s.name == name) return s.seconds;
  return 0.0;
}

std::string failure_category(const std::string& cause) {
  std::string out;
  bool in_number = false;
  for (std::size_t i = 0; i < cause.size(); ++i) {
    const char c = cause[i];
    const bool digit = std::isdigit(static_cast<unsigned char>(c)) != 0;
    const bool number_char =
        digit || (in_number && c == '.' && i + 1 < cause.size() && std::isdigit(static_cast<unsigned char>(cause[i + 1])));
    const bool sign = (c == '-' || c == '+') && i + 1 < cause.size() &&
                      std::isdigit(static_cast<unsigned char>(cause[i + 1])) &&
                      (i == 0 || cause[i - 1] == ' ' || cause[i - 1] == '(');
    if (number_char || sign) {
      if (!in_number) out += '#';
      in_number = true;
    } else {
      in_number = false;
      out += c;
    }
  }
  return out;
}

std::string outcome_name(int8_t o) {
  switch (o) {
    case sim_status_t::OUTCOME_NONE: return "NONE";
    case sim_status_t::OUTCOME_LIFTING: return "LIFTING";
    case sim_status_t::OUTCOME_SUCCESS: return "SUCCESS";
    case sim_status_t::OUTCOME_DROPPED: return "DROPPED";
    case sim_status_t::OUTCOME_KNOCKED: return "KNOCKED";
    default: return "OUTCOME_" + std::to_string(o);
  }
}

trial_result_t to_trial_result(const TrialRecord& r, int64_t utime) {
  trial_result_t m;
  m.utime = utime;
  m.trial = r.spec.index;
  m.seed = r.spec.seed;
  m.mode = r.spec.mode;
  m.success = r.success;
  m.time_to_grasp = r.time_to_grasp;
  m.total_time = r.total_time;
  m.nstages = static_cast<int32_t>(r.stages.size());
  for (const auto& s : r.stages) {
    m.stage_name.push_back(s.name);
    m.stage_time.push_back(s.seconds);
  }
  m.final_error_translation = r.final_error_translation;
  m.final_error_rotation = r.final_error_rotation;
  m.min_joint_limit_margin = r.min_joint_limit_margin;
  m.gain[0] = r.spec.override_gain ? r.spec.arm_gain.l0 : kNaN;
  m.gain[1] = r.spec.override_gain ? r.spec.arm_gain.linf : kNaN;
  m.gain[2] = r.spec.override_gain ? r.spec.arm_gain.l0_slope : kNaN;
  m.failure_cause = r.failure_cause;
  return m;
}

}  // namespace vsgrasp::trials
