#pragma once
// The far fix on OBJECT_POSE: while the initialiser finds no pose (the box too
// small in the image, beyond about 1.1 m), the few keypoints that still fit the
// box (KeypointInitialiser's DetectReport::far) say where it is seen. The
// message stays INITIALISING, never TRACKING; it carries that coarse cMo in
// `pose`, `detector` kFarFixDetector (kFarTextureDetector for the texture
// search's) and the inliers in `nfeatures` (0 for the texture search's). A reader
// takes from it a bearing and a rough range to drive towards (the servo's
// ACQUIRE), nothing to servo on.
#include "vsgrasp/object_tracker/keypoint_initialiser.hpp"
#include "vsgrasp/tracked_pose_t.hpp"

namespace vsgrasp::object {

inline constexpr const char* kFarFixDetector = "far-keypoints";
// The far fix of the texture search (far_texture.hpp, DetectReport::far_source
// "texture"): a ray and the range the box's size in the image gives.
inline constexpr const char* kFarTextureDetector = "far-texture";

// Puts report.far on m if m is the INITIALISING answer of the image the
// report was made on ("looking for the object": the initialiser ran and found
// no pose) and there is a far fix; else m is left as it is, but for a far fix
// refused for its range (DetectReport::far_refused), which that answer's
// reason names. True if attached.
bool attach_far_fix(tracked_pose_t& m, const DetectReport& report);

}  // namespace vsgrasp::object
