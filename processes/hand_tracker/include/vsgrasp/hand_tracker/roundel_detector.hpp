#pragma once
// Roundel (black ring, white disc) detector after the WhyCon method
// (Krajnik et al., J. Intell. Robot. Syst. 2014; Nitsche et al. 2015),
// written from the papers:
//  - pixels are classified black or white only when the search reaches them
//    (lazy thresholding), with one threshold for the frame;
//  - a black pixel not yet seen starts a flood fill of its segment; a segment
//    of the right size whose centre is white is a ring candidate, and a flood
//    fill of the white from that centre gives its inner disc;
//  - tests: size, the ring's and the disc's pixel counts against the areas of
//    the ellipse fitted to them (roundness), the disc-to-ring area ratio of
//    the layout, and the concentricity of the two segments;
//  - the ellipse (centre, semi-axes, orientation) comes from the eigen
//    analysis of the pixel covariance of ring + disc, the centre is their
//    sub-pixel centroid;
//  - after a success the threshold moves to the middle of the black and white
//    levels seen; after a failure it steps through a binary subdivision of
//    the grey range;
//  - in tracking, the search starts at the last known centres and stays in a
//    window around each, so its cost does not depend on the image size.
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace vsgrasp::hand {

struct RoundelParams {
  double inner_to_outer = 0.41;   // inner / outer diameter of the roundels
  int min_ring_pixels = 12;       // smallest ring worth testing
  double max_ring_fraction = 0.02;  // largest ring: this fraction of the image
  double roundness_tolerance = 0.35;  // |pixels / ellipse area - 1|
  double ratio_min = 0.3, ratio_max = 2.0;  // measured / expected disc-to-ring pixel ratio (small, blurred rings drift)
  double concentricity = 0.2;     // centre distance, as a fraction of the outer semi-minor axis (+1 px)
  int initial_threshold = 128;
  double window_scale = 2.5;      // tracking window half-size in outer diameters
};

struct Roundel {
  double u = 0, v = 0;            // sub-pixel centre (px)
  double semi_major = 0, semi_minor = 0, angle = 0;  // outer ellipse (px, rad)
  int ring_pixels = 0, disc_pixels = 0;
  double black = 0, white = 0;    // mean grey levels of ring and disc
  double score = 0;               // 1 = perfect roundness and ratio
};

struct DetectorStats {
  long pixels_tested = 0;  // pixels classified by the threshold
  long segments = 0;       // flood fills
  bool full_search = false;
  std::vector<int> thresholds;  // of the whole-image (or area) passes, in order
};

class RoundelDetector {
 public:
  explicit RoundelDetector(const RoundelParams& params = {});

  // Finds up to `wanted` roundels in a CV_8UC1 image. `hints` are centres to
  // search around first (the last known ones); the rest of the image is
  // searched only if some are still missing and `full_search_if_missing`.
  std::vector<Roundel> detect(const cv::Mat& gray, std::size_t wanted, const std::vector<cv::Point2d>& hints = {},
                              bool full_search_if_missing = true);
  // One more pass over the same frame (or over `area` of it) at this
  // threshold, the detector's own threshold left as it is: up to max_found
  // roundels, best first. The statistics add up over the frame's passes.
  std::vector<Roundel> detect_at(const cv::Mat& gray, int threshold, std::size_t max_found, const cv::Rect& area = {});
  // The image's own threshold (Otsu, from a subsampled histogram).
  static int otsu_threshold(const cv::Mat& gray);
  // Tell the detector whether the last detection led to a pose (adapts the threshold).
  void feedback(bool success, const std::vector<Roundel>& used);

  // Diagnostics: what the tests make of the ring met first going sideways
  // from `centre` (within radius px) at this threshold.
  std::string explain(const cv::Mat& gray, int threshold, const cv::Point2d& centre, double radius);

  int threshold() const { return threshold_; }
  const DetectorStats& stats() const { return stats_; }
  const RoundelParams& params() const { return params_; }

 private:
  struct Segment {
    long n = 0;
    double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0, si = 0;
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    bool clipped = false;  // touches the image border or exceeded the size cap
  };
  bool black(int idx) const { return data_[idx] < threshold_; }
  // Flood fill from idx over pixels of the given class; marks them with id.
  Segment fill(int idx, bool want_black, uint32_t id, long cap, const cv::Rect& bounds);
  enum class Verdict { roundel, clipped, small, filled, open_disc, concentric, round, ratio };
  Verdict test_candidate(int idx, Roundel* out);
  void scan(const cv::Rect& area, std::size_t wanted, std::vector<Roundel>& found);
  void begin_pass(const cv::Mat& gray);  // the frame's pixels, no segment of it marked yet

  RoundelParams params_;
  int threshold_;
  int failures_ = 0;
  double last_diameter_ = 20;  // px, outer diameter of the last roundels used
  DetectorStats stats_;
  const uint8_t* data_ = nullptr;
  int width_ = 0, height_ = 0;
  std::vector<uint32_t> mark_;  // segment id per pixel; ids below frame_base_ are from older frames
  uint32_t next_id_ = 1, frame_base_ = 1;
  std::vector<int> stack_;
};

}  // namespace vsgrasp::hand
