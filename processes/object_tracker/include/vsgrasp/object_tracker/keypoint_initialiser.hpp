#pragma once
// Automatic (re)initialisation of the object tracker without clicks:
// keypoints of the textured box learned from reference views of known pose
// (each keypoint gets its 3D point on the CAD model's faces), matched in the
// current image, and the pose by RANSAC with ViSP's vpKeyPoint / vpPose.
#include <memory>
#include <optional>
#include <string>
#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpImage.h>
#include <visp3/vision/vpKeyPoint.h>

namespace vsgrasp::object {

struct InitialiserParams {
  // SIFT: the box is small in the image (40 to 120 px wide) and ORB finds too
  // few repeatable points on it at that scale.
  std::string detector = "SIFT", extractor = "SIFT", matcher = "BruteForce";
  int max_features = 4000;
  int min_inliers = 20;
  double ransac_reprojection_px = 4.0;
  int ransac_iterations = 500;
  double min_distance = 0.1, max_distance = 3.0;  // m, plausible camera-to-object range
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
  std::size_t last_inliers() const { return inliers_; }

 private:
  InitialiserParams params_;
  std::unique_ptr<vpKeyPoint> kp_;
  std::size_t reference_ = 0, inliers_ = 0;
};

}  // namespace vsgrasp::object
