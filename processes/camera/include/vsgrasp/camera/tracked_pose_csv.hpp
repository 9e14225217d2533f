#pragma once
// The CSV the trackers' offline mode writes (--csv): one row per frame, the
// tracked_pose_t the online tracker would publish for it. Columns:
//   frame, source, status (LOST / TRACKING / INITIALISING), reason,
//   <error column> (reprojection_error: px for the hand, ViSP's projection
//   error in deg for the object), features, edge_features, klt_features,
//   tx, ty, tz (m), qw, qx, qy, qz, processing_us, then u<i>, v<i> (px) for
//   the first `markers` marker centres (empty unless TRACKING).
// The rotation is the unit quaternion (w, x, y, z) that pose_t carries, so a
// row is the published message without a conversion.
#include <ostream>
#include <string>

#include "vsgrasp/tracked_pose_t.hpp"

namespace vsgrasp::camera {

class TrackedPoseCsv {
 public:
  // Writes the header line.
  TrackedPoseCsv(std::ostream& os, std::string error_column, int markers = 0);
  void write(long frame, const std::string& source, const tracked_pose_t& m);

 private:
  std::ostream& os_;
  int markers_;
};

}  // namespace vsgrasp::camera
