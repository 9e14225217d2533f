#pragma once
// Drift correction of the object tracker by its keypoints: every so many
// TRACKING frames the keypoint initialiser searches the image, and its pose,
// when it agrees with the tracked one, becomes the pose the tracker goes on
// from (the features seeded again there).
//
// Why: the model-based tracker only holds an absolute pose through its moving
// edges, and those are pulled inwards by the box's texture near its outline
// (the box looks smaller: too far along the line of sight, 1-2 % of the
// range); its KLT points only measure the motion since their seeding, so an
// offset there stays, frame after frame. The keypoints' PnP pose is absolute:
// on the lab trials' images at 0.35-0.45 m it is within about 1 mm of the
// truth, where the tracked pose had drifted 2-15 mm and up to 10 deg
// (processes/README.md, "The object's depth offset").
//
// The decision only (no image, no ViSP tracker): ObjectTracker calls due()
// on each TRACKING frame, searches when it says so, and gives decide() what
// the search found.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpImage.h>

namespace vsgrasp::object {

struct AnchorParams {
  // TRACKING frames between two searches (0: never). 15: once a second at
  // the lab's 15 fps; a search costs one keypoint detection (100-200 ms of
  // one core on a loaded 2-core machine).
  int every_frames = 15;
  // A detection this near the tracked pose is the same box: the tracker goes
  // on from the detection. The tracker drifts by centimetres and degrees
  // between searches at worst; a wrong detection (chance matches, the hand's
  // outline) is off by decimetres or tens of degrees.
  double agree_m = 0.03, agree_rad = 0.3;
  // A detection farther than that is only taken when the next image's
  // search finds the same pose again (within these): two detections that
  // agree with each other but not with the tracker mean the tracker has slid
  // off the box. The tracker's own (re)initialisation bounds.
  double confirm_m = 0.02, confirm_rad = 0.1;
  // The search looks at the tracked box's projection with this much of its
  // width and height added on each side, not the whole image (the keypoints
  // cost in proportion to the pixels: at 0.4 m the window is about a sixth
  // of the image). <= 0: the whole image.
  double window_margin = 0.5;
  // A detection whose vertical (the model's z axis) has turned by more than
  // this from the tracked pose's is refused, however often it repeats: the box
  // stands on the table, it slides and turns about the vertical, it does not
  // lie down. With the hand over the box the keypoints match the box's
  // texture on a pose lying on its side, twice alike (lab push trials: 32-147
  // mm, 70-109 deg off, 94-102 deg tilted, re-anchored the tracker there).
  double max_tilt_rad = 0.35;
  // An early search, before every_frames, when the tracked pose left where
  // the box would be had it stood still since the keypoints last saw it
  // (ObjectTracker: their last pose carried by the camera's motion since) by
  // early_m or more: a push, or the moving edges and KLT points sliding along
  // the line of sight under the hand (lab: 6-27 mm in a frame, held up to
  // every_frames frames); at most once in early_min_frames frames (each
  // search costs one keypoint detection). early_m <= 0: never early.
  double early_m = 0.006;
  int early_min_frames = 1;
};

// The window of I the search looks at (AnchorParams::window_margin) around
// the box's bounding box (object frame) projected at cMo, at least min_side
// px wide and high, inside I; and the camera of that window (the principal
// point moved by its corner), so that a pose found in it is cMo of the
// camera. The whole image when the box's projection is not in front of the
// camera or the margin is <= 0.
struct AnchorWindow {
  vpImage<unsigned char> image;
  vpCameraParameters cam;
  int u0 = 0, v0 = 0;  // the window's top-left corner in I
  bool whole = true;
};
AnchorWindow anchor_window(const vpImage<unsigned char>& I, const vpCameraParameters& cam, const vpHomogeneousMatrix& cMo,
                           const Eigen::Vector3d& bbox_min, const Eigen::Vector3d& bbox_max, double margin,
                           int min_side = 96);

// The angle between the model's z axes of two poses (rad): how far one is
// tilted from the other.
double tilt_between(const vpHomogeneousMatrix& a, const vpHomogeneousMatrix& b);

enum class AnchorVerdict {
  Kept,      // nothing found, or a first detection away from the tracked pose: go on tracking
  Anchored,  // the detection agrees with the tracked pose: go on from the detection
  Moved,     // two detections agree with each other, not with the tracked pose: start again from the detection
};

struct AnchorCounts {
  uint64_t searches = 0, anchored = 0, moved = 0, not_found = 0, disagreed = 0;
  uint64_t tilted = 0;  // refused: the detection's vertical turned by more than max_tilt_rad
  uint64_t early = 0;   // searches made early, for a departure from the predicted pose
};

class KeypointAnchor {
 public:
  explicit KeypointAnchor(const AnchorParams& params = {});
  // Counts one TRACKING frame; true when its image is to be searched (every
  // every_frames frames, and on the frame after a disagreeing detection).
  // `departed`: this frame's tracked pose left the keypoints' last one (carried
  // by the camera's motion) by early_m or more: a search now, if
  // early_min_frames have passed since the last.
  bool due(bool departed = false);
  // What the search of a frame found, against the pose tracked on that frame.
  AnchorVerdict decide(const std::optional<vpHomogeneousMatrix>& found, const vpHomogeneousMatrix& tracked);
  // After a loss or a (re)initialisation: the count starts again and a
  // waiting disagreeing detection is dropped.
  void reset();
  // Why the last verdict was given ("" for Kept with nothing found).
  const std::string& last_reason() const { return reason_; }
  const AnchorCounts& counts() const { return counts_; }
  const AnchorParams& params() const { return params_; }

 private:
  AnchorParams params_;
  int since_ = 0;
  bool retry_ = false;
  std::optional<vpHomogeneousMatrix> candidate_;  // a disagreeing detection waiting for the next search
  std::string reason_;
  AnchorCounts counts_;
};

}  // namespace vsgrasp::object
