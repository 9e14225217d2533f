#pragma once
// The sections of docs/results.md, each a Markdown fragment computed from
// campaign folders and benchmark JSON (nothing typed by hand but the labels).
// A section whose inputs are missing says so, with the command that makes them.
#include <string>
#include <vector>

#include "vsgrasp/report/json_report.hpp"
#include "vsgrasp/results/campaign.hpp"

namespace vsgrasp::results {

// Where the inputs of the page are, under one runs folder (results.sh's layout).
struct ResultsInputs {
  std::string runs;  // RUNS: table1/, table2-lab/, table2-paper/, latency/, fig2/, sim-bench/
  std::string figures_dir;       // where the PNG and JSON of the figures go (docs/results)
  std::string figures_link;      // the same, relative to the page ("results")
  bool plots = true;             // run gnuplot
};

// "pbvs", "open-loop", "pbvs linf=0.02": the group of a PBVS campaign's own schedule.
std::string own_schedule_group();

// Table 1: the linf sweep of RUNS/table1 and the servo's own schedule (RUNS/table2-lab's pbvs
// group, same seeds), beside the paper; then whether the paper's trend shows.
std::string table1_section(const ResultsInputs& in);
// Table 2: PBVS against open loop, per profile (RUNS/table2-<profile>), beside the paper.
std::string table2_section(const ResultsInputs& in);
// Median time per stage of the PBVS trials that reached GRASP, per profile.
std::string stages_section(const ResultsInputs& in);
// Fig. 2: roundel against QR on the hand bench's renders (RUNS/fig2/hand_bench.json).
std::string fig2_section(const ResultsInputs& in);
// Fig. 4 and 5: one PBVS success of RUNS/table2-lab (cycles/trial<K>.csv).
std::string fig45_section(const ResultsInputs& in);
// Loop latency in real time (RUNS/latency/latency.json).
std::string latency_section(const ResultsInputs& in);
// The disturbances (RUNS/disturb-*, RUNS/undisturbed-*): the servo that follows the object against the one
// that latches it, the object's error under the hand, the commands from a LOST pose, one pushed trial.
std::string disturbances_section(const ResultsInputs& in);
// The hand without markers: the PBVS grasps of RUNS/table2-lab (roundels), RUNS/markerless (no
// plate, the model-based hand tracker) and RUNS/markerless-fused (plate, fused detector), same seeds.
std::string markerless_section(const ResultsInputs& in);
// Wall time of the lab campaign and the lockstep simulator's speed (RUNS/sim-bench/sim_bench.json).
std::string throughput_section(const ResultsInputs& in);

// The trend of Table 1 over linf-sorted rows: "faster" when the convergence
// time falls at each step up in linf, "less precise" when the final error
// grows at each step. Exposed for the tests.
struct Trend {
  bool faster = false, less_precise = false;
};
Trend sweep_trend(const std::vector<double>& linf, const std::vector<double>& convergence_s,
                  const std::vector<double>& final_error_mm);

}  // namespace vsgrasp::results
