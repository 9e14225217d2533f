#pragma once
// Automatic (re)initialisation of the object tracker without clicks:
// keypoints of the textured box learned from reference views of known pose
// (each keypoint gets its 3D point on the CAD model's faces, ViSP's
// vpKeyPoint), matched in the current image, and the pose by RANSAC PnP.
//
// Coarse to fine, so that the box is found from afar (under 30 px wide beyond
// 0.8 m, where one pass over the whole image matches too few keypoints):
//   1. the whole image: SIFT keypoints, ratio-test matches, RANSAC pose;
//   2. if that fails, the windows where the matches of pass 1 crowd (the true
//      ones gather on the box, the false ones scatter) are cut out, upscaled
//      and searched again, their keypoints carried back to the image's pixels,
//      with a tighter reprojection bound (the box is small there).
// A pose is only returned if it fits the box: in range, in front of the
// camera, standing (the box's long axis within max_tilt_deg of the camera's
// vertical plane, pointing up: Pepper's camera does not roll), its inliers
// spread over the projected model (a distractor's few chance matches gather
// in one spot), and enough of them.
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <optional>
#include <string>
#include <vector>
#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpImage.h>
#include <visp3/vision/vpKeyPoint.h>

#include "vsgrasp/object_tracker/far_texture.hpp"

namespace vsgrasp::object {

struct InitialiserParams {
  // SIFT: the box is small in the image (18 to 120 px wide) and ORB finds too
  // few repeatable points on it at that scale.
  std::string detector = "SIFT", extractor = "SIFT", matcher = "BruteForce";  // vpKeyPoint's (learning)
  // Matching at detection: approximate nearest neighbours on k-d trees
  // (FLANN), 5 to 10 times faster than brute force on the 10 000 and more
  // reference descriptors; false: brute force.
  bool flann = true;
  int max_features = 4000;
  double match_ratio = 0.85;            // Lowe's ratio test (best / second best distance)
  int ransac_iterations = 500;
  // Pass 1, the whole image.
  int min_inliers = 20;
  double ransac_reprojection_px = 4.0;
  // Pass 2, the upscaled windows.
  int windows = 2;                      // windows searched per image (0: pass 1 only)
  int window_px = 128;                  // side of a window in the image (px), a quarter more on each side searched
  double window_upscale = 3.0;          // a window is resized by this before its keypoints are found
  int min_window_votes = 3;             // pass-1 matches a window needs to be searched
  int min_inliers_window = 12;
  double window_reprojection_px = 1.5;  // in the image's px
  // The pose must fit the box.
  double min_distance = 0.1, max_distance = 3.0;  // m, plausible camera-to-object range
  double max_tilt_deg = 35;             // the box's z axis from the camera's vertical plane (<= 0: not checked)
  double min_inlier_extent = 0.3;       // inliers' image extent / the projected model's, in u and in v (larger of the two)
  // The far fix: when no pose passes, a window's matches that fit the box
  // with fewer inliers (the box 20-30 px wide beyond about 1.1 m) still give
  // where it is seen: a bearing and a rough range (DetectReport::far), never
  // a pose to track from. The servo drives towards it (ACQUIRE) until the
  // passes above find the box. far_min_inliers 0: no far fix.
  int far_min_inliers = 6;
  double far_reprojection_px = 3.0;     // in the image's px
  double far_min_distance = 0.9;        // m: nearer, the passes above must find it
  // m: farther, a far fix (of either source) is refused (DetectReport::
  // far_refused, FarFixCounts): what the head's view of the table can give.
  // The paper's start puts the camera at most about 1.8 m from the box (the
  // base 1.5 m from the table's near edge, the box 0.12 m behind it and up to
  // 0.65 m aside); the texture search's range is good to about a fifth. A
  // texture window of the minimum height (30 px: 2.8 m) is a patch of floor
  // or wall texture, not the box.
  double far_max_distance = 2.2;
  // No window gave a fix: the whole image upscaled by this, searched for the
  // far fix alone (the box's keypoints at 1.2-1.7 m are too small for pass 1
  // to vote for a window). <= 1: not searched.
  double far_upscale = 2.0;
  // The texture search (far_texture.hpp) when pass 1 finds no pose: its best
  // texture_windows candidates are searched first as pass-2 windows (a side
  // of at least 1.6 box heights, upscaled to at most texture_window_max_px),
  // and, if no window gives a pose or a keypoint far fix, its best candidate
  // is the far fix (DetectReport::far_source "texture"): the ray through its
  // centre, the range its height gives, upright. It replaces the whole-image
  // far pass above (run only when the texture search has no candidate).
  bool far_texture = true;
  int texture_windows = 2;
  int texture_window_max_px = 600;
  FarTextureParams texture;  // its object size is set from the learned model's extent on load
};

// The far fixes given and refused since the initialiser was made (logged at exit).
struct FarFixCounts {
  uint64_t keypoints = 0, texture = 0;      // far fixes given, by source
  uint64_t refused_far = 0, refused_near = 0;  // refused: beyond far_max_distance, within far_min_distance
};

// What the last detect() did (for benchmarks and logs).
struct DetectReport {
  int pass = 0;               // 0: nothing found, 1: whole image, 2: an upscaled window
  int windows_searched = 0;
  int matches = 0;            // ratio-test matches of the pass that answered (or of pass 1)
  int inliers = 0;
  std::string rejected;       // why the last candidate pose was refused ("" if none was)
  // Nothing found (pass 0), the far fix if there was one: cMo of a window's
  // few inliers, standing and spread over the model like a pose, farther than
  // far_min_distance. Its direction from the camera is good to a few
  // pixels; its range only to about a tenth (PnP on a 25 px box).
  std::optional<vpHomogeneousMatrix> far;
  int far_inliers = 0;
  std::string far_source;     // "keypoints" or "texture" (far_texture.hpp), "" without a far fix
  // Why the last far fix refused was refused ("" if none was): its range
  // outside far_min_distance..far_max_distance. A refused texture candidate
  // gives way to the next one within range.
  std::string far_refused;
  std::vector<FarTextureCandidate> texture;  // the texture search's candidates, best first (when it ran)
};

class KeypointInitialiser {
 public:
  explicit KeypointInitialiser(const InitialiserParams& params = {});
  // Learning data written by vsgrasp-learn-box; throws std::runtime_error naming the file.
  void load(const std::string& path);
  void save(const std::string& path);
  // Adds the keypoints of one reference view: I seen from cMo, the faces of
  // the model visible in it (from vpMbTracker::getPolygonFaces).
  std::size_t learn(const vpImage<unsigned char>& I, const vpCameraParameters& cam, const vpHomogeneousMatrix& cMo,
                    const std::vector<vpPolygon>& polygons, const std::vector<std::vector<vpPoint>>& faces);
  std::size_t reference_size() const { return reference_; }
  // The object's pose in I, or nothing.
  std::optional<vpHomogeneousMatrix> detect(const vpImage<unsigned char>& I, const vpCameraParameters& cam);
  std::size_t last_inliers() const { return static_cast<std::size_t>(report_.inliers); }
  const DetectReport& last_report() const { return report_; }
  const InitialiserParams& params() const { return params_; }
  const FarFixCounts& far_counts() const { return far_counts_; }

