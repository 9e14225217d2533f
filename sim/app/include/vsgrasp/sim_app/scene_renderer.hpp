#pragma once
// Renders the simulated lab as the robot's mouth camera sees it: the
// static scene, the textured box, the robot's URDF visuals (the arm occludes),
// the hand's marker plate, the scenario's occluder (disturbances.hpp),
// under the scenario's lighting (and its drop), then the camera's
// lens distortion, exposure, blur and noise.
#include <Eigen/Geometry>
#include <memory>
#include <opencv2/core.hpp>
#include <set>
#include <string>
#include <vector>

#include "vsgrasp/files/hand_plate_layout.hpp"
#include "vsgrasp/robot_model/robot_model.hpp"
#include "vsgrasp/sim_render/camera_effects.hpp"
#include "vsgrasp/sim_render/gl_renderer.hpp"

namespace vsgrasp::sim {

class SimWorld;
struct Scenario;

// Towards the light at episode time t (s): the scenario's direction turned
// about the vertical by light_drift * t (the moving shadows of the paper profile).
Eigen::Vector3d light_direction(const Scenario& s, double t);

struct CameraSpec {
  PinholeCamera pinhole;            // output intrinsics
  std::vector<double> distortion;   // plumb-bob, empty for none
  std::string link = "CameraBottom_optical_frame";
  // Links the camera cannot see (it sits inside the head).
  std::set<std::string> hidden_links = {"Head", "Neck"};
};

class SceneRenderer {
 public:
  // Throws RenderError for a missing or unreadable texture, or no EGL.
  SceneRenderer(std::shared_ptr<const RobotModel> model, const std::string& box_texture_path,
                const HandPlateLayout& plate, const CameraSpec& camera, int samples = 4);
  ~SceneRenderer();

  void set_plate_kind(const std::string& kind);  // "roundel", "qr", "blank" or "none" (no plate drawn)
  const CameraSpec& camera() const { return camera_; }
  std::string gl_name() const { return gl_->gl_renderer_name(); }

  // The camera image (BGR), and the pinhole render before lens and sensor.
  cv::Mat render(const SimWorld& world, const ImageEffects& effects, cv::RNG& rng);
  cv::Mat render_pinhole(const SimWorld& world);
  // Same, from an arbitrary camera pose (for tests, benchmarks, reference views).
  cv::Mat render_pinhole(const SimWorld& world, const Eigen::Isometry3d& world_M_camera);
  cv::Mat render(const SimWorld& world, const Eigen::Isometry3d& world_M_camera, const ImageEffects& effects, cv::RNG& rng);
  // The camera image as one channel (CV_8UC1, what a GRAY camera publishes):
  // the luma of the render, converted at read-back, then lens and sensor on
  // one channel (the noise scaled to the luma's, camera_effects.hpp).
  cv::Mat render_gray(const SimWorld& world, const ImageEffects& effects, cv::RNG& rng);

 private:
  std::vector<DrawItem> scene(const SimWorld& world, const Eigen::Isometry3d& world_M_camera) const;
  void set_view(const SimWorld& world, const Eigen::Isometry3d& world_M_camera);  // camera, light, shadows
  std::shared_ptr<const RobotModel> model_;
  CameraSpec camera_;
  LensDistortion lens_;
  SensorNoise noise_;
  std::unique_ptr<GlRenderer> gl_;
  HandPlateLayout plate_;
  int mesh_box_ = -1, mesh_cyl_ = -1, mesh_sphere_ = -1, mesh_quad_ = -1;
  int tex_box_ = -1, tex_floor_ = -1, tex_wall_[4] = {-1, -1, -1, -1}, tex_wood_ = -1, tex_plate_ = -1, tex_distractor_ = -1;
  struct Visual {
    std::string link;
    int mesh;
    Eigen::Isometry3d link_M_visual;
    Eigen::Vector3d scale;
    Material material;
    bool plate = false;
  };
  std::vector<Visual> robot_visuals_;
  bool draw_plate_ = true;  // false: hand_plate none, the hand without markers
};

}  // namespace vsgrasp::sim
