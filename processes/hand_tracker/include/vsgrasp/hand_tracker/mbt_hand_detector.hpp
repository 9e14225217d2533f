#pragma once
// The hand without markers: ViSP's model-based tracker (vpMbGenericTracker,
// moving edges, KLT points too where the hand has texture) on the hand's CAD
// model (models/hand.cao, in the hand frame h: vsgrasp-make-hand-model).
//
// Every frame starts from a prediction. While the track is healthy: the last
// pose carried to this frame by the joints' increments through the nominal
// model (tMc(head now)^-1 tMc(head then) cMh tMh(arm then)^-1 tMh(arm now)),
// or the last pose itself when no joint reading came. After a loss, or on the
// first frame: the joints' prediction cMh = tMc^-1 tMh itself, off by the
// calibration error, with a wider edge search and a few iterations on the
// same image to converge from it. Health decides TRACKING or LOST (with the
// reason): enough moving-edge sites, ViSP's projection error, and the pose
// no farther from the joints' prediction than the calibration error can put
// it (a pose that followed the table's or the box's edges instead).
#include <array>
#include <memory>
#include <vector>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpImage.h>

#include "vsgrasp/camera_info_t.hpp"
#include "vsgrasp/hand_tracker/hand_edge_search.hpp"
#include "vsgrasp/hand_tracker/hand_pose_prediction.hpp"
#include "vsgrasp/image_t.hpp"
#include "vsgrasp/tracked_pose_t.hpp"

class vpMbGenericTracker;

namespace vsgrasp::hand {

class MbtHandError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct MbtHandParams {
  std::string model;                  // .cao in the hand frame (models/hand.cao)
  std::string config;                 // tracker settings (models/hand.xml)
  std::string features = "edge";      // edge | edge+klt
  int min_features = 20;              // moving-edge sites + KLT points
  double max_projection_error_deg = 35;       // ViSP's projection error, 0..90 deg
  double max_init_projection_error_deg = 28;  // on the frame of a (re)initialisation
  // The tracked pose this far from the joints' prediction is another
  // object's edges: the calibration error stays well inside it.
  double max_prediction_error_m = 0.06;
  double max_prediction_error_deg = 20;
  // From a start (the prediction, or each coarse hypothesis): edge search
  // range (px) and track() iterations on the same image, stopped when the
  // pose moves less than init_converged_m. The coarse search brings the start
  // within a few pixels: a short range keeps ViSP off the nearby edges.
  int init_range_px = 12;
  int init_iterations = 3;
  double init_converged_m = 0.0003;
  // ViSP's scan-line hidden-line test (parts hiding one another's edges):
  // off, the faces turned away from the camera are still left out.
  bool scanline_visibility = false;
  // The back of the hand (the model's highest face turned to +z, where the
  // plate was): plain, and unlike what is around it. Edges alone fit the
  // floor's tile joints too; the hand's back is a plain plastic face. Its
  // inner part's grey levels must vary less than max_back_stddev, and their
  // mean differ from a 6 px band around the face by min_back_contrast.
  double max_back_stddev = 20;
  double min_back_contrast = 15;
  // A face that varies more is still plain where not hidden (a finger, a
  // cable across it) if this fraction of it lies within max_back_stddev / 2
  // of its median; the medians are then compared for the contrast. 1: off.
  double min_back_plain_fraction = 0.6;
  // Off where the back carries the marker plate (--detector fused).
  bool back_check = true;
  // Coarse to fine from a prediction: the edge-agreement search over the
  // prediction's uncertainty (hand_edge_search.hpp), then ViSP's fine
  // tracking from each kept hypothesis; the healthy one whose model edges
  // agree best with the image is kept. Off: ViSP from the prediction alone.
  bool coarse_search = true;
  HandEdgeSearchParams search;
  // Health: the model's edges at the tracked pose must lie on image edges.
  double min_edge_agreement = 0.3;
  // After ViSP, the pose moved onto the image's edges to a fraction of a
  // pixel (HandEdgeSearch::refine: ViSP's moving edges sit on whole pixels,
  // which on the hand's silhouette puts it 1% of the distance too far).
  bool refine = true;
};

class MbtHandDetector {
 public:
  explicit MbtHandDetector(const MbtHandParams& params);
  ~MbtHandDetector();
  MbtHandDetector(const MbtHandDetector&) = delete;
  MbtHandDetector& operator=(const MbtHandDetector&) = delete;

  void set_camera(const camera_info_t& info);  // throws CameraModelError
  bool has_camera() const { return have_camera_; }
  // The joints' prediction for the next frame processed (the reading nearest its capture).
  void set_prediction(const HandPrediction& p) { prediction_ = p; }
  void clear_prediction() { prediction_.reset(); }

  tracked_pose_t process(const image_t& image);
  tracked_pose_t process(const cv::Mat& gray, int64_t source_utime);
  // Forget the track: the next frame starts from the prediction.
  void reset();
  // Track on from cMh on the next frame (a pose from elsewhere: the roundels),
  // with `prediction` the joints' prediction of the frame cMh was measured on.
  void seed(const vpHomogeneousMatrix& cMh, const std::optional<HandPrediction>& prediction);
  bool tracking() const { return last_.has_value(); }
  // track() calls on the last frame (1 while tracking, more after a loss).
  int iterations() const { return iterations_; }
  // Edge agreement (0..1, hand_edge_search.hpp) of the last frame's pose.
  double edge_agreement() const { return edge_agreement_; }
  // The refinement's figures on the last frame's pose (matched: the fraction
  // of its edge sites within a pixel of an image edge; 0 when not refined).
  const HandEdgeSearch::Refinement& refinement() const { return refinement_; }
  // Hypotheses the fine tracker was started from on the last frame.
  int hypotheses() const { return hypotheses_; }
  const char* name() const { return "mbt"; }

 private:
  struct Last {
    vpHomogeneousMatrix cMh;
    std::optional<HandPrediction> prediction;  // the joints of that frame
  };
  tracked_pose_t make(int64_t source_utime, int8_t status, const std::string& reason) const;
  // Why the image at cMh_ does not show the hand's back ("" if it does).
  std::string back_of_hand_check() const;
  void undistort(const cv::Mat& gray);
  // ViSP from `start` on I_ (several passes when recovering); cMh_ and the
  // feature counts after it. Throws vpException.
  void fine(const vpHomogeneousMatrix& start, bool recover);
  // Why cMh_ is not the hand ("" when healthy).
  std::string health(bool recover, const std::optional<HandPrediction>& pred);

  MbtHandParams params_;
  std::unique_ptr<vpMbGenericTracker> tracker_;
  int me_range_ = 0;  // the settings file's range (tracking)
  camera_info_t info_;
  vpCameraParameters cam_;
  bool have_camera_ = false;
  cv::Mat map1_, map2_;
  vpImage<unsigned char> I_;
  std::optional<HandPrediction> prediction_;
  std::optional<Last> last_;
  bool visp_started_ = false;  // initFromPose called since the camera was set
  vpHomogeneousMatrix cMh_;
  std::vector<std::array<double, 3>> back_;  // the back face's corners, hand frame
  std::unique_ptr<HandEdgeSearch> search_;
  cv::Mat undistorted_;
  double edge_agreement_ = 0;
  HandEdgeSearch::Refinement refinement_;
  int hypotheses_ = 0;
  double projection_error_ = 0;
  unsigned edge_ = 0, klt_ = 0;
  int iterations_ = 0;
};

}  // namespace vsgrasp::hand
