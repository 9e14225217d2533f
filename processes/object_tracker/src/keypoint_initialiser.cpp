#include "vsgrasp/object_tracker/keypoint_initialiser.hpp"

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
  if (!std::filesystem::is_regular_file(path)) throw std::runtime_error(path + ": no keypoint learning data (run vsgrasp-learn-box)");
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

void KeypointInitialiser::save(const std::string& path) { kp_->saveLearningData(path, true, true); }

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

std::optional<vpHomogeneousMatrix> KeypointInitialiser::detect(const vpImage<unsigned char>& I, const vpCameraParameters& cam) {
  inliers_ = 0;
  if (reference_ == 0) return std::nullopt;
  vpHomogeneousMatrix cMo;
  double error = 0, elapsed = 0;
  if (!kp_->matchPoint(I, cam, cMo, error, elapsed)) return std::nullopt;
  inliers_ = kp_->getRansacInliers().size();
  const double z = cMo[2][3], d = cMo.getTranslationVector().frobeniusNorm();
  if (inliers_ < static_cast<std::size_t>(params_.min_inliers) || !(z > 0) || d < params_.min_distance || d > params_.max_distance)
    return std::nullopt;
  return cMo;
}

}  // namespace vsgrasp::object
