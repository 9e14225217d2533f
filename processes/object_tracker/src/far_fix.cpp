#include "vsgrasp/object_tracker/far_fix.hpp"

#include <cstdio>

#include "vsgrasp/vision/pose_convert.hpp"

namespace vsgrasp::object {

bool attach_far_fix(tracked_pose_t& m, const DetectReport& report) {
  if (m.status != tracked_pose_t::STATUS_INITIALISING || m.reason != "looking for the object") return false;
  if (!report.far) {
    if (!report.far_refused.empty()) m.reason += " (far fix refused: " + report.far_refused + ")";
    return false;
  }
  m.pose = to_pose(*report.far);
  const bool texture = report.far_source == "texture";
  m.detector = texture ? kFarTextureDetector : kFarFixDetector;
  m.nfeatures = texture ? 0 : report.far_inliers;
  char buf[96];
  if (texture)
    std::snprintf(buf, sizeof buf, "far fix: texture, %.2f m", report.far->getTranslationVector().frobeniusNorm());
  else
    std::snprintf(buf, sizeof buf, "far fix: %d keypoints, %.2f m", report.far_inliers,
                  report.far->getTranslationVector().frobeniusNorm());
  m.reason = buf;
  return true;
}

}  // namespace vsgrasp::object
