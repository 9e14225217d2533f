#pragma once
// The pieces the sections of docs/results.md are written with: numbers and
// rates as the tables show them, Markdown-safe cells, the "not measured yet"
// line, a campaign's command and seeds, and the benchmarks' JSON read back.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "vsgrasp/report/json_report.hpp"
#include "vsgrasp/results/campaign.hpp"
#include "vsgrasp/results/sections.hpp"

namespace vsgrasp::results::cells {

using report::Json;

inline std::string num(double v, int decimals) {
  if (!std::isfinite(v)) return "-";
  return fmt::format("{:.{}f}", v, decimals);
}
inline std::string median_of(const Sample& s, int decimals, const std::string& unit = "") {
  if (s.n == 0) return "-";
  return num(s.median, decimals) + unit;
}
inline std::string rate(int k, int n) { return n > 0 ? fmt::format("{} of {} ({:.0f}%)", k, n, 100.0 * k / n) : "-"; }
inline std::string cell(std::string s) {
  std::string out;
  for (char c : s) out += c == '|' ? std::string("\\|") : c == '\n' ? std::string(" ") : std::string(1, c);
  return out;
}
inline std::string causes(const std::map<std::string, int>& m) {
  if (m.empty()) return "none";
  std::vector<std::pair<std::string, int>> v(m.begin(), m.end());
  std::stable_sort(v.begin(), v.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
  std::string out;
  for (const auto& [c, n] : v) out += (out.empty() ? "" : "; ") + c + " (" + std::to_string(n) + ")";
  return out;
}
inline std::string missing(const std::string& what, const std::string& dir) {
  return "_Not measured yet: " + what + " (no `" + dir + "`; `./vsgrasp results` runs it)._\n";
}
inline std::string command_line(const Campaign& c) {
  return c.command.empty() ? "" : "Command: `" + c.command + "`\n\n";
}
inline std::string seeds_of(const Campaign& c) {
  long long lo = 0, hi = 0;
  bool any = false;
  for (const auto& r : c.rows) {
    const double s = number(r, "seed");
    if (!std::isfinite(s)) continue;
    const auto v = static_cast<long long>(s);
    lo = any ? std::min(lo, v) : v;
    hi = any ? std::max(hi, v) : v;
    any = true;
  }
  return any ? fmt::format("seeds {}..{}", lo, hi) : "no seeds";
}
inline std::optional<Campaign> campaign(const ResultsInputs& in, const std::string& name) {
  std::string why;
  return read_campaign(in.runs + "/" + name, &why);
}
inline std::optional<Json> json_file(const std::string& path) {
  std::ifstream f(path);
  if (!f) return std::nullopt;
  try {
    return Json::parse(f);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}
inline double jnum(const Json& j, std::initializer_list<const char*> path) {
  const Json* p = &j;
  for (const char* k : path) {
    if (!p->is_object() || !p->contains(k)) return std::nan("");
    p = &(*p)[k];
  }
  return p->is_number() ? p->get<double>() : std::nan("");
}
inline std::string command_of_json(const std::string& dir) {
  std::ifstream f(dir + "/command.txt");
  std::string line;
  return f && std::getline(f, line) && !line.empty() ? "Command: `" + line + "`\n\n" : "";
}

}  // namespace vsgrasp::results::cells
