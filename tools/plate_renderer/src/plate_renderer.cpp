#include "vsgrasp/plate_renderer/plate_renderer.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "vsgrasp/vision/camera_model.hpp"
#include "vsgrasp/vision/ellipse_of_points.hpp"

namespace vsgrasp::bench {

namespace {
// The hand around the plate: fingers along +x, the wrist along -x (m).
constexpr double kHandFingers = 0.022, kHandWrist = 0.012, kHandSides = 0.008;

double uniform(std::mt19937_64& rng, double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); }
}  // namespace

bool PlateTruth::all_visible() const {
  for (std::size_t i = 0; i < centres.size(); ++i)
    if (!roundel_in_view[i] || roundel_occluded[i]) return false;
  return !centres.empty();
}

PlateRenderer::PlateRenderer(const HandPlateLayout& layout, const camera_info_t& camera, int supersample)
    : layout_(layout), camera_(camera), ss_(std::max(1, supersample)) {
  to_cv(camera_, K_, D_);
  half_x_ = layout_.size_x / 2 + std::max(kHandFingers, kHandWrist);
  half_y_ = layout_.size_y / 2 + kHandSides;
  const int cols = static_cast<int>(std::ceil(2 * half_x_ * ppm_)), rows = static_cast<int>(std::ceil(2 * half_y_ * ppm_));
  // Drawn in 8 bits with anti-aliased edges (OpenCV's LINE_AA), 16 sub-pixel
  // steps for the centres and radii.
  const int shift = 4;
  const double one = 1 << shift;
  auto tex_point = [&](double x, double y) {
    return cv::Point(static_cast<int>(std::lround(((x + half_x_) * ppm_ - 0.5) * one)),
                     static_cast<int>(std::lround(((half_y_ - y) * ppm_ - 0.5) * one)));
  };
  cv::Mat grey(rows, cols, CV_8UC1, cv::Scalar(255)), plate(rows, cols, CV_8UC1, cv::Scalar(0)),
      hand(rows, cols, CV_8UC1, cv::Scalar(0));
  for (std::size_t i = 0; i < layout_.centres.size(); ++i) {
    const cv::Point c = tex_point(layout_.centres[i].x(), layout_.centres[i].y());
    cv::circle(grey, c, static_cast<int>(std::lround(layout_.outer_diameter / 2 * ppm_ * one)), cv::Scalar(0), cv::FILLED,
               cv::LINE_AA, shift);
    cv::circle(grey, c, static_cast<int>(std::lround(layout_.inner_diameter / 2 * ppm_ * one)), cv::Scalar(255), cv::FILLED,
               cv::LINE_AA, shift);
  }
  const std::vector<cv::Point> plate_poly = {tex_point(-layout_.size_x / 2, layout_.size_y / 2), tex_point(layout_.size_x / 2, layout_.size_y / 2),
                                             tex_point(layout_.size_x / 2, -layout_.size_y / 2), tex_point(-layout_.size_x / 2, -layout_.size_y / 2)};
  cv::fillConvexPoly(plate, plate_poly, cv::Scalar(255), cv::LINE_AA, shift);
  // The hand: a rounded rectangle around the plate.
  const double r = 0.007, x0 = -layout_.size_x / 2 - kHandWrist, x1 = layout_.size_x / 2 + kHandFingers,
               y0 = -layout_.size_y / 2 - kHandSides, y1 = layout_.size_y / 2 + kHandSides;
  const std::vector<cv::Point> h1 = {tex_point(x0 + r, y1), tex_point(x1 - r, y1), tex_point(x1 - r, y0), tex_point(x0 + r, y0)};
  const std::vector<cv::Point> h2 = {tex_point(x0, y1 - r), tex_point(x1, y1 - r), tex_point(x1, y0 + r), tex_point(x0, y0 + r)};
  cv::fillConvexPoly(hand, h1, cv::Scalar(255), cv::LINE_AA, shift);
  cv::fillConvexPoly(hand, h2, cv::Scalar(255), cv::LINE_AA, shift);
  for (double cx : {x0 + r, x1 - r})
    for (double cy : {y0 + r, y1 - r})
      cv::circle(hand, tex_point(cx, cy), static_cast<int>(std::lround(r * ppm_ * one)), cv::Scalar(255), cv::FILLED, cv::LINE_AA, shift);
  std::vector<cv::Mat> ch(3);
  grey.convertTo(ch[0], CV_32F, 1.0 / 255);
  plate.convertTo(ch[1], CV_32F, 1.0 / 255);
  hand.convertTo(ch[2], CV_32F, 1.0 / 255);
  cv::merge(ch, texture_);

  // The ray of every sub-pixel centre: the plumb-bob model inverted by
  // iteration to machine precision.
  const int W = camera_.width * ss_, H = camera_.height * ss_;
  std::vector<cv::Point2d> px;
  px.reserve(static_cast<std::size_t>(W) * H);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) px.emplace_back((x + 0.5) / ss_ - 0.5, (y + 0.5) / ss_ - 0.5);
  std::vector<cv::Point2d> nrm;
  cv::undistortPoints(px, nrm, K_, D_, cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 60, 1e-10));
  rays_.create(H, W, CV_32FC2);
  for (int y = 0; y < H; ++y) {
    auto* row = rays_.ptr<cv::Vec2f>(y);
    for (int x = 0; x < W; ++x) {
      const auto& n = nrm[static_cast<std::size_t>(y) * W + x];
      row[x] = cv::Vec2f(static_cast<float>(n.x), static_cast<float>(n.y));
    }
  }
}

