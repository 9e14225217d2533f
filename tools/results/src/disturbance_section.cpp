// docs/results.md's disturbances (issue 17): the box pushed, the light dropped
// and an occluder crossing, grasped by the servo that follows the object and
// by the one that latches it in ARM_PREPARE, on the same seeds; the object
// tracker's error under the hand against the simulator's truth; the commands
// computed from a LOST object pose; and one pushed trial on one time axis.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "page_cells.hpp"
#include "vsgrasp/results/sections.hpp"
#include "vsgrasp/servo_status_t.hpp"
#include "vsgrasp/trials/csv_reader.hpp"
#include "vsgrasp/trials/gnuplot_scripts.hpp"

namespace vsgrasp::results {

namespace {

namespace fs = std::filesystem;
using namespace cells;

// The campaign folders results.sh writes for this section, and their labels.
struct DisturbanceRun {
  const char* folder;
  const char* servo;     // the object mode of the PBVS group
  const char* disturb;   // --disturb
};
const std::vector<DisturbanceRun> kPushRuns = {{"disturb-push-follow", "follow", "push"},
                                               {"disturb-push-latched", "latched", "push"}};
const std::vector<DisturbanceRun> kLightRuns = {{"disturb-light-occluder-follow", "follow", "light,occluder"},
                                                {"disturb-light-occluder-latched", "latched", "light,occluder"}};
const std::vector<DisturbanceRun> kQuietRuns = {{"undisturbed-follow", "follow", ""},
                                                {"undisturbed-latched", "latched", ""}};

bool finite(const CsvRow& r, const char* column) { return std::isfinite(number(r, column)); }

// A trial's CSV (cycles/, objects/); nullopt when absent or unreadable.
std::optional<std::vector<CsvRow>> csv_file(const std::string& path) {
  std::ifstream f(path);
  if (!f) return std::nullopt;
  try {
    return trials::read_csv(f);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

// Pushes that happened (the simulator saw the box start to move), split by
// when they were drawn: in stage 1 by time, in stage 2 by the hand's distance.
struct PushCounts {
  int stage1 = 0, stage1_grasped = 0, stage2 = 0, stage2_grasped = 0;
};
PushCounts push_counts(const std::vector<CsvRow>& rows) {
  PushCounts p;
  for (const auto& r : rows) {
    if (!finite(r, "push_onset_s")) continue;
    const bool ok = flag(r, "success");
    if (finite(r, "push_hand_distance_m")) {
      ++p.stage2;
      p.stage2_grasped += ok;
    } else {
      ++p.stage1;
      p.stage1_grasped += ok;
    }
  }
  return p;
}

long long sum_of(const std::vector<CsvRow>& rows, const char* column) {
  long long s = 0;
  for (const auto& r : rows)
    if (finite(r, column)) s += static_cast<long long>(number(r, column));
  return s;
}

std::string label(const std::string& group, const DisturbanceRun& run) {
  if (group == "open-loop") return "open loop, nominal model";
  return std::string("PBVS, object ") + run.servo;
}

// One table row per group of each campaign that exists; the commands above.
std::string success_table(const ResultsInputs& in, const std::vector<DisturbanceRun>& runs, bool pushes,
                          std::vector<std::string>* absent) {
  std::ostringstream head, body;
  int found = 0;
  for (const auto& run : runs) {
    const auto c = campaign(in, run.folder);
    if (!c) {
      absent->push_back(run.folder);
      continue;
    }
    ++found;
    head << command_line(*c);
    for (const auto& g : c->groups()) {
      const auto rows = c->group(g);
      if (rows.empty()) continue;
      const GroupFigures f = group_figures(rows);
      body << "| " << cell(label(g, run)) << " | " << seeds_of(*c) << " | " << rate(f.successes, f.n) << " | ";
      if (pushes) {
        const PushCounts p = push_counts(rows);
        body << rate(p.stage1_grasped, p.stage1) << " | " << rate(p.stage2_grasped, p.stage2) << " | ";
      }
      body << median_of(f.time_to_grasp, 1) << " | " << sum_of(rows, "lost_pose_commands_base") << " / "
           << sum_of(rows, "lost_pose_commands_arm") << " | " << sum_of(rows, "contradicted_holds") << " | "
           << cell(causes(f.failures)) << " |\n";
    }
  }
  if (found == 0) return "";
  std::ostringstream os;
  os << head.str();
  os << "| servo | seeds | success | ";
  if (pushes) os << "pushed in stage 1: grasped | pushed in stage 2: grasped | ";
  os << "time to grasp (s, median) | commands from a LOST object pose (stage 1 / stage 2) | HOLD cycles on a "
        "contradicted pose | failure causes |\n|---|---|---|";
  if (pushes) os << "---|---|";
  os << "---|---|---|---|\n" << body.str() << "\n";
  return os.str();
}

// The object tracker's error during ARM_SERVO, every TRACKING image of every
// trial (objects/trial<K>.csv), else the trials' own medians (trials.csv).
struct ObjectErrors {
  std::vector<double> mm;
  long long not_tracking = 0;
  bool per_image = false;
};
ObjectErrors object_errors(const Campaign& c) {
  ObjectErrors e;
  bool all_files = true;
  for (const auto& g : c.groups()) {
    if (g == "open-loop") continue;
    for (const auto& r : c.group(g)) {
      const auto samples = csv_file(c.dir + "/objects/trial" + std::to_string(static_cast<int>(number(r, "trial"))) + ".csv");
      if (!samples) {
        all_files = false;
        break;
      }
      for (const auto& s : *samples) {
        const double mm = number(s, "error_mm");
        if (std::isfinite(mm)) e.mm.push_back(mm);
      }
      if (finite(r, "object_not_tracking")) e.not_tracking += static_cast<long long>(number(r, "object_not_tracking"));
    }
  }
  e.per_image = all_files;
  if (all_files) return e;
  e = ObjectErrors{};
  for (const auto& g : c.groups()) {
    if (g == "open-loop") continue;
    for (const auto& r : c.group(g)) {
      if (finite(r, "object_error_median_mm")) e.mm.push_back(number(r, "object_error_median_mm"));
      if (finite(r, "object_not_tracking")) e.not_tracking += static_cast<long long>(number(r, "object_not_tracking"));
    }
  }
  return e;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const auto k = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
  return v[std::min(v.size() - 1, k == 0 ? 0 : k - 1)];
}

std::string object_error_table(const ResultsInputs& in) {
  std::ostringstream os;
  int rows = 0;
  os << "| campaign | what is pooled | samples | median (mm) | 95th percentile (mm) | images not TRACKING | target "
        "(median 3 mm, p95 8 mm) |\n|---|---|---|---|---|---|---|\n";
  for (const auto* runs : {&kQuietRuns, &kPushRuns, &kLightRuns})
    for (const auto& run : *runs) {
      const auto c = campaign(in, run.folder);
      if (!c) continue;
      const ObjectErrors e = object_errors(*c);
      if (e.mm.empty()) continue;
      ++rows;
      const double med = percentile(e.mm, 0.5), p95 = percentile(e.mm, 0.95);
      os << "| `" << run.folder << "` | " << (e.per_image ? "every TRACKING image in ARM_SERVO" : "each trial's median")
         << " | " << e.mm.size() << " | " << num(med, 1) << " | " << num(p95, 1) << " | " << e.not_tracking << " | "
         << (e.per_image ? (med <= 3 && p95 <= 8 ? "met" : "not met") : "-") << " |\n";
    }
  return rows ? os.str() : "";
}

// The first PBVS trial pushed in stage 2 (a success if there is one) of the
// follow campaign: its servo error and its object error against the truth.
std::string pushed_trial_plot(const ResultsInputs& in) {
  const auto c = campaign(in, kPushRuns.front().folder);
  if (!c) return "";
  const std::vector<CsvRow> pbvs = c->group("pbvs");
  const CsvRow* pick = nullptr;
  for (const auto& r : pbvs) {
    if (!finite(r, "push_onset_s") || !finite(r, "push_hand_distance_m")) continue;
    if (!pick || (flag(r, "success") && !flag(*pick, "success"))) pick = &r;
    if (flag(*pick, "success")) break;
  }
  if (!pick) return "_No PBVS trial of `" + c->dir + "` was pushed in stage 2 to plot._\n";
  const int k = static_cast<int>(number(*pick, "trial"));
  const double onset = number(*pick, "push_onset_s");
  const fs::path dir = in.figures_dir;
  fs::create_directories(dir);
  // Hand error: the servo's error of each ARM_SERVO cycle (the hand in the
  // desired hand frame); object error: each OBJECT_POSE against the truth.
  std::ofstream hand(dir / "push_hand.dat"), object(dir / "push_object.dat");
  hand << "# t_s hand_error_mm (ARM_SERVO cycles of " << c->dir << " trial " << k << ")\n";
  object << "# t_s object_error_mm\n";
  int nh = 0, no = 0;
  if (const auto rows = csv_file(c->dir + "/cycles/trial" + std::to_string(k) + ".csv"))
    for (const auto& r : *rows) {
      if (static_cast<int>(number(r, "state")) != servo_status_t::STATE_ARM_SERVO) continue;
      const double t = number(r, "t_s"), e = number(r, "error_translation_m");
      if (std::isfinite(t) && std::isfinite(e)) hand << t << " " << 1e3 * e << "\n", ++nh;
    }
  if (const auto rows = csv_file(c->dir + "/objects/trial" + std::to_string(k) + ".csv"))
    for (const auto& r : *rows) {
      const double t = number(r, "t_s"), e = number(r, "error_mm");
      if (std::isfinite(t) && std::isfinite(e)) object << t << " " << e << "\n", ++no;
    }
  hand.close();
  object.close();
  std::ostringstream os;
  os << "Trial " << k << " of `" << c->dir << "` (seed " << num(number(*pick, "seed"), 0) << ", "
     << (flag(*pick, "success") ? "grasped" : "not grasped: " + cell(pick->count("failure_cause") ? pick->at("failure_cause") : ""))
     << "), pushed " << num(1e3 * std::hypot(number(*pick, "push_dx_m"), number(*pick, "push_dy_m")), 0)
     << " mm when the hand came " << num(1e2 * number(*pick, "push_hand_distance_m"), 0) << " cm near the box; the push "
     << "began " << num(onset, 2) << " s after START. " << nh << " ARM_SERVO cycles, " << no
     << " object poses against the truth.\n";
  if (nh == 0 && no == 0) return os.str();
  const std::string term = trials::detect_png_terminal();
  if (!in.plots || term.empty()) return os.str();
  const fs::path script = dir / "push.gp";
  {
    std::ofstream g(script);
    g << "set terminal " << term << " size 900,420\nset output 'push.png'\n"
      << "set termoption noenhanced\nset xlabel 't since START (s, sim)'\nset ylabel 'error (mm)'\nset grid\nset key top right\n"
      << "set arrow from " << onset << ", graph 0 to " << onset << ", graph 1 nohead dt 2 lc rgb 'red'\n"
      << "set label 'push' at " << onset << ", graph 0.95 offset 0.5,0 tc rgb 'red'\n"
      << "plot 'push_hand.dat' using 1:2 with lines lw 2 title 'hand error (servo, ARM_SERVO)'";
    if (no > 0) g << ", 'push_object.dat' using 1:2 with points pt 7 ps 0.4 title 'object pose error (tracker against truth)'";
    g << "\n";
  }
  if (trials::run_gnuplot(script.string(), (dir / "push.log").string()) && fs::exists(dir / "push.png"))
    os << "\n![One pushed trial: the hand error, the object error and the push](" << in.figures_link << "/push.png)\n";
  return os.str();
}

}  // namespace

std::string disturbances_section(const ResultsInputs& in) {
  std::ostringstream os;
  std::vector<std::string> absent;
  const std::string push = success_table(in, kPushRuns, true, &absent);
  const std::string light = success_table(in, kLightRuns, false, &absent);
  const std::string quiet = success_table(in, kQuietRuns, false, &absent);
  if (push.empty() && light.empty() && quiet.empty())
    return missing("the disturbance campaigns", in.runs + "/disturb-push-follow/trials.csv");
  os << "### One push of the box per trial (`--disturb push`)\n\n"
     << (push.empty() ? missing("the push campaigns", in.runs + "/disturb-push-follow/trials.csv") + "\n" : push);
  os << "### The light drop and the occluder (`--disturb light,occluder`)\n\n"
     << (light.empty() ? missing("the light and occluder campaigns", in.runs + "/disturb-light-occluder-follow/trials.csv") + "\n"
                       : light);
  os << "### Undisturbed, following against latched\n\n"
     << (quiet.empty() ? missing("the undisturbed comparison", in.runs + "/undisturbed-follow/trials.csv") + "\n" : quiet);
  const auto f = campaign(in, "undisturbed-follow"), l = campaign(in, "undisturbed-latched");
  if (f && l) {
    const GroupFigures ff = group_figures(f->group("pbvs")), fl = group_figures(l->group("pbvs"));
    const bool trials_ok = ff.successes + 1 >= fl.successes;
    const bool time_ok = ff.time_to_grasp.n > 0 && fl.time_to_grasp.n > 0 &&
                         ff.time_to_grasp.median <= fl.time_to_grasp.median + 1.0;
    os << "Following against latched, undisturbed: " << ff.successes << " against " << fl.successes
       << " successes, median time to grasp " << num(ff.time_to_grasp.median, 1) << " s against "
       << num(fl.time_to_grasp.median, 1) << " s: " << (trials_ok && time_ok ? "**within**" : "**not within**")
       << " one trial and one second.\n\n";
  }
  os << "### The object under the hand, against the simulator's truth\n\n";
  const std::string errors = object_error_table(in);
  os << (errors.empty() ? "_No campaign above recorded the object's error in ARM_SERVO._\n" : errors) << "\n";
  os << "### One pushed trial\n\n" << pushed_trial_plot(in);
  if (!absent.empty()) {
    os << "\nNot measured yet (`./vsgrasp results` runs them):";
    for (const auto& a : absent) os << " `" << a << "`";
    os << ".\n";
  }
  return os.str();
}

}  // namespace vsgrasp::results
