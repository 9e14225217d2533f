#include "vsgrasp/object_tracker/keypoint_initialiser.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/flann.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <visp3/core/vpImageConvert.h>

namespace vsgrasp::object {

KeypointInitialiser::KeypointInitialiser(const InitialiserParams& params)
    : params_(params), kp_(std::make_unique<vpKeyPoint>(params.detector, params.extractor, params.matcher)) {
  if (!(params_.match_ratio > 0 && params_.match_ratio <= 1)) throw std::invalid_argument("match_ratio must be in (0, 1]");
  if (params_.windows < 0 || params_.window_px < 32 || !(params_.window_upscale >= 1))
    throw std::invalid_argument("windows >= 0, window_px >= 32 and window_upscale >= 1 needed");
  if (params_.min_inliers < 6 || params_.min_inliers_window < 6) throw std::invalid_argument("at least 6 inliers needed for a pose");
  if (params_.far_min_inliers != 0 && params_.far_min_inliers < 6)
    throw std::invalid_argument("far_min_inliers: 0 (no far fix) or at least 6");
  kp_->setMaxFeatures(params_.max_features);
}

void KeypointInitialiser::cache_reference() {
  std::vector<cv::KeyPoint> train;
  kp_->getTrainKeyPoints(train);
  reference_ = train.size();
  train_descriptors_ = kp_->getTrainDescriptors();
  kp_->getTrainPoints(train_points_);
  if (params_.flann)
    matcher_ = cv::makePtr<cv::FlannBasedMatcher>(cv::makePtr<cv::flann::KDTreeIndexParams>(4),
                                                  cv::makePtr<cv::flann::SearchParams>(64));
  else
    matcher_ = cv::BFMatcher::create(cv::NORM_L2);
  if (!train_descriptors_.empty()) {
    matcher_->add(std::vector<cv::Mat>{train_descriptors_});
    matcher_->train();
  }
  if (train_points_.empty()) return;
  model_min_ = model_max_ = train_points_[0];
  for (const cv::Point3f& p : train_points_) {
    model_min_ = cv::Point3f(std::min(model_min_.x, p.x), std::min(model_min_.y, p.y), std::min(model_min_.z, p.z));
    model_max_ = cv::Point3f(std::max(model_max_.x, p.x), std::max(model_max_.y, p.y), std::max(model_max_.z, p.z));
  }
  // The texture search's window: the model's upright silhouette.
  params_.texture.object_width = std::max(model_max_.x - model_min_.x, model_max_.y - model_min_.y);
  params_.texture.object_height = model_max_.z - model_min_.z;
}

void KeypointInitialiser::load(const std::string& path) {
  if (!std::filesystem::is_regular_file(path))
    throw std::runtime_error(path + ": no keypoint learning data (made by the build, target vsgrasp_box_keypoints, or by vsgrasp-learn-box --out)");
  try {
    kp_->loadLearningData(path, true);
  } catch (const vpException& e) {
    throw std::runtime_error(path + ": cannot read keypoint learning data: " + e.getStringMessage());
  }
  cache_reference();
  if (reference_ == 0) throw std::runtime_error(path + ": keypoint learning data is empty");
  if (train_points_.size() != reference_ || train_descriptors_.rows != static_cast<int>(reference_))
    throw std::runtime_error(path + ": keypoint learning data is inconsistent (keypoints, descriptors and 3D points differ in number)");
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
  cache_reference();
  return keypoints.size();
}

namespace {
// A dim image (the box on its shadow side, a dark room) stretched to the full
// grey range between its 1st and 99th percentiles, so that keypoint
// detection thresholds see the contrast that is there.
cv::Mat stretched(const cv::Mat& I) {
  long hist[256] = {0};
  const unsigned char* px = I.ptr<unsigned char>(0);
  const std::size_t n = I.total();
  for (std::size_t i = 0; i < n; i += 7) ++hist[px[i]];
  long total = 0;
  for (long h : hist) total += h;
  int lo = 0, hi = 255;
  for (long acc = 0; lo < 255 && (acc += hist[lo]) < total / 100; ++lo) {
  }
  for (long acc = 0; hi > 0 && (acc += hist[hi]) < total / 100; --hi) {
  }
  if (hi - lo < 8 || (lo <= 5 && hi >= 250)) return I;
  cv::Mat lut(1, 256, CV_8U);
  for (int v = 0; v < 256; ++v) lut.at<unsigned char>(v) = static_cast<unsigned char>(std::clamp((v - lo) * 255 / (hi - lo), 0, 255));
  cv::Mat out;
  cv::LUT(I, lut, out);
  return out;
}
}  // namespace

void KeypointInitialiser::features(const cv::Mat& img, std::vector<cv::KeyPoint>& kps, cv::Mat& desc) {
  kps.clear();
  desc.release();
  double elapsed = 0;
  kp_->detect(img, kps, elapsed);
  if (kps.empty()) return;
  kp_->extract(img, kps, desc, elapsed);
}

std::vector<cv::DMatch> KeypointInitialiser::match(const cv::Mat& desc) const {
  std::vector<cv::DMatch> good;
  if (desc.empty() || train_descriptors_.empty() || !matcher_) return good;
  std::vector<std::vector<cv::DMatch>> knn;
  matcher_->knnMatch(desc, knn, 2);
  for (const auto& m : knn)
    if (m.size() == 2 && m[0].distance < params_.match_ratio * m[1].distance) good.push_back(m[0]);
  return good;
}

std::optional<KeypointInitialiser::Candidate> KeypointInitialiser::solve(const std::vector<cv::KeyPoint>& kps,
                                                                         const std::vector<cv::DMatch>& matches,
                                                                         const cv::Mat& K, double reprojection_px,
                                                                         int min_inliers) {
  if (static_cast<int>(matches.size()) < min_inliers) return std::nullopt;
  std::vector<cv::Point3f> obj;
  std::vector<cv::Point2f> img;
  for (const cv::DMatch& m : matches) {
    obj.push_back(train_points_[static_cast<std::size_t>(m.trainIdx)]);
    img.push_back(kps[static_cast<std::size_t>(m.queryIdx)].pt);
  }
  cv::Mat rvec, tvec;
  std::vector<int> inl;
  if (!cv::solvePnPRansac(obj, img, K, cv::noArray(), rvec, tvec, false, params_.ransac_iterations,
                          static_cast<float>(reprojection_px), 0.999, inl, cv::SOLVEPNP_EPNP))
    return std::nullopt;
  if (static_cast<int>(inl.size()) < min_inliers) return std::nullopt;
  std::vector<cv::Point3f> obj_in;
  std::vector<cv::Point2f> img_in;
  for (int i : inl) {
    obj_in.push_back(obj[static_cast<std::size_t>(i)]);
    img_in.push_back(img[static_cast<std::size_t>(i)]);
  }
  cv::solvePnPRefineLM(obj_in, img_in, K, cv::noArray(), rvec, tvec);
  // The inliers again, of the refined pose.
  std::vector<cv::Point2f> proj;
  cv::projectPoints(obj, rvec, tvec, K, cv::noArray(), proj);
  Candidate c;
  c.matches = static_cast<int>(matches.size());
  for (std::size_t i = 0; i < proj.size(); ++i)
    if (cv::norm(proj[i] - img[i]) <= reprojection_px) c.inliers.push_back(img[i]);
  if (static_cast<int>(c.inliers.size()) < min_inliers) return std::nullopt;
  cv::Mat R;
  cv::Rodrigues(rvec, R);
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 3; ++k) c.cMo[static_cast<unsigned>(r)][static_cast<unsigned>(k)] = R.at<double>(r, k);
    c.cMo[static_cast<unsigned>(r)][3] = tvec.at<double>(r);
  }
  return c;
}

