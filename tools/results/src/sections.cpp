#include "vsgrasp/results/sections.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "page_cells.hpp"
#include "vsgrasp/results/figure_plots.hpp"
#include "vsgrasp/results/paper_figures.hpp"

namespace vsgrasp::results {

namespace {

using report::Json;
using namespace cells;

const std::vector<std::string> kStages = {"ACQUIRE", "BASE_APPROACH", "ARM_PREPARE", "ARM_SERVO", "GRASP", "LIFT"};
const std::vector<std::string> kProfiles = {"lab", "paper"};

}  // namespace

std::string own_schedule_group() { return "pbvs"; }

Trend sweep_trend(const std::vector<double>& linf, const std::vector<double>& conv, const std::vector<double>& err) {
  Trend t;
  if (linf.size() < 2 || conv.size() != linf.size() || err.size() != linf.size()) return t;
  std::vector<std::size_t> order(linf.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return linf[a] < linf[b]; });
  t.faster = t.less_precise = true;
  for (std::size_t k = 1; k < order.size(); ++k) {
    const std::size_t a = order[k - 1], b = order[k];
    if (!(conv[b] < conv[a])) t.faster = false;
    if (!(err[b] > err[a])) t.less_precise = false;
  }
  return t;
}

std::string table1_section(const ResultsInputs& in) {
  const auto sweep = campaign(in, "table1");
  if (!sweep) return missing("the linf sweep", in.runs + "/table1/trials.csv");
  std::ostringstream os;
  os << command_line(*sweep);
  os << "Same " << seeds_of(*sweep) << " for every row. Final error: the error of the last ARM_SERVO cycle (at GRASP, "
        "or when the stage timed out), median over the trials that entered ARM_SERVO; convergence time: time in "
        "ARM_SERVO, median over the trials that reached GRASP.\n\n";
  os << "| arm gain (l0, linf, l0') | final error (mm) | final error (deg) | converged (reached GRASP) "
        "| convergence time (s) | time to grasp (s) | success | paper: error, convergence |\n";
  os << "|---|---|---|---|---|---|---|---|\n";
  std::vector<double> linf, conv, err;
  bool all_converged = true, none_converged = true;
  double least_timeout = std::nan("");
  auto convergence_cell = [&](const GroupFigures& f) {
    if (f.convergence_s.n > 0) return num(f.convergence_s.median, 1);
    return f.arm_servo_s.n > 0 ? "none (" + num(f.arm_servo_s.median, 0) + " s in ARM_SERVO)" : std::string("-");
  };
  for (const auto& g : sweep->groups()) {
    const auto rows = sweep->group(g);
    if (rows.empty()) continue;
    const GroupFigures f = group_figures(rows);
    const double l0 = number(rows.front(), "gain_l0"), slope = number(rows.front(), "gain_l0_slope");
    const PaperGainRow* p = paper_row_for_linf(f.gain_linf);
    os << "| " << num(l0, 2) << ", " << num(f.gain_linf, 2) << ", " << num(slope, 0) << " | "
       << median_of(f.end_error_mm, 1) << " | " << median_of(f.end_error_deg, 2) << " | "
       << rate(f.reached, f.entered_arm_servo) << " | " << convergence_cell(f) << " | " << median_of(f.time_to_grasp, 1)
       << " | " << rate(f.successes, f.n) << " | "
       << (p ? fmt::format("{:g} mm, {:g} deg, {:g} s", p->final_error_mm, p->final_error_deg, p->convergence_s) : "-")
       << " |\n";
    if (f.reached < f.entered_arm_servo) all_converged = false;
    if (f.reached > 0) none_converged = false;
    if (f.arm_servo_s.n > 0 && f.convergence_s.n == 0)
      least_timeout = std::isfinite(least_timeout) ? std::min(least_timeout, f.arm_servo_s.median) : f.arm_servo_s.median;
    if (f.end_error_mm.n > 0) {
      linf.push_back(f.gain_linf);
      conv.push_back(f.convergence_s.n > 0 ? f.convergence_s.median : std::nan(""));
      err.push_back(f.end_error_mm.median);
    }
  }
  std::string own_note;
  if (const auto lab = campaign(in, "table2-lab")) {
    const auto rows = lab->group(own_schedule_group());
    if (!rows.empty()) {
      const GroupFigures f = group_figures(rows);
      os << "| the servo's own schedule (servo.yaml), " << seeds_of(*lab) << " | " << median_of(f.end_error_mm, 1)
         << " | " << median_of(f.end_error_deg, 2) << " | " << rate(f.reached, f.entered_arm_servo) << " | "
         << convergence_cell(f) << " | " << median_of(f.time_to_grasp, 1) << " | " << rate(f.successes, f.n)
         << " | - |\n";
      if (seeds_of(*lab) != seeds_of(*sweep)) own_note = " The servo's own row ran on other seeds than the sweep.";
    }
  }
  os << "\n";
  if (linf.size() < 2) {
    os << "Too few swept rows entered ARM_SERVO to judge the paper's trend." << own_note << "\n";
    return os.str();
  }
  const Trend t = sweep_trend(linf, conv, err);
  os << "The paper's trend (higher linf: faster, less precise): ";
  if (none_converged) {
    os << "**cannot show**: no swept trial converged; each stayed in ARM_SERVO until the stage's time-out (median "
       << num(least_timeout, 0) << " s). With these gains lambda stays between " << num(kPaperL0, 2)
       << " and linf per second, so the error shrinks by e only every 1 / lambda seconds. At the time-out the error "
       << (t.less_precise ? "grows" : "does not grow at each step") << " with linf.";
  } else if (t.faster && t.less_precise) {
    os << "**shows** here: each step up in linf shortens the convergence and raises the final error.";
  } else if (t.faster) {
    os << "**half shows**: higher linf converges faster, but the final error does not grow at each step.";
  } else if (t.less_precise) {
    os << "**half shows**: the final error grows with linf, but the convergence is not faster at each step.";
  } else {
    os << "**does not show**: neither the convergence time nor the final error rises or falls at each step in linf.";
  }
  if (!none_converged && !all_converged) os << " Some swept trials timed out in ARM_SERVO (the converged column).";
  os << own_note << "\n";
  return os.str();
}

