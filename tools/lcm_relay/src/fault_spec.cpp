#include "vsgrasp/lcm_relay/fault_spec.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace vsgrasp::relay {

namespace {

double number(const std::string& spec, const std::string& key, const std::string& text) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (text.empty() || used != text.size() || !std::isfinite(v))
    throw FaultSpecError("--fault '" + spec + "': " + key + "='" + text + "' is not a number");
  return v;
}

void in_range(const std::string& spec, const std::string& key, double v, double lo, double hi, bool open_lo = false) {
  if (v < lo || v > hi || (open_lo && v == lo)) {
    std::ostringstream os;
    os << "--fault '" << spec << "': " << key << "=" << v << " is outside " << (open_lo ? "(" : "[") << lo << ", " << hi
       << "]";
    throw FaultSpecError(os.str());
  }
}

}  // namespace

FaultRule parse_fault_spec(const std::string& spec) {
  const std::size_t colon = spec.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 >= spec.size())
    throw FaultSpecError("--fault '" + spec + "': expected PATTERN:key=value[,key=value...] (keys: drop, delay, "
                         "jitter, duplicate, reorder, gap)");
  const std::string pattern = spec.substr(0, colon);
  FaultParams p;
  std::stringstream ss(spec.substr(colon + 1));
  std::string item;
  int keys = 0;
  while (std::getline(ss, item, ',')) {
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos) throw FaultSpecError("--fault '" + spec + "': '" + item + "' is not key=value");
    const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
    const double v = number(spec, key, value);
    if (key == "drop") {
      in_range(spec, key, v, 0, 1);
      p.drop = v;
    } else if (key == "delay") {
      in_range(spec, key, v, 0, 10);
      p.delay = v;
    } else if (key == "jitter") {
      in_range(spec, key, v, 0, 10);
      p.jitter = v;
    } else if (key == "duplicate" || key == "dup") {
      in_range(spec, key, v, 0, 1);
      p.duplicate = v;
    } else if (key == "reorder") {
      in_range(spec, key, v, 0, 1);
      p.reorder = v;
    } else if (key == "gap") {
      in_range(spec, key, v, 0, 10, true);
      p.gap = v;
    } else {
      throw FaultSpecError("--fault '" + spec + "': unknown key '" + key +
                           "' (keys: drop, delay, jitter, duplicate, reorder, gap)");
    }
    ++keys;
  }
  if (keys == 0) throw FaultSpecError("--fault '" + spec + "': no fault given");
  try {
    return FaultRule{ChannelPattern(pattern), p};
  } catch (const PatternError& e) {
    throw FaultSpecError("--fault '" + spec + "': " + e.what());
  }
}

std::string format_fault_params(const FaultParams& p) {
  std::string out;
  auto add = [&](const char* k, double v, bool set) {
    if (!set) return;
    char buf[64];
    std::snprintf(buf, sizeof buf, "%s%s=%g", out.empty() ? "" : ",", k, v);
    out += buf;
  };
  add("drop", p.drop, p.drop > 0);
  add("delay", p.delay, p.delay > 0);
  add("jitter", p.jitter, p.jitter > 0);
  add("duplicate", p.duplicate, p.duplicate > 0);
  add("reorder", p.reorder, p.reorder > 0);
  add("gap", p.gap, p.reorder > 0);
  return out.empty() ? "none" : out;
}

}  // namespace vsgrasp::relay