std::string KeypointInitialiser::implausible(const vpHomogeneousMatrix& cMo, const vpCameraParameters& cam,
                                             const std::vector<cv::Point2f>& inliers) const {
  const double z = cMo[2][3], d = cMo.getTranslationVector().frobeniusNorm();
  if (!std::isfinite(d) || !(z > 0)) return "not in front of the camera";
  if (d < params_.min_distance || d > params_.max_distance) return "out of range (" + std::to_string(d) + " m)";
  if (params_.max_tilt_deg > 0) {
    // The box's long axis (z) in the camera: Pepper's camera does not roll, so
    // a standing box's axis stays in the camera's y-z plane, pointing up (-y).
    const double ax = cMo[0][2], ay = cMo[1][2];
    if (std::abs(ax) > std::sin(params_.max_tilt_deg * M_PI / 180) || !(ay < 0)) return "not standing";
  }
  // The projected model's extent against the inliers'.
  double u0 = 1e9, u1 = -1e9, v0 = 1e9, v1 = -1e9;
  for (int i = 0; i < 8; ++i) {
    const vpColVector p{i & 1 ? model_max_.x : model_min_.x, i & 2 ? model_max_.y : model_min_.y,
                        i & 4 ? model_max_.z : model_min_.z, 1.0};
    const vpColVector c = cMo * p;
    if (!(c[2] > 0)) return "model behind the camera";
    const double u = cam.get_u0() + cam.get_px() * c[0] / c[2], v = cam.get_v0() + cam.get_py() * c[1] / c[2];
    u0 = std::min(u0, u), u1 = std::max(u1, u), v0 = std::min(v0, v), v1 = std::max(v1, v);
  }
  float iu0 = 1e9f, iu1 = -1e9f, iv0 = 1e9f, iv1 = -1e9f;
  for (const cv::Point2f& p : inliers) {
    iu0 = std::min(iu0, p.x), iu1 = std::max(iu1, p.x), iv0 = std::min(iv0, p.y), iv1 = std::max(iv1, p.y);
  }
  const double extent = std::max((iu1 - iu0) / std::max(1.0, u1 - u0), (iv1 - iv0) / std::max(1.0, v1 - v0));
  if (inliers.empty() || extent < params_.min_inlier_extent) return "inliers gathered in one spot";
  return "";
}