std::string table2_section(const ResultsInputs& in) {
  std::ostringstream os;
  for (const auto& profile : kProfiles) {
    os << "### Profile `" << profile << "`\n\n";
    const auto c = campaign(in, "table2-" + profile);
    if (!c) {
      os << missing("Table 2 for the " + profile + " profile", in.runs + "/table2-" + profile + "/trials.csv") << "\n";
      continue;
    }
    os << command_line(*c) << "PBVS and open loop on the same " << seeds_of(*c)
       << "; times and errors are medians over the trials that reached GRASP.\n\n";
    os << "| method | success | time to grasp (s) | final error (mm, deg) | failure causes |\n";
    os << "|---|---|---|---|---|\n";
    for (const auto& g : c->groups()) {
      const auto rows = c->group(g);
      if (rows.empty()) continue;
      const GroupFigures f = group_figures(rows);
      const std::string name = g == "pbvs" ? "PBVS (sim)" : g == "open-loop" ? "Open loop, nominal model (sim)" : g;
      os << "| " << cell(name) << " | " << rate(f.successes, f.n) << " | " << median_of(f.time_to_grasp, 1) << " | "
         << median_of(f.final_error_mm, 1) << ", " << median_of(f.final_error_deg, 2) << " | " << cell(causes(f.failures))
         << " |\n";
    }
    for (const auto& p : kPaperTable2)
      os << "| " << p.method << " | " << fmt::format("{:.1f}%", 100 * p.success_rate)
         << (std::string(p.trials).empty() ? "" : std::string(" (") + p.trials + ")") << " | " << num(p.time_to_grasp_s, 1)
         << " | - | " << p.failure_causes << " |\n";
    os << "\n";
  }
  return os.str();
}

std::string stages_section(const ResultsInputs& in) {
  std::ostringstream os;
  os << "| profile | trials | ";
  for (const auto& s : kStages) os << s << " | ";
  os << "time to grasp |\n|---|---|";
  for (std::size_t i = 0; i <= kStages.size(); ++i) os << "---|";
  os << "\n";
  bool any = false;
  for (const auto& profile : kProfiles) {
    const auto c = campaign(in, "table2-" + profile);
    if (!c) continue;
    const auto rows = c->group("pbvs");
    if (rows.empty()) continue;
    any = true;
    const Sample ttg = sample_of(rows, "time_to_grasp_s", reached_grasp);
    os << "| `" << profile << "` | " << ttg.n << " PBVS that reached GRASP | ";
    for (const auto& s : kStages) os << median_of(sample_of(rows, "time_" + s + "_s", reached_grasp), 2, " s") << " | ";
    os << median_of(ttg, 1, " s") << " |\n";
  }
  if (!any) return missing("stage times", in.runs + "/table2-lab/trials.csv");
  os << "\nMedians per stage (sim seconds, from the servo's transitions), from the Table 2 campaigns above.\n";
  return os.str();
}

