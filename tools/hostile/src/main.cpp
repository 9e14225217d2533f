// vsgrasp-hostile: sends the hostile battery (tools/hostile/battery.hpp) to
// every channel of the contract, or to the given ones, and prints how many
// datagrams of each case it sent. With --report-md/--json it starts each
// process of the system in turn on a private LCM URL, sends the battery to
// the channels it subscribes to, and reports per process: alive after, the
// answer to a valid message before and after, max RSS before and after
// (/proc), and the refusals its own exit summary counts.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "process_report.hpp"
#include "vsgrasp/base/data_paths.hpp"
#include "vsgrasp/base/log.hpp"
#include "vsgrasp/hostile/battery.hpp"
#include "vsgrasp/lcm/cli.hpp"
#include "vsgrasp/lcm/lcm_node.hpp"
#include "vsgrasp/process/command_as_typed.hpp"
#include "vsgrasp/report/figures.hpp"
#include "vsgrasp/report/json_report.hpp"

using namespace vsgrasp;
using namespace vsgrasp::hostile;

namespace {

std::string mib(long kb) { return report::figure_text(kb < 0 ? std::nan("") : kb / 1024.0, 1, "", "n/a"); }

std::string join(const std::vector<std::string>& v, const char* sep) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? sep : "") + v[i];
  return s;
}

int send_mode(const std::string& url, std::vector<std::string> channels, const std::vector<std::string>& cases,
              bool oversize, int repeat) {
  if (channels.empty())
    for (const auto& c : contract_channels()) channels.push_back(c.channel);
  std::unique_ptr<LcmNode> node = open_lcm_node(url);
  if (!node) return 2;
  std::map<std::string, int> per_case;
  for (int r = 0; r < repeat; ++r) {
    for (const auto& ch : channels) {
      const std::string type = type_of_channel(ch);
      if (type.empty()) {
        log_error("channel ", ch, " is not in the contract (lcmtypes/README.md)");
        return 2;
      }
      for (const auto& d : battery(type, oversize)) {
        if (!cases.empty() && std::find(cases.begin(), cases.end(), d.name) == cases.end()) continue;
        if (node->publish_raw(ch, d.bytes.data(), d.bytes.size())) ++per_case[d.name];
      }
    }
  }
  int total = 0;
  std::printf("%-20s %s\n", "case", "sent");
  for (const auto& name : case_names()) {
    if (!per_case.count(name)) continue;
    std::printf("%-20s %d\n", name.c_str(), per_case[name]);
    total += per_case[name];
  }
  std::printf("%-20s %d (%zu channels, LCM %s)\n", "total", total, channels.size(), node->url().c_str());
  return 0;
}

