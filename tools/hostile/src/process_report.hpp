#pragma once
// One process of the system under the hostile battery: started on a private
// LCM URL, probed with a valid message before and after, its memory read from
// /proc, its own exit summary of refused messages parsed from its log.
#include <functional>
#include <string>
#include <vector>

#include "vsgrasp/lcm/lcm_node.hpp"

namespace vsgrasp::hostile {

struct ProcessSpec {
  std::string binary;                 // in the bin folder, e.g. "vsgrasp-servo"
  std::vector<std::string> args;      // after --lcm-url URL
  std::string ready;                  // printed once the process is up
  std::vector<std::string> channels;  // the channels it subscribes to
  std::string probe_name;             // the valid message and its answer, in words
  // Sends a valid message and waits (at most timeout_s) for the answer.
  std::function<bool(LcmNode&, double timeout_s)> probe;
};

// After the battery, this many more 17 MiB buffers on the first channel: does memory grow with them?
constexpr int kMoreOversize = 10;

struct ProcessResult {
  std::string binary;
  std::vector<std::string> channels;
  std::string probe_name;
  bool started = false;
  bool answered_before = false;
  int sent = 0;  // datagrams, the 17 MiB ones included
  int sent_oversize = 0;
  bool alive_after = false;
  bool answered_after = false;
  long hwm_before_kb = -1, hwm_after_kb = -1;  // VmHWM: max resident set
  long rss_before_kb = -1, rss_after_kb = -1;  // VmRSS
  long hwm_after_more_kb = -1;                 // VmHWM after kMoreOversize more 17 MiB buffers
  long refused_logged = -1;                    // sum over its channels of its exit summary
  long too_large_logged = -1;                  // of which over the type's cap (the 17 MiB that arrived)
  int exit_code = -1;                          // after SIGTERM; 128 + signal if killed
  std::string log_path;
};

ProcessResult run_under_battery(const ProcessSpec& spec, const std::string& bin_dir, const std::string& url,
                                const std::string& log_dir);

// The processes of the system and the channels each subscribes to.
std::vector<ProcessSpec> system_processes(const std::string& models_dir);

}  // namespace vsgrasp::hostile
