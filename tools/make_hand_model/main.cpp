// vsgrasp-make-hand-model: writes the hand's CAD model (ViSP .cao) for the
// model-based hand tracker (vsgrasp-hand-tracker --detector mbt) from the
// URDF's visual geometry, in the hand frame h of HAND_POSE (r_gripper).
// Deterministic: the same URDF and options give the same file.
#include <CLI/CLI.hpp>

#include <fstream>
#include <iostream>
#include <sstream>

#include "vsgrasp/hand_tracker/hand_cad_model.hpp"

using namespace vsgrasp;

int main(int argc, char** argv) {
  CLI::App app("vsgrasp-make-hand-model: the hand's ViSP .cao model from the URDF, in the hand frame");
  std::string urdf = "models/pepper.urdf", out = "models/hand.cao";
  hand::HandCadOptions o;
  bool no_fingers = false, no_forearm = false, phalanges = false;
  app.add_option("--urdf", urdf, "robot description")->capture_default_str();
  app.add_option("--out", out, "the .cao to write ('-': standard output)")->capture_default_str();
  app.add_option("--opening", o.opening, "hand opening the fingers are modelled at (RHand, 0 closed .. 1 open)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  app.add_flag("--no-fingers", no_fingers, "leave the fingers out (only what does not move with them)");
  app.add_flag("--no-forearm", no_forearm, "leave the forearm's cylinder out");
  app.add_flag("--phalanges", phalanges, "every phalanx's box instead of the fingers' outline box");
  app.add_option("--exclude", o.exclude, "links left out (name prefixes)")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  o.fingers = !no_fingers;
  o.forearm = !no_forearm;
  o.finger_outline = !phalanges;
  try {
    const auto model = RobotModel::load(urdf);
    const hand::HandCadModel m = hand::make_hand_cad_model(*model, o);
    std::ostringstream args;
    args << "--opening " << o.opening << (no_fingers ? " --no-fingers" : "") << (no_forearm ? " --no-forearm" : "")
         << (phalanges ? " --phalanges" : "");
    for (const auto& x : o.exclude) args << " --exclude " << x;
    const std::vector<std::string> comment = {
        "vsgrasp hand model for the model-based hand tracker, in the hand frame h (URDF link " + o.hand_link + ")",
        "made by vsgrasp-make-hand-model --urdf models/pepper.urdf " + args.str() + " (do not edit)",
        "parts (link: shape, centre in h):"};
    if (out == "-") {
      hand::write_cao(std::cout, m, comment);
    } else {
      std::ofstream os(out);
      if (!os) {
        std::cerr << out << ": cannot write\n";
        return 2;
      }
      hand::write_cao(os, m, comment);
      if (!os) {
        std::cerr << out << ": write failed\n";
        return 2;
      }
    }
    std::cerr << m.points.size() << " points, " << m.faces.size() << " faces, " << m.cylinders.size() << " cylinders\n";
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
  return 0;
}