std::string KeypointInitialiser::far_range_refused(double d, const char* source) {
  std::string why;
  char buf[96];
  if (d > params_.far_max_distance) {
    std::snprintf(buf, sizeof buf, "%s at %.2f m, beyond %.2f m", source, d, params_.far_max_distance);
    ++far_counts_.refused_far;
    why = buf;
  } else if (d < params_.far_min_distance) {
    std::snprintf(buf, sizeof buf, "%s at %.2f m, within %.2f m", source, d, params_.far_min_distance);
    ++far_counts_.refused_near;
    why = buf;
  }
  if (!why.empty()) report_.far_refused = why;
  return why;
}

void KeypointInitialiser::far_pass(const cv::Mat& J, const cv::Mat& K, const vpCameraParameters& cam) {
  cv::Mat up;
  cv::resize(J, up, cv::Size(), params_.far_upscale, params_.far_upscale, cv::INTER_LINEAR);
  std::vector<cv::KeyPoint> kps;
  cv::Mat desc;
  features(up, kps, desc);
  const float s = static_cast<float>(1.0 / params_.far_upscale);
  for (cv::KeyPoint& k : kps) {
    k.pt *= s;
    k.size *= s;
  }
  const std::optional<Candidate> f = solve(kps, match(desc), K, params_.far_reprojection_px, params_.far_min_inliers);
  if (!f || !implausible(f->cMo, cam, f->inliers).empty() ||
      !far_range_refused(f->cMo.getTranslationVector().frobeniusNorm(), "keypoints").empty())
    return;
  report_.far = f->cMo;
  report_.far_inliers = static_cast<int>(f->inliers.size());
  report_.far_source = "keypoints";
}

