#pragma once
// The plate's roundels through RoundelDetector, with a search that knows the
// plate: the roundels found must be the layout's (alike in size, in its
// shape, with the ellipse sizes its affine image predicts). When the
// detector's threshold does not show them (after a loss it is a guess, and
// clutter can fill the count), more passes over the same frame at other
// thresholds: the image's own (Otsu), the middle of the grey levels of the
// rings found so far, then a ladder over the grey range. Then, when 3 of the
// roundels fit the layout, a pass in the window where the layout puts the
// fourth, at the window's own threshold and around the three's. Everything
// found is handed to the tracker, whose identification margins and pose
// checks still decide. While the plate stays lost the whole search runs
// every few frames only (the hand out of view costs little more than before).
#include "vsgrasp/hand_tracker/plate_detector.hpp"
#include "vsgrasp/hand_tracker/plate_layout_fit.hpp"
#include "vsgrasp/hand_tracker/roundel_detector.hpp"

namespace vsgrasp::hand {

struct RoundelPlateParams {
  // A group fits the layout: affine residual (relative to the group's spread) below this...
  double max_affine_residual = 0.08;
  // ...and each ellipse within this fraction (+1.5 px) of the affine prediction.
  double ellipse_tolerance = 0.35;
  int max_passes = 6;           // whole-image passes in one frame, the first included
  // While the plate stays lost (the hand out of view), the full search
  // (max_passes and the completion) every this many frames, and in between
  // the detector's threshold and Otsu's only, as before the plate search.
  int full_search_every = 4;
  int threshold_spacing = 8;    // a threshold closer than this to one tried is not tried
};

class RoundelPlateDetector : public PlateDetector {
 public:
  explicit RoundelPlateDetector(const HandPlateLayout& layout, const RoundelPlateParams& params = {});
  const char* name() const override { return "roundel"; }
  std::vector<Eigen::Vector3d> object_points() const override;
  PlateObservation detect(const cv::Mat& gray, const std::vector<cv::Point2d>& hints) override;
  void feedback(bool success, const PlateObservation& used) override;
  void reset() override { lost_streak_ = 0; }
  const RoundelDetector& detector() const { return detector_; }
  // Passes over the last frame (1: the detector's threshold sufficed).
  int passes() const { return passes_; }
  // What found a group that fits the layout in the last frame: "threshold"
  // (the detector's own), "otsu", "levels", "ladder" (one pass), "union" (of
  // the passes), "completion" (the layout's window for a fourth), or "".
  const std::string& found_by() const { return found_by_; }

  // The best group of candidates that fits the layout (indices in layout
  // order), or empty. Public for the tests.
  std::vector<int> layout_group(const std::vector<Roundel>& candidates) const;

 private:
  // Adds the roundels of `more` not already in `pool` (same centre).
  static void merge(std::vector<Roundel>& pool, const std::vector<Roundel>& more);
  // The 3-of-4 completion: roundels in the window where the layout puts the
  // missing marker of a triple that fits it (ellipse sizes and orientation
  // from the triple's affine map), at the window's own threshold and at
  // steps around the triple's. True once the pool holds a group that fits.
  bool complete(const cv::Mat& gray, std::vector<Roundel>& pool);

  HandPlateLayout layout_;
  RoundelPlateParams params_;
  RoundelDetector detector_;
  std::vector<Eigen::Vector3d> object_;
  LayoutFit fit_;
  std::vector<Roundel> last_;
  int passes_ = 0;
  std::string found_by_;
  int lost_streak_ = 0;  // frames without a pose since the last one
};

}  // namespace vsgrasp::hand