std::string fig2_section(const ResultsInputs& in) {
  const std::string dir = in.runs + "/fig2";
  const auto j = json_file(dir + "/hand_bench.json");
  if (!j || !j->contains("detectors")) return missing("Fig. 2", dir + "/hand_bench.json");
  std::ostringstream os;
  os << command_of_json(dir);
  os << "The same views (camera poses, conditions and noise seed) rendered with each plate: "
     << (j->contains("views_per_condition") ? std::to_string((*j)["views_per_condition"].get<int>()) : "?")
     << " views per condition, one thread.\n\n";
  os << "| detector | working range detection | clean | noise | blur | low light | occlusion | full search (ms, median / p99) "
        "| update when tracking (ms, median) |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const char* det : {"roundel", "qr"}) {
    if (!(*j)["detectors"].contains(det)) continue;
    const Json& d = (*j)["detectors"][det];
    os << "| " << det << " | " << num(100 * jnum(d, {"working_range_detection_rate"}), 1) << "% | ";
    for (const char* c : {"clean", "noise", "blur", "low_light", "occlusion"})
      os << num(100 * jnum(d, {"conditions", c, "detection_rate"}), 1) << "% | ";
    os << num(jnum(d, {"full_search_ms", "median"}), 2) << " / " << num(jnum(d, {"full_search_ms", "p99"}), 2) << " | "
       << num(jnum(d, {"tracking_ms", "median"}), 3) << " |\n";
  }
  const std::string png = plot_fig2(*j, in);
  if (!png.empty()) os << "\n![Fig. 2: detection rate and update time against distance](" << png << ")\n";
  return os.str();
}

std::string fig45_section(const ResultsInputs& in) {
  const auto c = campaign(in, "table2-lab");
  if (!c) return missing("Fig. 4 and 5", in.runs + "/table2-lab/trials.csv");
  // The first PBVS success of the lab campaign.
  const std::vector<CsvRow> pbvs = c->group("pbvs");
  const CsvRow* pick = nullptr;
  for (const auto& r : pbvs)
    if (flag(r, "success")) {
      pick = &r;
      break;
    }
  if (!pick) return "_No PBVS success in " + c->dir + " to plot._\n";
  const int k = static_cast<int>(number(*pick, "trial"));
  const FigureTrial t = read_cycles(c->dir + "/cycles/trial" + std::to_string(k) + ".csv");
  if (t.t.empty()) return "_Trial " + std::to_string(k) + " has no ARM_SERVO cycle in " + c->dir + "/cycles._\n";
  std::ostringstream os;
  const double seed = number(*pick, "seed");
  os << "Trial " << k << " of `" << c->dir << "` (seed " << num(seed, 0) << ", the campaign's first PBVS success), "
     << "ARM_SERVO only, t = 0 at its first cycle.\n\n";
  const double e0 = t.error_mm.front(), e1 = t.error_mm.back();
  os << "| | this trial | paper (real Pepper, Table 1 / Fig. 5 runs) |\n|---|---|---|\n";
  os << "| error at ARM_SERVO start | " << num(e0, 1) << " mm, " << num(t.error_deg.front(), 1) << " deg | - |\n";
  os << "| final error | " << num(e1, 1) << " mm, " << num(t.error_deg.back(), 2) << " deg | ";
  for (std::size_t i = 0; i < kPaperTable1.size(); ++i)
    os << (i ? "; " : "") << fmt::format("{:g} mm, {:g} deg (linf {:g})", kPaperTable1[i].final_error_mm,
                                         kPaperTable1[i].final_error_deg, kPaperTable1[i].linf);
  os << " |\n| convergence (time in ARM_SERVO) | " << num(t.t.back(), 1) << " s | ";
  for (std::size_t i = 0; i < kPaperTable1.size(); ++i)
    os << (i ? "; " : "") << fmt::format("{:g} s (linf {:g})", kPaperTable1[i].convergence_s, kPaperTable1[i].linf);
  os << " |\n| time to 10% of the initial error | " << num(t.time_to_fraction(0.1), 1) << " s | - |\n";
  os << "| decay rate (fit of log error, first 90%) | " << num(t.decay_rate(), 2) << " 1/s | - |\n";
  os << "| largest arm joint velocity | " << num(t.max_joint_velocity(), 3) << " rad/s | - |\n";
  os << "| gain at start / end | " << num(t.gain.front(), 3) << " / " << num(t.gain.back(), 3) << " | adaptive, l0 "
     << kPaperL0 << ", l0' " << kPaperL0Slope << " |\n";
  const auto pngs = plot_fig45(t, k, in);
  for (const auto& p : pngs) os << "\n![" << p << "](" << p << ")\n";
  return os.str();
}

