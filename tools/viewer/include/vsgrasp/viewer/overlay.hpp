#pragma once
// Draws one paired frame: the object's CAD model at cMo (green TRACKING,
// orange INITIALISING, not drawn when LOST), the hand frame axes at cMh and
// its marker detections, the desired hand frame cMh* = cMo * oMh*, and the
// status panel. Only the poses of the frame itself are used (FramePairing
// made sure they belong to this image).
#include <opencv2/core.hpp>
#include <optional>
#include <vector>
#include <visp3/core/vpHomogeneousMatrix.h>

#include "vsgrasp/viewer/cao_model.hpp"
#include "vsgrasp/viewer/frame_pairing.hpp"
#include "vsgrasp/viewer/projector.hpp"

namespace vsgrasp::viewer {

struct OverlayOptions {
  const CaoModel* model = nullptr;                // the object's model (none: no box drawn)
  std::optional<vpHomogeneousMatrix> oMh_star;    // the grasp offset (none: no desired frame)
  double axis_length = 0.04;                      // m
  bool panel = true;
};

struct OverlayReport {
  bool box_drawn = false, hand_axes_drawn = false, desired_drawn = false;
  int markers_drawn = 0;
  std::vector<cv::Point2d> box_points;   // projected model points (projectable ones)
  std::vector<cv::Point2d> hand_axes;    // origin, x, y, z ends (when drawn)
  int panel_height = 0;
  std::string note;                       // why something was not drawn
};

const cv::Scalar kTrackingColour(0, 220, 0);
const cv::Scalar kInitialisingColour(0, 165, 255);

// The annotated BGR copy of the frame's image.
cv::Mat draw_overlay(const PairedFrame& f, const OverlayOptions& o, OverlayReport* report = nullptr);

// Building blocks (pixels only where something is drawn).
// Returns false if nothing of the model could be projected.
bool draw_model(cv::Mat& bgr, const Projector& cam, const CaoModel& model, const vpHomogeneousMatrix& cMo,
                const cv::Scalar& colour, int thickness, std::vector<cv::Point2d>* projected = nullptr);
// x red, y green, z blue; dashed draws every other piece (the desired frame).
bool draw_axes(cv::Mat& bgr, const Projector& cam, const vpHomogeneousMatrix& cMf, double length, int thickness,
               bool dashed, const std::string& label, std::vector<cv::Point2d>* ends = nullptr);
int draw_markers(cv::Mat& bgr, const tracked_pose_t& pose);

}  // namespace vsgrasp::viewer