cv::Point2d PlateRenderer::undistort(const cv::Point2d& pixel) const {
  std::vector<cv::Point2d> in = {pixel}, out;
  cv::undistortPoints(in, out, K_, D_, cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 60, 1e-12));
  return out[0];
}

std::vector<cv::Point2d> PlateRenderer::project(const std::vector<Eigen::Vector3d>& pts, const vpHomogeneousMatrix& M) const {
  std::vector<cv::Point3d> obj;
  for (const auto& p : pts) {
    const double X = M[0][0] * p.x() + M[0][1] * p.y() + M[0][2] * p.z() + M[0][3];
    const double Y = M[1][0] * p.x() + M[1][1] * p.y() + M[1][2] * p.z() + M[1][3];
    const double Z = M[2][0] * p.x() + M[2][1] * p.y() + M[2][2] * p.z() + M[2][3];
    obj.emplace_back(X, Y, Z);
  }
  std::vector<cv::Point2d> img;
  cv::projectPoints(obj, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K_, D_, img);
  return img;
}

std::vector<PlateRenderer::Ellipse> PlateRenderer::roundel_ellipses(const vpHomogeneousMatrix& cMm) const {
  std::vector<Ellipse> out;
  const int n = 32;
  for (std::size_t i = 0; i < layout_.centres.size(); ++i) {
    std::vector<Eigen::Vector3d> rim;
    for (int k = 0; k < n; ++k)
      rim.push_back(layout_.centre3(i) + 0.5 * layout_.outer_diameter * Eigen::Vector3d(std::cos(2 * M_PI * k / n), std::sin(2 * M_PI * k / n), 0));
    const EllipseAxes axes = ellipse_of_rim_points(project(rim, cMm));
    out.push_back({axes.semi_major, axes.semi_minor});
  }
  return out;
}

