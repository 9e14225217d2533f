#include "vsgrasp/object_tracker/keypoint_initialiser.hpp"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

namespace vsgrasp::object {

KeypointInitialiser::KeypointInitialiser(const InitialiserParams& params)
    : params_(params), kp_(std::make_unique<vpKeyPoint>(params.detector, params.extractor, params.matcher)) {
  kp_->setMaxFeatures(params_.max_features);
  kp_->setFilterMatchingType(vpKeyPoint::ratioDistanceThreshold);
  kp_->setMatchingRatioThreshold(0.85);
  kp_->setRansacIteration(params_.ransac_iterations);
  kp_->setRansacReprojectionError(params_.ransac_reprojection_px);
  kp_->setRansacMinInlierCount(params_.min_inliers);
  kp_->setUseRansacVVS(true);
  kp_->setUseRansacConsensusPercentage(false);
}

void KeypointInitialiser::load(const std::string& path) {
  if (!std::filesystem::is_regular_file(path))
    throw std::runtime_error(path + ": no keypoint learning data (made by the build, target vsgrasp_box_keypoints, or by vsgrasp-learn-box --out)");
  try {
    kp_->loadLearningData(path, true);
  } catch (const vpException& e) {
    throw std::runtime_error(path + ": cannot read keypoint learning data: " + e.getStringMessage());
  }
  std::vector<cv::KeyPoint> train;
  kp_->getTrainKeyPoints(train);
  reference_ = train.size();
  if (reference_ == 0) throw std::runtime_error(path + ": keypoint learning data is empty");
}

// Binary, without the training images: matching needs only the keypoints, their
// descriptors and 3D points (the images would only serve to draw the matches).
void KeypointInitialiser::save(const std::string& path) { kp_->saveLearningData(path, true, false); }

std::size_t KeypointInitialiser::learn(const vpImage<unsigned char>& I, const vpCameraParameters& cam,
                                       const vpHomogeneousMatrix& cMo, const std::vector<vpPolygon>& polygons,
                                       const std::vector<std::vector<vpPoint>>& faces) {
  std::vector<cv::KeyPoint> keypoints;
  double elapsed = 0;
  kp_->detect(I, keypoints, elapsed);
  std::vector<cv::Point3f> points;
  vpKeyPoint::compute3DForPointsInPolygons(cMo, cam, keypoints, polygons, faces, points);
  if (keypoints.empty()) return 0;
  kp_->buildReference(I, keypoints, points, reference_ > 0);
  std::vector<cv::KeyPoint> train;
  kp_->getTrainKeyPoints(train);
  reference_ = train.size();
  return keypoints.size();
}

namespace {
// A dim image (the box on its shadow side, a dark room) stretched to the full
// grey range between its 1st and 99th percentiles, so that keypoint
// detection thresholds see the contrast that is there.
vpImage<unsigned char> stretched(const vpImage<unsigned char>& I) {
  long hist[256] = {0};
  const unsigned n = I.getSize();
  for (unsigned i = 0; i < n; i += 7) ++hist[I.bitmap[i]];
  long total = 0;
  for (long h : hist) total += h;
  int lo = 0, hi = 255;
  for (long acc = 0; lo < 255 && (acc += hist[lo]) < total / 100; ++lo) {
  }
  for (long acc = 0; hi > 0 && (acc += hist[hi]) < total / 100; --hi) {
  }
  vpImage<unsigned char> out(I.getHeight(), I.getWidth());
  if (hi - lo < 8 || (lo <= 5 && hi >= 250)) {
    out = I;
    return out;
  }
  unsigned char lut[256];
  for (int v = 0; v < 256; ++v) lut[v] = static_cast<unsigned char>(std::clamp((v - lo) * 255 / (hi - lo), 0, 255));
  for (unsigned i = 0; i < n; ++i) out.bitmap[i] = lut[I.bitmap[i]];
  return out;
}
}  // namespace

std::optional<vpHomogeneousMatrix> KeypointInitialiser::detect(const vpImage<unsigned char>& I, const vpCameraParameters& cam) {
  inliers_ = 0;
  if (reference_ == 0) return std::nullopt;
  vpHomogeneousMatrix cMo;
  double error = 0, elapsed = 0;
  if (!kp_->matchPoint(stretched(I), cam, cMo, error, elapsed)) return std::nullopt;
  inliers_ = kp_->getRansacInliers().size();
  const double z = cMo[2][3], d = cMo.getTranslationVector().frobeniusNorm();
  if (inliers_ < static_cast<std::size_t>(params_.min_inliers) || !(z > 0) || d < params_.min_distance || d > params_.max_distance)
    return std::nullopt;
  return cMo;
}

}  // namespace vsgrasp::object
