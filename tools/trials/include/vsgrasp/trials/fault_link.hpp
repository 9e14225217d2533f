#pragma once
// Network faults in the loop: with a link, a job's simulator runs on a
// "robot" URL of its own and vsgrasp-lcm-relay stands between it and the
// "computer" URL of the trackers, the servo and the runner, dropping,
// delaying, duplicating or reordering per channel (--fault).
//
// Faults are wall-clock effects, so a job with a link runs the simulator in
// real time (--realtime). In lockstep the simulator waits for the command of
// each image, so an added delay would cost nothing in robot time, and a
// dropped image would only make the simulator wait out its lockstep time-out.
// The relay's delays are wall time; the trial record keeps the simulator's
// real-time factor so that a machine that could not keep up is visible.
#include <cstdint>
#include <string>
#include <vector>

namespace vsgrasp::trials {

struct FaultLink {
  bool enabled = false;             // --relay or any --fault
  std::vector<std::string> faults;  // --fault specs, as vsgrasp-lcm-relay takes them
  uint64_t seed = 1;                // the relay's --seed (campaign fault seed + job)
  std::string stats_json;           // where the relay writes its statistics
};

// The robot side of job J: a port range of its own (40000 + (pid % 1500) * 16
// + J), never one of the computer-side URLs of job_lcm_url().
std::string robot_lcm_url(int job, long pid);

// vsgrasp-lcm-relay --robot-url R --computer-url C [--fault F]... --seed S
// --stats-interval 10 [--stats-json FILE]
std::vector<std::string> relay_argv(const std::string& relay_binary, const std::string& robot_url,
                                    const std::string& computer_url, const FaultLink& link);

// Checks every --fault spec with the relay's own parser; "" if all are good,
// else the first error.
std::string check_fault_specs(const std::vector<std::string>& specs);

}  // namespace vsgrasp::trials
