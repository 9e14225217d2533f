#pragma once
// Coarse search for the markerless hand tracker: the hand's model edges
// (the boxes' edges of the faces turned to the camera, the cylinders' limbs)
// projected at a candidate cMh and scored by how well they lie on the image's
// edges: at points sampled along each projected edge, the grey-level
// gradient across it on a half-size, smoothed image, saturated (g / (g + g0))
// so that one strong edge (a table's border) does not outweigh many weak
// ones, averaged over the samples (0: no edge anywhere, towards 1: every
// model edge on a contrasted image edge). The search walks a grid of camera-
// frame translations around the joints' prediction (its uncertainty), at the
// predicted orientation and turned a few degrees about each axis, keeps the
// best few of each orientation well apart, and climbs each locally in
// translation and rotation: the starting poses for ViSP's fine tracking. The same score at
// the tracked pose is a health check.
#include <opencv2/core.hpp>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>
#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpHomogeneousMatrix.h>

namespace vsgrasp::hand {

class HandEdgeModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The .cao's geometry (V1: points, faces from points, cylinders), hand frame.
struct HandEdgeModel {
  struct Cylinder {
    int a, b;
    double radius;
  };
  std::vector<cv::Point3d> points;
  std::vector<std::vector<int>> faces;  // ViSP order: (p1 - p0) x (p2 - p1) points out
  std::vector<Cylinder> cylinders;
  // Unique face edges (point indices) and the faces each borders.
  struct Edge {
    int a, b;
    std::vector<int> faces;
  };
  std::vector<Edge> edges;
};

// Throws HandEdgeModelError for a file it cannot read or that ends early.
HandEdgeModel load_hand_edge_model(const std::string& cao);

struct HandEdgeSearchParams {
  double xy_half_m = 0.048;   // translation searched across the view, each way
  double xy_step_m = 0.004;
  double z_half_m = 0.02;     // along the line of sight (the climbs go farther)
  double z_step_m = 0.02;
  // The grid is walked at the predicted orientation and turned by rot_deg
  // each way about each camera axis (the joints' calibration error turns the
  // hand too, 5-8 deg in the lab profile: a grid of translations alone then
  // misses the hand by more than its edges' width). 0: translations only.
  double rot_deg = 6;
  // The grid's score samples the edges this far apart (half-size pixels);
  // the climbs and the health check every sample_px.
  double grid_sample_px = 6;
  int candidates = 2;         // grid cells climbed per orientation (its best, well apart)
  int keep = 3;               // hypotheses handed to the fine tracker
  double separation_m = 0.012;  // climbed cells at least this far apart (or turned apart)
  double climb_step_m = 0.002, climb_step_rad = 0.025, climb_min_m = 0.0005;
  double contrast = 40;       // g0 of the saturation, Sobel units on the half-size image
  double sample_px = 2;       // sample spacing along an edge, half-size pixels
  // The sub-pixel refinement (refine()): on the full-size image, sites every
  // refine_sample_px along the model's edges, each searched refine_range_px
  // each way across its edge for the gradient's peak (interpolated between
  // pixels), and the pose moved by robust Gauss-Newton steps onto them.
  double refine_sample_px = 4;
  double refine_range_px = 4;
  int refine_iterations = 4;
  double refine_min_gradient = 24;  // Sobel units (3x3, full size): weaker peaks are no edge
  int refine_min_sites = 40;
  // A refinement that moves the pose farther went onto other edges: not taken.
  double refine_max_move_m = 0.02, refine_max_turn_deg = 5;
};

class HandEdgeSearch {
 public:
  HandEdgeSearch(HandEdgeModel model, const HandEdgeSearchParams& params) : model_(std::move(model)), params_(params) {}
  // The undistorted 8-bit grey image and its camera (full size).
  void set_image(const cv::Mat& gray, const vpCameraParameters& cam);
  // Edge agreement of the model at cMh, 0..1 (0 if no edge projects into the image).
  double score(const vpHomogeneousMatrix& cMh) const;
  struct Hypothesis {
    vpHomogeneousMatrix cMh;
    double score;
  };
  // Best first, at most params.keep, each climbed to its local best.
  std::vector<Hypothesis> search(const vpHomogeneousMatrix& predicted) const;
  // The pose moved onto the image's edges to a fraction of a pixel: ViSP's
  // moving edges sit on whole pixels, which on the hand's silhouette is a
  // scale error (a depth error of 1% of the distance). Each site's edge is
  // the gradient's peak across the projected model edge, interpolated
  // between pixels; Tukey-weighted Gauss-Newton in the camera frame. Returns
  // the fraction of sites that found an edge within a pixel at the end (0
  // and cMh unchanged when too few sites found one: refine_min_sites).
  struct Refinement {
    double matched = 0;   // fraction of the sites within 1 px of an edge at the end
    double residual_px = 0;  // median distance of those sites to their edge
    int sites = 0;
    bool moved = false;
  };
  Refinement refine(vpHomogeneousMatrix& cMh) const;
  const HandEdgeSearchParams& params() const { return params_; }
  const HandEdgeModel& model() const { return model_; }

 private:
  // The model's edges seen at cMh (faces turned to the camera, cylinders' limbs), camera frame.
  std::vector<std::pair<cv::Point3d, cv::Point3d>> segments(const vpHomogeneousMatrix& cMh) const;
  // The agreement with samples every sample_px along the edges.
  double score_on(const vpHomogeneousMatrix& cMh, double sample_px) const;
  double climb(vpHomogeneousMatrix& cMh, double start) const;
  HandEdgeModel model_;
  HandEdgeSearchParams params_;
  cv::Mat gx_, gy_;  // half-size gradients (float)
  cv::Mat full_;  // the full-size image, for refine()
  double fpx_ = 0, fpy_ = 0, fu0_ = 0, fv0_ = 0;  // full-size intrinsics
  double px_ = 0, py_ = 0, u0_ = 0, v0_ = 0;  // half-size intrinsics
};

}  // namespace vsgrasp::hand