int report_mode(const std::string& url, const std::string& md_path, const std::string& json_path,
                const std::string& bin_dir, const std::string& models_dir, const std::string& cmd) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::string log_dir = std::filesystem::temp_directory_path().string() + "/vsgrasp-hostile-" + std::to_string(getpid());
  std::filesystem::create_directories(log_dir);
  std::vector<ProcessResult> results;
  for (const auto& spec : system_processes(models_dir)) {
    log_info("hostile battery: ", spec.binary, " on ", url);
    results.push_back(run_under_battery(spec, bin_dir, url, log_dir));
    const auto& r = results.back();
    log_info(spec.binary, ": sent ", r.sent, ", alive ", r.alive_after ? "yes" : "NO", ", answered ",
             r.answered_after ? "yes" : "NO", ", refused ", r.refused_logged, ", log ", r.log_path);
  }
  std::map<std::string, int> per_case;
  int total = 0;
  for (const auto& r : results) {
    if (!r.started) continue;
    for (const auto& ch : r.channels)
      for (const auto& d : battery(type_of_channel(ch), true)) ++per_case[d.name], ++total;
    per_case["oversize-17MiB"] += kMoreOversize, total += kMoreOversize;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  bool all_ok = true;

  std::ostringstream md;
  md << "`" << cmd << "` (" << report::figure_text(seconds, 0, "s") << "; `./vsgrasp bench hostile` runs it):\n\n"
     << "Every case of the hostile battery (tools/hostile) on every channel each process subscribes to, "
     << "sent over a private LCM URL to the real process, one process at a time. \"Answers\" is a valid "
     << "message sent before and after the battery and the process's answer to it. Refused counts come from "
     << "the process's own exit summary (`LCM input CHANNEL: ... rejected`). The 17 MiB buffers are sent too "
     << "(one per channel in the battery, then " << kMoreOversize << " more on the first channel); the kernel "
     << "drops the fragments of most of them when the receive buffer overflows, so fewer arrive than are sent. "
     << "Max RSS grows with them: LCM itself allocates a whole message's buffer when its fragments arrive (up to "
     << "its LCM_MAX_MESSAGE_SIZE, 256 MiB), before decode_checked can refuse it.\n\n"
     << "| process | channels | datagrams sent (of which 17 MiB) | alive after | answers before / after | "
        "max RSS before (MiB) | max RSS after (MiB) | after " << kMoreOversize << " more 17 MiB (MiB) | "
        "refused, own log (of which too large) | exit code |\n"
     << "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : results) {
    md << "| " << r.binary << " | " << join(r.channels, ", ") << " | " << r.sent << " (" << r.sent_oversize << ") | "
       << (r.alive_after ? "yes" : "**no**") << " | " << (r.answered_before ? "yes" : "**no**") << " / "
       << (r.answered_after ? "yes" : "**no**") << " | " << mib(r.hwm_before_kb) << " | " << mib(r.hwm_after_kb)
       << " | " << mib(r.hwm_after_more_kb) << " | " << r.refused_logged << " (" << r.too_large_logged << ") | " << r.exit_code << " |\n";
    all_ok = all_ok && r.alive_after && r.answered_before && r.answered_after;
  }
  md << "\n| case | datagrams sent |\n|---|---|\n";
  for (const auto& name : case_names())
    if (per_case.count(name)) md << "| " << name << " | " << per_case[name] << " |\n";
  md << "\nValid messages used as probes: ";
  for (std::size_t i = 0; i < results.size(); ++i) md << (i ? "; " : "") << results[i].binary << ": " << results[i].probe_name;
  md << ".\n";

  report::Json js;
  js["benchmark"] = "vsgrasp-hostile";
  js["command"] = cmd;
  js["seconds"] = report::whole_number(seconds);
  js["datagrams"] = total;
  js["cases"] = report::Json::object();
  for (const auto& name : case_names())
    if (per_case.count(name)) js["cases"][name] = per_case[name];
  js["more_oversize"] = kMoreOversize;
  js["processes"] = report::Json::array();
  for (const auto& r : results)
    js["processes"].push_back({{"process", r.binary},
                               {"channels", r.channels},
                               {"sent", r.sent},
                               {"sent_oversize", r.sent_oversize},
                               {"started", r.started},
                               {"answered_before", r.answered_before},
                               {"alive_after", r.alive_after},
                               {"answered_after", r.answered_after},
                               {"max_rss_before_kb", r.hwm_before_kb},
                               {"max_rss_after_kb", r.hwm_after_kb},
                               {"rss_before_kb", r.rss_before_kb},
                               {"rss_after_kb", r.rss_after_kb},
                               {"max_rss_after_more_oversize_kb", r.hwm_after_more_kb},
                               {"refused_logged", r.refused_logged},
                               {"too_large_logged", r.too_large_logged},
                               {"exit_code", r.exit_code}});

  std::ofstream(md_path) << md.str();
  std::ofstream json_file(json_path);
  report::write_json(json_file, js);
  std::fputs(md.str().c_str(), stdout);
  return all_ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"vsgrasp-hostile: hostile LCM datagrams for every channel of the contract (issue 11)"};
  CommonOptions common;
  add_common_options(app, common);
  std::vector<std::string> channels;
  bool oversize = false;
  int repeat = 1;
  std::string md, json;
  std::string bin_dir;
  std::string models_dir = vsgrasp::models_dir();
  app.add_option("--channel", channels, "send to this channel of the contract (repeatable; default all)");
  std::vector<std::string> cases;
  app.add_option("--case", cases, "send only this case (repeatable; default all)")->check(CLI::IsMember(case_names()));
  app.add_flag("--oversize", oversize, "add a 17 MiB buffer per channel");
  app.add_option("--repeat", repeat, "send the battery this many times")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--report-md", md, "start the processes on a private URL, send the battery, write this Markdown report");
  app.add_option("--json", json, "with --report-md: the same figures as JSON");
  app.add_option("--bin", bin_dir, "folder of the vsgrasp binaries (default: this program's)");
  app.add_option("--models", models_dir, "models folder")->capture_default_str();
  const int rc = parse_command_line(app, argc, argv, common, "vsgrasp-hostile");
  if (rc >= 0) return rc;
  if (md.empty() != json.empty()) {
    log_error("--report-md and --json go together");
    return 2;
  }
  if (md.empty()) return send_mode(common.lcm_url, channels, cases, oversize, repeat);
  if (bin_dir.empty()) bin_dir = std::filesystem::canonical("/proc/self/exe").parent_path().string();
  // A private URL unless one was given: the report must not disturb a running system.
  std::string url = common.lcm_url;
  if (app.count("--lcm-url") == 0) url = "udpm://239.255.76.67:" + std::to_string(21000 + getpid() % 20000) + "?ttl=0";
  return report_mode(url, md, json, bin_dir, models_dir, process::command_as_typed(argc, argv));
}
