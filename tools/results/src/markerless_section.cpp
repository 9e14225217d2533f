// The hand without markers (issue 16): the same lab seeds grasped with the
// roundel plate (Table 2's PBVS group, RUNS/table2-lab), with no plate and the
// model-based hand tracker (RUNS/markerless: vsgrasp-trials --hand-plate none,
// which runs vsgrasp-hand-tracker --detector mbt), and with the plate and the
// fused detector (RUNS/markerless-fused: --hand-detector fused).
#include <sstream>

#include "page_cells.hpp"
#include "vsgrasp/results/sections.hpp"

namespace vsgrasp::results {

using namespace cells;

std::string markerless_section(const ResultsInputs& in) {
  struct Row {
    const char* campaign;
    const char* hand;
  };
  static const Row rows[] = {
      {"table2-lab", "roundel plate, `--detector roundel` (Table 2's PBVS)"},
      {"markerless", "no plate, `--detector mbt`"},
      {"markerless-fused", "roundel plate, `--detector fused`"},
  };
  std::ostringstream os;
  std::ostringstream commands;
  os << "| hand | seeds | success | time to grasp (s) | final error (mm, deg) | failure causes |\n";
  os << "|---|---|---|---|---|---|\n";
  int shown = 0;
  for (const Row& r : rows) {
    const auto c = campaign(in, r.campaign);
    if (!c) {
      commands << missing(std::string("the ") + r.campaign + " campaign", in.runs + "/" + r.campaign + "/trials.csv");
      continue;
    }
    const auto pbvs = c->group("pbvs");
    if (pbvs.empty()) continue;
    const GroupFigures f = group_figures(pbvs);
    os << "| " << r.hand << " | " << seeds_of(*c) << " | " << rate(f.successes, f.n) << " | "
       << median_of(f.time_to_grasp, 1) << " | " << median_of(f.final_error_mm, 1) << ", "
       << median_of(f.final_error_deg, 2) << " | " << cell(causes(f.failures)) << " |\n";
    if (!c->command.empty()) commands << "- `" << c->command << "`\n";
    ++shown;
  }
  if (shown == 0) return missing("the grasps without markers", in.runs + "/markerless/trials.csv");
  os << "\nTimes and errors are medians over the trials that reached GRASP. Commands:\n\n" << commands.str() << "\n";
  return os.str();
}

}  // namespace vsgrasp::results