cv::Mat PlateRenderer::render(const vpHomogeneousMatrix& cMm, const PlateAppearance& a, PlateTruth* truth) const {
  const int W = camera_.width, H = camera_.height;
  std::mt19937_64 rng(a.seed * 0x9E3779B97F4A7C15ull + 17);
  // Background with a gradient, then clutter.
  cv::Mat bg8(H, W, CV_8UC1);
  {
    const double gx = std::cos(a.gradient_angle), gy = std::sin(a.gradient_angle);
    for (int y = 0; y < H; ++y) {
      auto* row = bg8.ptr<uint8_t>(y);
      for (int x = 0; x < W; ++x) {
        const double t = ((x - W / 2.0) * gx + (y - H / 2.0) * gy) / W;
        row[x] = cv::saturate_cast<uint8_t>(a.background + a.background_gradient * t);
      }
    }
  }
  for (int k = 0; k < a.clutter; ++k) {
    const cv::Point2d c(uniform(rng, 0, W), uniform(rng, 0, H));
    const int type = static_cast<int>(uniform(rng, 0, 3));
    const double ang = uniform(rng, 0, 180);
    const int sh = 3;
    const double one = 1 << sh;
    const cv::Point cp(static_cast<int>(c.x * one), static_cast<int>(c.y * one));
    if (type == 0) {  // a blob, dark or light
      const cv::Size ax(static_cast<int>(uniform(rng, 2, 30) * one), static_cast<int>(uniform(rng, 2, 30) * one));
      cv::ellipse(bg8, cp, ax, ang, 0, 360, cv::Scalar(uniform(rng, 0, 1) < 0.5 ? uniform(rng, 0, 60) : uniform(rng, 180, 255)),
                  cv::FILLED, cv::LINE_AA, sh);
    } else if (type == 1) {  // a roundel-like ring: dark ring, light disc
      const double R = uniform(rng, 3, 18), asp = uniform(rng, 0.35, 1.0), rho = uniform(rng, 0.3, 0.6);
      cv::ellipse(bg8, cp, cv::Size(static_cast<int>(R * one), static_cast<int>(R * asp * one)), ang, 0, 360,
                  cv::Scalar(uniform(rng, 0, 60)), cv::FILLED, cv::LINE_AA, sh);
      cv::ellipse(bg8, cp, cv::Size(static_cast<int>(R * rho * one), static_cast<int>(R * rho * asp * one)), ang, 0, 360,
                  cv::Scalar(uniform(rng, 170, 255)), cv::FILLED, cv::LINE_AA, sh);
    } else {  // a line (a cable, an edge)
      const double len = uniform(rng, 20, 300), th = uniform(rng, 0, M_PI);
      const cv::Point2d d(std::cos(th) * len / 2, std::sin(th) * len / 2);
      cv::line(bg8, cv::Point(static_cast<int>((c.x - d.x) * one), static_cast<int>((c.y - d.y) * one)),
               cv::Point(static_cast<int>((c.x + d.x) * one), static_cast<int>((c.y + d.y) * one)),
               cv::Scalar(uniform(rng, 0, 1) < 0.6 ? uniform(rng, 0, 70) : uniform(rng, 180, 255)), static_cast<int>(uniform(rng, 1, 7)),
               cv::LINE_AA, sh);
    }
  }
  cv::Mat img;
  bg8.convertTo(img, CV_32F);

  // The plate: the bounding box of the hand's outline, supersampled.
  std::vector<Eigen::Vector3d> outline;
  for (int k = 0; k <= 20; ++k) {
    const double s = -1 + 0.1 * k;
    outline.emplace_back(s * half_x_, half_y_, 0);
    outline.emplace_back(s * half_x_, -half_y_, 0);
    outline.emplace_back(half_x_, s * half_y_, 0);
    outline.emplace_back(-half_x_, s * half_y_, 0);
  }
  const auto ol = project(outline, cMm);
  double u0 = 1e9, u1 = -1e9, v0 = 1e9, v1 = -1e9;
  for (const auto& p : ol) {
    u0 = std::min(u0, p.x), u1 = std::max(u1, p.x), v0 = std::min(v0, p.y), v1 = std::max(v1, p.y);
  }
  const cv::Rect roi = cv::Rect(static_cast<int>(std::floor(u0)) - 3, static_cast<int>(std::floor(v0)) - 3,
                                static_cast<int>(std::ceil(u1 - u0)) + 7, static_cast<int>(std::ceil(v1 - v0)) + 7) &
                       cv::Rect(0, 0, W, H);
  if (roi.area() > 0) {
    // Plane point (x, y, 1) -> ray: H = [r1 r2 t]; ray -> plane: H^-1.
    Eigen::Matrix3d Hm;
    for (int i = 0; i < 3; ++i) {
      Hm(i, 0) = cMm[static_cast<unsigned>(i)][0];
      Hm(i, 1) = cMm[static_cast<unsigned>(i)][1];
      Hm(i, 2) = cMm[static_cast<unsigned>(i)][3];
    }
    const Eigen::Matrix3d Hi = Hm.inverse();
    const int sw = roi.width * ss_, sh = roi.height * ss_;
    cv::Mat mx(sh, sw, CV_32F), my(sh, sw, CV_32F);
    for (int y = 0; y < sh; ++y) {
      const auto* ray = rays_.ptr<cv::Vec2f>(roi.y * ss_ + y) + roi.x * ss_;
      auto* px = mx.ptr<float>(y);
      auto* py = my.ptr<float>(y);
      for (int x = 0; x < sw; ++x) {
        const double rx = ray[x][0], ry = ray[x][1];
        const double X = Hi(0, 0) * rx + Hi(0, 1) * ry + Hi(0, 2), Y = Hi(1, 0) * rx + Hi(1, 1) * ry + Hi(1, 2),
                     Z = Hi(2, 0) * rx + Hi(2, 1) * ry + Hi(2, 2);
        if (!(Z > 0)) {  // the ray meets the plane behind the camera
          px[x] = py[x] = -100;
          continue;
        }
        px[x] = static_cast<float>((X / Z + half_x_) * ppm_ - 0.5);
        py[x] = static_cast<float>((half_y_ - Y / Z) * ppm_ - 0.5);
      }
    }
    cv::Mat s;
    cv::remap(texture_, s, mx, my, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0, 0, 0));
    cv::Mat big;
    cv::resize(img(roi), big, cv::Size(sw, sh), 0, 0, cv::INTER_NEAREST);
    for (int y = 0; y < sh; ++y) {
      const auto* t = s.ptr<cv::Vec3f>(y);
      auto* b = big.ptr<float>(y);
      for (int x = 0; x < sw; ++x) {
        const double plate = a.ring_black + (a.plate_white - a.ring_black) * t[x][0];
        const double on_hand = t[x][1] * plate + (1 - t[x][1]) * a.hand;
        b[x] = static_cast<float>(t[x][2] * on_hand + (1 - t[x][2]) * b[x]);
      }
    }
    cv::Mat small;
    cv::resize(big, small, roi.size(), 0, 0, cv::INTER_AREA);
    small.copyTo(img(roi));
  }

  // Which roundels are wholly in view.
  PlateTruth t;
  std::vector<Eigen::Vector3d> centres;
  for (std::size_t i = 0; i < layout_.centres.size(); ++i) centres.push_back(layout_.centre3(i));
  t.centres = project(centres, cMm);
  std::vector<std::vector<cv::Point>> rims;
  for (std::size_t i = 0; i < centres.size(); ++i) {
    std::vector<Eigen::Vector3d> rim;
    for (int k = 0; k < 32; ++k)
      rim.push_back(centres[i] + 0.5 * layout_.outer_diameter * Eigen::Vector3d(std::cos(k * M_PI / 16), std::sin(k * M_PI / 16), 0));
    bool in = true;
    std::vector<cv::Point> poly;
    for (const auto& p : project(rim, cMm)) {
      in = in && p.x >= 1 && p.y >= 1 && p.x <= W - 2 && p.y <= H - 2;
      poly.emplace_back(static_cast<int>(std::lround(p.x * 8)), static_cast<int>(std::lround(p.y * 8)));
    }
    t.roundel_in_view.push_back(in);
    t.roundel_occluded.push_back(false);
    rims.push_back(poly);
  }

  if (a.occluder) {
    // A finger, a cable or a tool over part of the plate.
    cv::Mat mask(H, W, CV_8UC1, cv::Scalar(0));
    const cv::Point2d c = t.centres[0] * 0.25 + t.centres[1] * 0.25 + t.centres[2] * 0.25 + t.centres[3] * 0.25;
    const double span = cv::norm(t.centres[0] - t.centres[2]);
    const cv::Point2d p(c.x + uniform(rng, -0.8, 0.8) * span, c.y + uniform(rng, -0.8, 0.8) * span);
    const double th = uniform(rng, 0, M_PI), len = uniform(rng, 0.5, 3) * span + 10;
    const int width = static_cast<int>(uniform(rng, 0.1, 0.5) * span) + 2;
    const cv::Point2d d(std::cos(th) * len / 2, std::sin(th) * len / 2);
    const double level = uniform(rng, 0, 1) < 0.6 ? uniform(rng, 10, 80) : uniform(rng, 160, 250);
    const cv::Point q0(static_cast<int>(std::lround((p.x - d.x) * 8)), static_cast<int>(std::lround((p.y - d.y) * 8))),
        q1(static_cast<int>(std::lround((p.x + d.x) * 8)), static_cast<int>(std::lround((p.y + d.y) * 8)));
    cv::line(img, q0, q1, cv::Scalar(level), width, cv::LINE_8, 3);
    cv::line(mask, q0, q1, cv::Scalar(255), width + 2, cv::LINE_8, 3);
    for (std::size_t i = 0; i < rims.size(); ++i) {
      cv::Mat ring(H, W, CV_8UC1, cv::Scalar(0));
      cv::fillConvexPoly(ring, rims[i], cv::Scalar(255), cv::LINE_8, 3);
      cv::Mat both;
      cv::bitwise_and(ring, mask, both);
      t.roundel_occluded[i] = cv::countNonZero(both) > 0;
    }
  }

  // Optics and sensor.
  if (a.motion_px >= 1) {
    const int n = static_cast<int>(std::ceil(a.motion_px)) | 1;
    cv::Mat k(n, n, CV_32F, cv::Scalar(0));
    const cv::Point2d d(std::cos(a.motion_angle) * a.motion_px / 2, std::sin(a.motion_angle) * a.motion_px / 2);
    const cv::Point2d c(n / 2.0 - 0.5, n / 2.0 - 0.5);
    cv::line(k, cv::Point(static_cast<int>(std::lround((c.x - d.x) * 8)), static_cast<int>(std::lround((c.y - d.y) * 8))),
             cv::Point(static_cast<int>(std::lround((c.x + d.x) * 8)), static_cast<int>(std::lround((c.y + d.y) * 8))), cv::Scalar(1), 1,
             cv::LINE_8, 3);
    k /= cv::sum(k)[0];
    cv::filter2D(img, img, -1, k, cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
  }
  if (a.defocus_sigma > 0.05) cv::GaussianBlur(img, img, cv::Size(0, 0), a.defocus_sigma, a.defocus_sigma, cv::BORDER_REPLICATE);
  img = img * a.gain + a.offset;
  if (a.noise_sigma > 0) {
    cv::Mat noise(H, W, CV_32F);
    cv::RNG cvrng(a.seed * 2654435761ull + 1);
    cvrng.fill(noise, cv::RNG::NORMAL, 0, a.noise_sigma);
    img += noise;
  }
  cv::Mat out;
  img.convertTo(out, CV_8U);  // rounds and saturates
  if (truth) *truth = t;
  return out;
}