std::string latency_section(const ResultsInputs& in) {
  const std::string dir = in.runs + "/latency";
  const auto j = json_file(dir + "/latency.json");
  if (!j || !j->contains("stages")) return missing("the loop latency", dir + "/latency.json");
  std::ostringstream os;
  os << command_of_json(dir);
  os << "Simulator " << (*j).value("simulator", std::string("?")) << ", " << (*j).value("images", 0) << " images, "
     << (*j).value("commanded_images", 0) << " of them answered by a command; wall time on this machine.\n\n";
  os << "| stage | samples | median (ms) | p99 (ms) | max (ms) |\n|---|---|---|---|---|\n";
  const std::vector<std::pair<std::string, std::string>> names = {
      {"camera", "camera: capture to image on the bus (render, conversion, publication)"},
      {"hand_tracker", "hand tracker: image to HAND_POSE"},
      {"object_tracker", "object tracker: image to OBJECT_POSE"},
      {"servo", "servo: the later pose to the command"},
      {"total", "**total: capture to command**"}};
  for (const auto& [key, label] : names) {
    const Json& s = (*j)["stages"][key];
    os << "| " << label << " | " << s.value("n", 0) << " | " << num(jnum(s, {"median_ms"}), 2) << " | "
       << num(jnum(s, {"p99_ms"}), 2) << " | " << num(jnum(s, {"max_ms"}), 2) << " |\n";
  }
  const double total = jnum(*j, {"stages", "total", "median_ms"}), target = jnum(*j, {"target_total_median_ms_below"});
  os << "\nThe trackers' own processing time (receipt to publication, median): hand "
     << num(jnum(*j, {"tracker_processing_ms_median", "hand"}), 2) << " ms, object "
     << num(jnum(*j, {"tracker_processing_ms_median", "object"}), 2) << " ms. Target: total median under "
     << num(target, 0) << " ms: **" << (total < target ? "met" : "not met") << "** (" << num(total, 2) << " ms).\n";
  return os.str();
}

std::string throughput_section(const ResultsInputs& in) {
  std::ostringstream os;
  os << "| figure | measured | target |\n|---|---|---|\n";
  bool any = false;
  if (const auto c = campaign(in, "table2-lab"); c && c->summary.is_object()) {
    const double wall = jnum(c->summary, {"campaign", "wall_seconds"});
    const double n = jnum(c->summary, {"campaign", "completed"});
    const double jobs = jnum(c->summary, {"configuration", "jobs"});
    const std::vector<CsvRow> pbvs = c->group("pbvs");
    const Sample per = sample_of(pbvs, "wall_s"), reset = sample_of(pbvs, "reset_wall_s");
    if (std::isfinite(wall) && n > 0) {
      any = true;
      const double per100 = wall / n * 100 / 60;
      os << "| the whole campaign, " << num(jobs, 0) << " jobs: " << num(n, 0) << " trials in " << num(wall / 60, 1)
         << " min, per 100 trials | " << num(per100, 1) << " min | - |\n";
      if (per.n > 0 && jobs > 0) {
        // The PBVS trials alone: each job ran its share one after the other.
        const double pbvs100 = per.mean * 100 / jobs / 60;
        os << "| wall time of 100 lab PBVS trials, " << num(jobs, 0) << " jobs (mean trial wall time x 100 / jobs, "
           << per.n << " trials) | " << num(pbvs100, 1) << " min: **" << (pbvs100 < 15 ? "met" : "not met")
           << "** | under 15 min |\n";
      }
      if (per.n > 0)
        os << "| wall time of one PBVS trial (each job), median / mean | " << num(per.median, 1) << " / " << num(per.mean, 1)
           << " s | - |\n";
      if (reset.n > 0) os << "| of which the reset before START (median) | " << num(reset.median, 2) << " s | - |\n";
      const Sample rtf = sample_of(c->rows, "real_time_factor");
      if (rtf.n > 0)
        os << "| simulator's real-time factor during the trials (median) | " << num(rtf.median, 2) << "x | - |\n";
    }
  }
  const std::string dir = in.runs + "/sim-bench";
  if (const auto j = json_file(dir + "/sim_bench.json")) {
    any = true;
    const double rtf = jnum(*j, {"lockstep", "real_time_factor"});
    os << "| lockstep simulator with a trivial consumer (`vsgrasp-sim --bench`, "
       << (*j).value("lockstep", Json::object()).value("pixelformat", std::string("?")) << " images) | " << num(rtf, 1) << "x real time, "
       << num(jnum(*j, {"lockstep", "wall_ms_per_frame"}), 2) << " ms per frame: **" << (rtf >= 10 ? "met" : "not met")
       << "** | 10x |\n";
    os << "| render, 640x480 (" << (*j).value("gl_renderer", std::string("?")) << "), median | "
       << num(jnum(*j, {"render_ms", "median"}), 2) << " ms | - |\n";
    os << "| physics steps per second | " << num(jnum(*j, {"physics_steps_per_second"}), 0) << " | - |\n";
  }
  if (!any) return missing("throughput", in.runs + "/table2-lab/summary.json and " + dir + "/sim_bench.json");
  return os.str();
}

}  // namespace vsgrasp::results
