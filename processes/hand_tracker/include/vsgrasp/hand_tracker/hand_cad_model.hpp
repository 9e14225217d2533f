#pragma once
// The hand's CAD model for ViSP's model-based tracker, made from the URDF's
// visual geometry: the r_wrist link's box and cylinder, the forearm's
// cylinder (it turns about its own axis with RWristYaw, so its outline does
// not move in the hand frame), and the fingers at the hand opening the servo
// holds in ARM_SERVO (RHand = 1: open; the mimic joints follow it), as their
// outline box by default.
// Points are written in the hand frame h (URDF link r_gripper), the frame of
// HAND_POSE's cMh. The marker plate (material vsgrasp_hand_plate) is left out:
// the model is the hand without markers.
#include <Eigen/Geometry>
#include <ostream>
#include <string>
#include <vector>

#include "vsgrasp/robot_model/robot_model.hpp"

namespace vsgrasp::hand {

struct HandCadOptions {
  std::string hand_link = "r_gripper";   // the model's frame (HAND_POSE's h)
  std::string wrist_link = "r_wrist";    // every visual below it, and the forearm's cylinder above it
  std::string hand_joint = "RHand";      // the fingers' mimic joints follow it
  double opening = 1.0;                  // RHand command (0 closed .. 1 open), clamped to its limits
  bool fingers = true;
  // The fingers as one box: the bounding box, in the hand frame, of their
  // visuals at the opening (at the servo's they lie straight side by side,
  // 2 mm apart: their outline is what the camera sees, and the phalanges'
  // inner faces and the gaps would only give edges that are not there).
  bool finger_outline = true;
  // Links left out (name prefixes): the thumb lies under the palm, pointing
  // back, hidden by the palm and the wrist from the camera above the hand.
  std::vector<std::string> exclude = {"RThumb"};
  bool forearm = true;
};

struct HandCadModel {
  struct Cylinder {
    int a, b;  // axis end points (indices into points)
    double radius;
  };
  std::vector<Eigen::Vector3d> points;  // hand frame, m
  std::vector<std::vector<int>> faces;  // ViSP order: (p1 - p0) x (p2 - p1) points out of the solid
  std::vector<Cylinder> cylinders;
  std::vector<std::string> parts;       // one line per part: link and shape
};

// Throws RobotModelError for a URDF without the links, or with a visual the
// model cannot hold (a mesh, a forearm visual that is not a cylinder on the
// wrist's axis).
HandCadModel make_hand_cad_model(const RobotModel& model, const HandCadOptions& options = {});

// ViSP's .cao (V1) text, with `comment` lines at the top.
void write_cao(std::ostream& os, const HandCadModel& m, const std::vector<std::string>& comment);

}  // namespace vsgrasp::hand