PlateAppearance random_appearance(std::mt19937_64& rng, double occluder_probability) {
  PlateAppearance a;
  a.background = uniform(rng, 30, 220);
  a.background_gradient = uniform(rng, -80, 80);
  a.gradient_angle = uniform(rng, 0, 2 * M_PI);
  a.plate_white = uniform(rng, 190, 250);
  a.ring_black = uniform(rng, 5, 50);
  a.hand = uniform(rng, 40, 230);
  a.clutter = static_cast<int>(uniform(rng, 0, 25));
  a.occluder = uniform(rng, 0, 1) < occluder_probability;
  a.motion_px = uniform(rng, 0, 1) < 0.4 ? uniform(rng, 1, 4) : 0;
  a.motion_angle = uniform(rng, 0, M_PI);
  a.defocus_sigma = uniform(rng, 0, 1.0);
  a.gain = std::exp(uniform(rng, std::log(0.35), std::log(1.5)));  // dim to overexposed
  a.offset = uniform(rng, -10, 15);
  a.noise_sigma = uniform(rng, 0, 5);
  a.seed = rng();
  return a;
}

vpHomogeneousMatrix plate_pose_on_ray(const PlateRenderer& r, double u, double v, double d, double tilt, double azimuth, double roll) {
  const cv::Point2d n = r.undistort({u, v});
  const Eigen::Vector3d ray = Eigen::Vector3d(n.x, n.y, 1).normalized();
  // Two directions across the ray.
  Eigen::Vector3d e1 = ray.cross(Eigen::Vector3d::UnitY()).normalized();
  const Eigen::Vector3d e2 = ray.cross(e1);
  const Eigen::Vector3d axis = std::cos(azimuth) * e1 + std::sin(azimuth) * e2;
  // The plate's z points back to the camera, tilted.
  const Eigen::Vector3d z = Eigen::AngleAxisd(tilt, axis) * (-ray);
  Eigen::Vector3d x0 = z.cross(e2);
  if (x0.norm() < 1e-6) x0 = z.cross(e1);
  const Eigen::Vector3d x = Eigen::AngleAxisd(roll, z) * x0.normalized();
  const Eigen::Vector3d y = z.cross(x);
  vpHomogeneousMatrix M;
  for (unsigned i = 0; i < 3; ++i) {
    M[i][0] = x[i];
    M[i][1] = y[i];
    M[i][2] = z[i];
    M[i][3] = d * ray[i];
  }
  return M;
}

RandomView random_single_view(const PlateRenderer& r, uint64_t seed, int index) {
  std::mt19937_64 rng(seed * 1000003ull + static_cast<uint64_t>(index));
  std::uniform_real_distribution<double> U(0, 1);
  RandomView v;
  v.distance = 0.2 + 0.4 * U(rng);
  v.tilt = 60 * M_PI / 180 * U(rng);
  const double u = r.camera().width * U(rng), w = r.camera().height * U(rng), az = 2 * M_PI * U(rng), roll = 2 * M_PI * U(rng);
  v.cMm = plate_pose_on_ray(r, u, w, v.distance, v.tilt, az, roll);
  v.appearance = random_appearance(rng);
  return v;
}

}  // namespace vsgrasp::bench
