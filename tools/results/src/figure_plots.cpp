#include "vsgrasp/results/figure_plots.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "vsgrasp/results/campaign.hpp"
#include "vsgrasp/results/sections.hpp"
#include "vsgrasp/servo_status_t.hpp"
#include "vsgrasp/trials/gnuplot_scripts.hpp"

namespace vsgrasp::results {

namespace fs = std::filesystem;
using report::Json;

double FigureTrial::time_to_fraction(double fraction) const {
  if (error_mm.empty()) return std::nan("");
  for (std::size_t i = 0; i < error_mm.size(); ++i)
    if (error_mm[i] <= fraction * error_mm.front()) return t[i];
  return std::nan("");
}

double FigureTrial::decay_rate() const {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (std::size_t i = 0; i < error_mm.size() && error_mm[i] > 0; ++i) {
    const double y = -std::log(error_mm[i]);
    sx += t[i], sy += y, sxx += t[i] * t[i], sxy += t[i] * y, ++n;
    if (error_mm[i] <= 0.1 * error_mm.front()) break;
  }
  const double d = n * sxx - sx * sx;
  return n >= 3 && d > 0 ? (n * sxy - sx * sy) / d : std::nan("");
}

double FigureTrial::max_joint_velocity() const {
  double m = 0;
  for (const auto& v : velocity)
    for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

FigureTrial read_cycles(const std::string& path) {
  FigureTrial f;
  std::ifstream is(path);
  if (!is) return f;
  std::vector<CsvRow> rows;
  try {
    rows = trials::read_csv(is);
  } catch (const std::exception&) {
    return f;
  }
  double t0 = std::nan("");
  for (const auto& r : rows) {
    if (static_cast<int>(number(r, "state")) != servo_status_t::STATE_ARM_SERVO) continue;
    const double t = number(r, "t_s");
    if (!std::isfinite(t)) continue;
    if (!std::isfinite(t0)) t0 = t;
    trials::CycleSample c;
    c.t = t - t0;
    c.state = servo_status_t::STATE_ARM_SERVO;
    const char* e[6] = {"ex_m", "ey_m", "ez_m", "etux_rad", "etuy_rad", "etuz_rad"};
    for (int i = 0; i < 6; ++i) c.error[static_cast<std::size_t>(i)] = number(r, e[i]);
    c.error_translation = number(r, "error_translation_m");
    c.error_rotation = number(r, "error_rotation_rad");
    c.gain = number(r, "gain");
    for (std::size_t j = 0; j < trials::kArmJointNames.size(); ++j) {
      const double v = number(r, std::string("v_") + trials::kArmJointNames[j]);
      c.arm_velocity[j] = std::isfinite(v) ? v : 0;
    }
    f.record.cycles.push_back(c);
    f.t.push_back(t - t0);
    f.error_mm.push_back(1e3 * c.error_translation);
    f.error_deg.push_back(c.error_rotation * 180 / M_PI);
    f.gain.push_back(c.gain);
    f.velocity.push_back(c.arm_velocity);
  }
  return f;
}

namespace {

void write_json_file(const fs::path& p, const Json& j) {
  std::ofstream f(p);
  report::write_json(f, j);
}

bool draw(const fs::path& script, const std::string& text) {
  {
    std::ofstream f(script);
    f << text;
  }
  fs::path log = script;
  log.replace_extension(".log");
  return trials::run_gnuplot(script.string(), log.string());
}

}  // namespace

std::string plot_fig2(const Json& bench, const ResultsInputs& in) {
  const fs::path dir = in.figures_dir;
  fs::create_directories(dir);
  // The figure's data: detection rate and full-search time per distance bin, per detector.
  Json data;
  data["source"] = "vsgrasp-hand-bench (RUNS/fig2/hand_bench.json)";
  data["detectors"] = Json::object();
  std::ofstream dat(dir / "fig2.dat");
  dat << "# distance_m roundel_rate qr_rate roundel_full_ms qr_full_ms\n";
  std::vector<Json> bins[2];
  const char* dets[2] = {"roundel", "qr"};
  for (int d = 0; d < 2; ++d) {
    if (bench["detectors"].contains(dets[d]) && bench["detectors"][dets[d]].contains("by_distance"))
      for (const auto& b : bench["detectors"][dets[d]]["by_distance"]) bins[d].push_back(b);
    data["detectors"][dets[d]] = bins[d];
  }
  const std::size_t n = std::min(bins[0].size(), bins[1].size());
  for (std::size_t i = 0; i < n; ++i) {
    auto get = [](const Json& b, const char* k) { return b.contains(k) && b[k].is_number() ? b[k].get<double>() : NAN; };
    dat << 0.5 * (get(bins[0][i], "from_m") + get(bins[0][i], "to_m")) << " " << get(bins[0][i], "detection_rate") << " "
        << get(bins[1][i], "detection_rate") << " " << get(bins[0][i], "full_search_ms_median") << " "
        << get(bins[1][i], "full_search_ms_median") << "\n";
  }
  dat.close();
  write_json_file(dir / "fig2.json", data);
  if (!in.plots || n == 0) return "";
  const std::string term = trials::detect_png_terminal();
  if (term.empty()) return "";
  const fs::path png = dir / "fig2.png";
  const std::string script =
      "set terminal " + term + " size 900,400\nset output 'fig2.png'\nset multiplot layout 1,2\n" +
      "set xlabel 'distance (m)'\nset ylabel 'detection rate'\nset yrange [0:1.05]\nset key bottom left\n"
      "set title 'detection rate (every condition)'\n"
      "plot 'fig2.dat' using 1:2 with linespoints title 'roundel', '' using 1:3 with linespoints title 'QR'\n"
      "set ylabel 'full search (ms, median)'\nset autoscale y\nset logscale y\nset key top left\n"
      "set title 'update time, full search'\n"
      "plot 'fig2.dat' using 1:4 with linespoints title 'roundel', '' using 1:5 with linespoints title 'QR'\n"
      "unset multiplot\n";
  return draw(dir / "fig2.gp", script) && fs::exists(png) ? in.figures_link + "/fig2.png" : "";
}

std::vector<std::string> plot_fig45(const FigureTrial& t, int trial, const ResultsInputs& in) {
  const fs::path dir = in.figures_dir;
  fs::create_directories(dir);
  Json data;
  data["trial"] = trial;
  data["t_s"] = t.t;
  data["error_translation_mm"] = t.error_mm;
  data["error_rotation_deg"] = t.error_deg;
  data["gain"] = t.gain;
  write_json_file(dir / "fig4.json", data);
  Json v;
  v["trial"] = trial;
  v["t_s"] = t.t;
  v["joints"] = Json::object();
  for (std::size_t j = 0; j < trials::kArmJointNames.size(); ++j) {
    std::vector<double> col;
    for (const auto& s : t.velocity) col.push_back(s[j]);
    v["joints"][trials::kArmJointNames[j]] = col;
  }
  write_json_file(dir / "fig5.json", v);
  std::vector<std::string> out;
  if (!in.plots) return out;
  const std::string term = trials::detect_png_terminal();
  if (term.empty()) return out;
  {
    std::ofstream f(dir / "fig45.dat");
    bool arm_only = false;
    trials::write_plot_data(f, t.record, &arm_only);
  }
  trials::PlotRequest p;
  p.data_file = "fig45.dat";  // the scripts name their files in the figures' folder (run_gnuplot)
  p.terminal = term;
  p.title = "trial " + std::to_string(trial) + ", ARM_SERVO";
  p.png_file = "fig4.png";
  if (draw(dir / "fig4.gp", trials::error_plot_script(p)) && fs::exists(dir / p.png_file)) out.push_back(in.figures_link + "/fig4.png");
  p.png_file = "fig5.png";
  if (draw(dir / "fig5.gp", trials::velocity_plot_script(p)) && fs::exists(dir / p.png_file))
    out.push_back(in.figures_link + "/fig5.png");
  return out;
}

}  // namespace vsgrasp::results
