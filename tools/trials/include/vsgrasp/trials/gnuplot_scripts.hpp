#pragma once
// The plots of one trial with gnuplot: error decay (the paper's Fig. 4:
// translation and rotation error norms, and the 6 components, vs time) and
// the commanded arm joint velocities (Fig. 5). The data and the scripts are
// kept in OUT/plots so that the plots can be redone by hand.
#include <ostream>
#include <string>

#include "vsgrasp/trials/trial_record.hpp"

namespace vsgrasp::trials {

// From the output of `gnuplot -e "set terminal"`: "pngcairo" if listed, else
// "png", else "".
std::string choose_png_terminal(const std::string& set_terminal_output);
// Runs gnuplot to find it ("" if gnuplot is missing or has no PNG terminal).
std::string detect_png_terminal();

// Writes the plot data: the ARM_SERVO cycles, or every cycle if the trial
// never reached ARM_SERVO. Columns: t (s), |t| (mm), |theta u| (deg),
// tx ty tz (mm), tux tuy tuz (deg), 5 arm joint velocities (rad/s).
// Returns the number of rows; *arm_servo_only says which.
int write_plot_data(std::ostream& os, const TrialRecord& r, bool* arm_servo_only);

struct PlotRequest {
  std::string data_file;  // as written by write_plot_data
  std::string png_file;
  std::string terminal = "pngcairo";
  std::string title;      // e.g. "trial 3 (pbvs, seed 4)"
};

std::string error_plot_script(const PlotRequest& p);
std::string velocity_plot_script(const PlotRequest& p);

// Runs `gnuplot script` with its output into log_file, in the script's own
// folder (gnuplot's `cd` before the script: a script may name its data and
// image files relative to that folder, so that a committed script does not
// carry the path of the checkout that drew it); true on exit 0.
bool run_gnuplot(const std::string& script_file, const std::string& log_file);

}  // namespace vsgrasp::trials