namespace {
// The far fix of a texture candidate: the ray through its centre, at the range
// its height gives (the box's height over the window's, in focal lengths),
// the box upright (its z axis up the image: Pepper's camera does not roll).
vpHomogeneousMatrix texture_fix(const FarTextureCandidate& k, const vpCameraParameters& cam, double object_height) {
  const double z = cam.get_py() * object_height / std::max(1.0, k.box.height);
  vpHomogeneousMatrix cMo;
  const double R[3][3] = {{1, 0, 0}, {0, 0, -1}, {0, 1, 0}};  // columns: x_o = x_c, y_o = z_c, z_o = -y_c
  for (unsigned r = 0; r < 3; ++r)
    for (unsigned c = 0; c < 3; ++c) cMo[r][c] = R[r][c];
  cMo[0][3] = z * (k.centre.x - cam.get_u0()) / cam.get_px();
  cMo[1][3] = z * (k.centre.y - cam.get_v0()) / cam.get_py();
  cMo[2][3] = z;
  return cMo;
}
}  // namespace

std::optional<vpHomogeneousMatrix> KeypointInitialiser::detect(const vpImage<unsigned char>& I, const vpCameraParameters& cam) {
  report_ = DetectReport{};
  if (reference_ == 0) return std::nullopt;
  cv::Mat gray;
  vpImageConvert::convert(I, gray);
  const cv::Mat J = stretched(gray);
  const cv::Mat K = (cv::Mat_<double>(3, 3) << cam.get_px(), 0, cam.get_u0(), 0, cam.get_py(), cam.get_v0(), 0, 0, 1);
  auto accept = [&](const std::optional<Candidate>& c, int pass) -> bool {
    if (!c) return false;
    const std::string why = implausible(c->cMo, cam, c->inliers);
    if (!why.empty()) {
      report_.rejected = why;
      return false;
    }
    report_.pass = pass;
    report_.matches = c->matches;
    report_.inliers = static_cast<int>(c->inliers.size());
    return true;
  };

  // Pass 1: the whole image.
  std::vector<cv::KeyPoint> kps;
  cv::Mat desc;
  features(J, kps, desc);
  const std::vector<cv::DMatch> matches = match(desc);
  report_.matches = static_cast<int>(matches.size());
  std::optional<Candidate> best = solve(kps, matches, K, params_.ransac_reprojection_px, params_.min_inliers);
  if (accept(best, 1)) return best->cMo;
  if (params_.windows == 0) return std::nullopt;

  // The windows to search: the texture search's candidates first (the box
  // from afar, where pass 1 has too few matches to vote), then those where
  // pass 1's matches crowd.
  struct Search {
    cv::Rect r;
    double upscale;
  };
  std::vector<Search> searches;
  const cv::Rect image(0, 0, J.cols, J.rows);
  if (params_.far_texture) {
    report_.texture = find_far_texture(gray, params_.texture, params_.texture_windows);
    for (const FarTextureCandidate& k : report_.texture) {
      const int side = std::max(params_.window_px, static_cast<int>(std::lround(1.6 * k.box.height)));
      const cv::Rect r = cv::Rect(static_cast<int>(std::lround(k.centre.x)) - side / 2, static_cast<int>(std::lround(k.centre.y)) - side / 2,
                                  side, side) & image;
      searches.push_back({r, std::clamp(static_cast<double>(params_.texture_window_max_px) / side, 1.0, params_.window_upscale)});
    }
  }

  // Pass 2: the windows where pass 1's matches crowd, on a grid of half a
  // window; a window's votes are those of its 2 x 2 cells.
  const int cell = params_.window_px / 2;
  // (no votes without matches: then the loop below chooses nothing)
  const int gw = (J.cols + cell - 1) / cell, gh = (J.rows + cell - 1) / cell;
  cv::Mat votes = cv::Mat::zeros(gh, gw, CV_32S);
  for (const cv::DMatch& m : matches) {
    const cv::Point2f& p = kps[static_cast<std::size_t>(m.queryIdx)].pt;
    ++votes.at<int>(std::clamp(static_cast<int>(p.y) / cell, 0, gh - 1), std::clamp(static_cast<int>(p.x) / cell, 0, gw - 1));
  }
  struct Window {
    int score, gx, gy;
  };
  std::vector<Window> ws;
  for (int y = 0; y + 1 < std::max(gh, 2); ++y)
    for (int x = 0; x + 1 < std::max(gw, 2); ++x) {
      int s = 0;
      for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx)
          if (y + dy < gh && x + dx < gw) s += votes.at<int>(y + dy, x + dx);
      if (s >= params_.min_window_votes) ws.push_back({s, x, y});
    }
  std::sort(ws.begin(), ws.end(), [](const Window& a, const Window& b) { return a.score > b.score; });
  std::vector<Window> chosen;
  for (const Window& w : ws) {
    if (static_cast<int>(chosen.size()) >= params_.windows) break;
    bool overlaps = false;
    for (const Window& c : chosen) overlaps = overlaps || (std::abs(c.gx - w.gx) < 2 && std::abs(c.gy - w.gy) < 2);
    if (!overlaps) chosen.push_back(w);
  }
  for (const Window& w : chosen) {
    // The window, widened by a quarter on each side so that a box on a cell
    // border is whole in it; skipped if a texture window holds its centre.
    const int margin = params_.window_px / 4;
    const cv::Rect r = cv::Rect(w.gx * cell - margin, w.gy * cell - margin, params_.window_px + 2 * margin,
                                params_.window_px + 2 * margin) & image;
    bool covered = false;
    for (const Search& t : searches) covered = covered || t.r.contains((r.tl() + r.br()) / 2);
    if (!covered) searches.push_back({r, params_.window_upscale});
  }
  best.reset();
  for (const Search& w : searches) {
    const cv::Rect& r = w.r;
    if (r.width < 16 || r.height < 16) continue;
    ++report_.windows_searched;
    cv::Mat up;
    cv::resize(J(r), up, cv::Size(), w.upscale, w.upscale, cv::INTER_CUBIC);
    std::vector<cv::KeyPoint> wk;
    cv::Mat wd;
    features(up, wk, wd);
    const float s = static_cast<float>(1.0 / w.upscale);
    for (cv::KeyPoint& k : wk) {
      k.pt = cv::Point2f(k.pt.x * s + static_cast<float>(r.x), k.pt.y * s + static_cast<float>(r.y));
      k.size *= s;
    }
    const std::vector<cv::DMatch> wm = match(wd);
    std::optional<Candidate> c = solve(wk, wm, K, params_.window_reprojection_px, params_.min_inliers_window);
    if (!c && params_.far_min_inliers > 0 && !best) {
      // Too few inliers for a pose: the far fix, if they fit the box.
      std::optional<Candidate> f = solve(wk, wm, K, params_.far_reprojection_px, params_.far_min_inliers);
      if (f && static_cast<int>(f->inliers.size()) > report_.far_inliers && implausible(f->cMo, cam, f->inliers).empty() &&
          far_range_refused(f->cMo.getTranslationVector().frobeniusNorm(), "keypoints").empty()) {
        report_.far = f->cMo;
        report_.far_inliers = static_cast<int>(f->inliers.size());
        report_.far_source = "keypoints";
      }
    }
    if (!c || (best && c->inliers.size() <= best->inliers.size())) continue;
    if (accept(c, 2)) best = c;
  }
  // The texture fix: the best candidate whose range is one the head's view of
  // the table can give (a small window far off is a patch of floor or wall).
  if (!best && !report_.far)
    for (const FarTextureCandidate& k : report_.texture) {
      const vpHomogeneousMatrix f = texture_fix(k, cam, params_.texture.object_height);
      if (!far_range_refused(f.getTranslationVector().frobeniusNorm(), "texture").empty()) continue;
      report_.far = f;
      report_.far_source = "texture";
      break;
    }
  if (!best && !report_.far && report_.texture.empty() && params_.far_min_inliers > 0 && params_.far_upscale > 1)
    far_pass(J, K, cam);
  if (!best) {
    if (report_.far) ++(report_.far_source == "texture" ? far_counts_.texture : far_counts_.keypoints);
    return std::nullopt;
  }
  report_.far.reset();
  report_.far_inliers = 0;
  report_.far_source.clear();
  report_.far_refused.clear();
  report_.pass = 2;
  report_.matches = best->matches;
  report_.inliers = static_cast<int>(best->inliers.size());
  return best->cMo;
}

}  // namespace vsgrasp::object
