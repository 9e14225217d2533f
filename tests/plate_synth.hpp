#pragma once
// Synthetic images of the hand's marker plate with known geometry: the plate
// texture (as the simulator draws it) warped by the homography of a pinhole
// camera, supersampled 4x for anti-aliased edges, on a grey background.
#include <opencv2/imgproc.hpp>
#include <visp3/core/vpHomogeneousMatrix.h>

#include "vsgrasp/files/hand_plate_layout.hpp"
#include "vsgrasp/sim_render/textures.hpp"

namespace vsgrasp::test {

struct SynthCamera {
  int width = 640, height = 480;
  double fx = 617.42, fy = 615.75, cx = 323.59, cy = 248.27;
};

inline cv::Mat render_plate(const HandPlateLayout& L, const vpHomogeneousMatrix& cMm, const SynthCamera& cam,
                            const std::string& kind = "roundel", int background = 110) {
  static cv::Mat tex_r, tex_q;
  cv::Mat& tex = kind == "qr" ? tex_q : tex_r;
  if (tex.empty()) {
    cv::Mat bgr = sim::make_plate_texture(L, kind, 16000);
    cv::cvtColor(bgr, tex, cv::COLOR_BGR2GRAY);
  }
  const int ss = 4;
  // texture pixel -> plate metres (pixel centres), see make_plate_texture
  cv::Matx33d T(L.size_x / tex.cols, 0, -L.size_x / 2 + 0.5 * L.size_x / tex.cols, 0, -L.size_y / tex.rows,
                L.size_y / 2 - 0.5 * L.size_y / tex.rows, 0, 0, 1);
  cv::Matx33d Rt(cMm[0][0], cMm[0][1], cMm[0][3], cMm[1][0], cMm[1][1], cMm[1][3], cMm[2][0], cMm[2][1], cMm[2][3]);
  // Supersampled pixel centres: u_ss = ss * u + (ss - 1) / 2.
  cv::Matx33d K(ss * cam.fx, 0, ss * cam.cx + (ss - 1) / 2.0, 0, ss * cam.fy, ss * cam.cy + (ss - 1) / 2.0, 0, 0, 1);
  cv::Mat big(cam.height * ss, cam.width * ss, CV_8UC1, cv::Scalar(background));
  cv::Mat H(K * Rt * T);
  cv::warpPerspective(tex, big, H, big.size(), cv::INTER_LINEAR, cv::BORDER_TRANSPARENT);
  cv::Mat out;
  cv::resize(big, out, cv::Size(cam.width, cam.height), 0, 0, cv::INTER_AREA);
  return out;
}

// cMm for the plate facing the camera at distance z, tilted by `tilt` about
// the plate's x axis and turned by `roll` about its normal.
inline vpHomogeneousMatrix plate_facing(double x, double y, double z, double tilt, double roll) {
  // Plate z towards the camera: Rx(pi) turns it round, then the tilt and roll.
  vpHomogeneousMatrix M(vpTranslationVector(x, y, z), vpRotationMatrix(vpRxyzVector(M_PI + tilt, 0, roll)));
  return M;
}

}  // namespace vsgrasp::test
