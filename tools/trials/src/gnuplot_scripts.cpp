#include <filesystem>
#include "vsgrasp/trials/gnuplot_scripts.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "vsgrasp/process/child_process.hpp"
#include "vsgrasp/servo_status_t.hpp"

namespace vsgrasp::trials {

namespace {

// A gnuplot string literal (single quotes: no escapes but '').
std::string gp_string(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') out += "''";
    else if (c != '\n') out += c;
  }
  return out + "'";
}

std::string header(const PlotRequest& p, int height) {
  std::ostringstream os;
  os << "set terminal " << p.terminal << " noenhanced size 900," << height << "\n";  // "ARM_SERVO" literally
  os << "set output " << gp_string(p.png_file) << "\n";
  os << "set grid\nset key outside right top\nset xlabel 'time since START (s)'\n";
  return os.str();
}

}  // namespace

std::string choose_png_terminal(const std::string& out) {
  std::istringstream is(out);
  std::string line;
  bool png = false;
  while (std::getline(is, line)) {
    std::istringstream ls(line);
    std::string first;
    ls >> first;
    if (first == "pngcairo") return "pngcairo";
    if (first == "png") png = true;
  }
  return png ? "png" : "";
}

std::string detect_png_terminal() {
  std::string out;
  if (process::run({"gnuplot", "-e", "set terminal"}, &out) != 0) return "";
  return choose_png_terminal(out);
}

int write_plot_data(std::ostream& os, const TrialRecord& r, bool* arm_servo_only) {
  bool any_arm = false;
  for (const auto& c : r.cycles)
    if (c.state == servo_status_t::STATE_ARM_SERVO) any_arm = true;
  if (arm_servo_only) *arm_servo_only = any_arm;
  os << "# trial " << r.spec.index << " (" << r.spec.mode << ", seed " << r.spec.seed << "), "
     << (any_arm ? "ARM_SERVO cycles" : "every cycle (no ARM_SERVO cycle)") << "\n";
  os << "# t_s err_t_mm err_r_deg tx_mm ty_mm tz_mm tux_deg tuy_deg tuz_deg";
  for (const char* j : kArmJointNames) os << " " << j;
  os << "\n";
  int rows = 0;
  char buf[64];
  auto put = [&](double v) {
    if (std::isfinite(v)) std::snprintf(buf, sizeof buf, " %.9g", v);
    else std::snprintf(buf, sizeof buf, " NaN");
    os << buf;
  };
  constexpr double deg = 180.0 / M_PI;
  for (const auto& c : r.cycles) {
    if (any_arm && c.state != servo_status_t::STATE_ARM_SERVO) continue;
    std::snprintf(buf, sizeof buf, "%.6f", c.t);
    os << buf;
    put(c.error_translation * 1e3);
    put(c.error_rotation * deg);
    for (int i = 0; i < 3; ++i) put(c.error[static_cast<std::size_t>(i)] * 1e3);
    for (int i = 3; i < 6; ++i) put(c.error[static_cast<std::size_t>(i)] * deg);
    for (double v : c.arm_velocity) put(v);
    os << "\n";
    ++rows;
  }
  return rows;
}

std::string error_plot_script(const PlotRequest& p) {
  std::ostringstream os;
  os << header(p, 900);
  const std::string d = gp_string(p.data_file);
  os << "set multiplot layout 2,1 title " << gp_string("Error decay, " + p.title) << "\n";
  os << "set ylabel 'translation error (mm)'\nset y2label 'rotation error (deg)'\nset y2tics\nset ytics nomirror\n";
  os << "set title 'error norms'\n";
  os << "plot " << d << " using 1:2 with lines lw 2 title '|t| (mm)', \\\n     " << d
     << " using 1:3 axes x1y2 with lines lw 2 title '|theta u| (deg)'\n";
  os << "set title 'error components'\n";
  os << "plot " << d << " using 1:4 with lines title 't_x (mm)', \\\n     " << d
     << " using 1:5 with lines title 't_y (mm)', \\\n     " << d << " using 1:6 with lines title 't_z (mm)', \\\n     "
     << d << " using 1:7 axes x1y2 with lines dt 2 title 'theta u_x (deg)', \\\n     " << d
     << " using 1:8 axes x1y2 with lines dt 2 title 'theta u_y (deg)', \\\n     " << d
     << " using 1:9 axes x1y2 with lines dt 2 title 'theta u_z (deg)'\n";
  os << "unset multiplot\n";
  return os.str();
}

std::string velocity_plot_script(const PlotRequest& p) {
  std::ostringstream os;
  os << header(p, 500);
  const std::string d = gp_string(p.data_file);
  os << "set title " << gp_string("Commanded arm joint velocities, " + p.title) << "\n";
  os << "set ylabel 'joint velocity (rad/s)'\n";
  os << "plot ";
  for (std::size_t j = 0; j < kArmJointNames.size(); ++j)
    os << (j ? ", \\\n     " : "") << d << " using 1:" << (10 + j) << " with lines lw 2 title "
       << gp_string(kArmJointNames[j]);
  os << "\n";
  return os.str();
}

bool run_gnuplot(const std::string& script_file, const std::string& log_file) {
  std::string dir = std::filesystem::absolute(script_file).parent_path().string(), quoted;
  for (char ch : dir) quoted += ch == '\'' ? std::string("''") : std::string(1, ch);  // gnuplot's '' in a '...' string
  return process::run_logged({"gnuplot", "-e", "cd '" + quoted + "'", script_file}, log_file) == 0;
}

}  // namespace vsgrasp::trials
