#include "vsgrasp/camera/tracked_pose_csv.hpp"

#include <fmt/format.h>

namespace vsgrasp::camera {

namespace {

const char* status_name(int8_t s) {
  switch (s) {
    case tracked_pose_t::STATUS_TRACKING: return "TRACKING";
    case tracked_pose_t::STATUS_INITIALISING: return "INITIALISING";
    default: return "LOST";
  }
}

// A field without the separators of this simple CSV (no quoting).
std::string plain(std::string s) {
  for (char& c : s)
    if (c == ',' || c == '"') c = ';';
    else if (c == '\n' || c == '\r') c = ' ';
  return s;
}

}  // namespace

TrackedPoseCsv::TrackedPoseCsv(std::ostream& os, std::string error_column, int markers) : os_(os), markers_(markers) {
  os_ << "frame,source,status,reason," << error_column
      << ",features,edge_features,klt_features,tx,ty,tz,qw,qx,qy,qz,processing_us";
  for (int i = 0; i < markers_; ++i) os_ << ",u" << i << ",v" << i;
  os_ << "\n";
}

void TrackedPoseCsv::write(long frame, const std::string& source, const tracked_pose_t& m) {
  std::string row = fmt::format("{},{},{},{},{:.6g},{},{},{}", frame, plain(source), status_name(m.status),
                                plain(m.reason), m.reprojection_error, m.nfeatures, m.nfeatures_edge, m.nfeatures_klt);
  for (double v : m.pose.translation) row += fmt::format(",{:.9g}", v);
  for (double v : m.pose.quaternion) row += fmt::format(",{:.9g}", v);
  row += fmt::format(",{}", m.processing_us);
  const bool tracking = m.status == tracked_pose_t::STATUS_TRACKING;
  for (int i = 0; i < markers_; ++i) {
    if (tracking && i < m.nmarkers) {
      const auto& p = m.markers[static_cast<std::size_t>(i)];
      row += fmt::format(",{:.8g},{:.8g}", p.u, p.v);
    } else {
      row += ",,";
    }
  }
  os_ << row << "\n";
}

}  // namespace vsgrasp::camera