  // "" if cMo, with these inliers (image px), fits the box; else why not.
  std::string implausible(const vpHomogeneousMatrix& cMo, const vpCameraParameters& cam,
                          const std::vector<cv::Point2f>& inliers) const;

 private:
  struct Candidate {
    vpHomogeneousMatrix cMo;
    std::vector<cv::Point2f> inliers;
    int matches = 0;
  };
  void cache_reference();
  // Keypoints and descriptors of img; with a window, carried back to the image's px.
  void features(const cv::Mat& img, std::vector<cv::KeyPoint>& kps, cv::Mat& desc);
  std::vector<cv::DMatch> match(const cv::Mat& desc) const;
  // The far fix from the whole image upscaled by far_upscale (into report_).
  void far_pass(const cv::Mat& J, const cv::Mat& K, const vpCameraParameters& cam);
  std::optional<Candidate> solve(const std::vector<cv::KeyPoint>& kps, const std::vector<cv::DMatch>& matches,
                                 const cv::Mat& K, double reprojection_px, int min_inliers);

  InitialiserParams params_;
  std::unique_ptr<vpKeyPoint> kp_;
  std::size_t reference_ = 0;
  cv::Mat train_descriptors_;
  cv::Ptr<cv::DescriptorMatcher> matcher_;  // k-d trees on the reference descriptors
  std::vector<cv::Point3f> train_points_;
  cv::Point3f model_min_, model_max_;  // the reference points' bounding box (object frame)
  // "" if a far fix at range d (m) is within far_min_distance..far_max_distance;
  // else why not, counted and put on report_.far_refused.
  std::string far_range_refused(double d, const char* source);

  DetectReport report_;
  FarFixCounts far_counts_;
};

}  // namespace vsgrasp::object
