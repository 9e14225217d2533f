#pragma once
// Headless OpenGL renderer of a pinhole camera: EGL on Mesa's surfaceless
// platform (no display, no GPU needed), an offscreen framebuffer, a z-buffer,
// textured and lit meshes, glReadPixels. The projection is built from the
// camera's intrinsics (fx, fy, cx, cy) so that a point projects where the
// pinhole model puts it (OpenCV pixel convention: centre of the top-left
// pixel at (0, 0)).
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace vsgrasp::sim {

class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Interleaved vertices: position (3), normal (3), texture coordinate (2).
struct Mesh {
  std::vector<float> vertices;
  std::vector<uint32_t> indices;
};

struct Material {
  Eigen::Vector4f color = Eigen::Vector4f(0.8f, 0.8f, 0.8f, 1.f);  // multiplies the texture
  int texture = -1;          // from add_texture(), -1 for none
  float ambient = 0.35f;     // fraction of the light that is ambient
  float specular = 0.15f;
  float shininess = 24.f;
};

struct DrawItem {
  int mesh = -1;
  Material material;
  Eigen::Isometry3d world_M_mesh = Eigen::Isometry3d::Identity();
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
  bool casts_shadow = true;  // drawn into the shadow map (with shadows on)
};

struct PinholeCamera {
  int width = 640, height = 480;
  double fx = 600, fy = 600, cx = 319.5, cy = 239.5;
  double near_clip = 0.02, far_clip = 20.0;
};

class GlRenderer {
 public:
  // Creates the EGL context and framebuffer; throws RenderError if EGL or
  // OpenGL 3.3 is not available. samples > 1 enables multisampling.
  GlRenderer(int width, int height, int samples = 4);
  ~GlRenderer();
  GlRenderer(const GlRenderer&) = delete;
  GlRenderer& operator=(const GlRenderer&) = delete;

  int width() const { return width_; }
  int height() const { return height_; }
  std::string gl_renderer_name() const { return renderer_name_; }

  int add_mesh(const Mesh& mesh);
  // CV_8UC3 (BGR) or CV_8UC4 (BGRA); mipmapped.
  int add_texture(const cv::Mat& image);
  void update_texture(int texture, const cv::Mat& image);

  // Camera at world_M_camera (optical frame: x right, y down, z forward).
  void set_camera(const PinholeCamera& camera, const Eigen::Isometry3d& world_M_camera);
  // Directional light towards `direction` (world), intensity 1 = nominal.
  void set_light(const Eigen::Vector3d& direction, double intensity);
  void set_background(const Eigen::Vector3f& rgb) { background_ = rgb; }
  // Shadows of the directional light (a 2048 x 2048 shadow map, 3 x 3 PCF)
  // over the sphere of `radius` around `centre` (world): what lies outside
  // is lit. Off by default: the images without shadows stay as they were.
  void set_shadows(bool enabled, const Eigen::Vector3d& centre = Eigen::Vector3d::Zero(), double radius = 1.0);

  // Draws the items and returns the image, CV_8UC3 BGR, top row first.
  cv::Mat render(const std::vector<DrawItem>& items);
  // The same render as one channel, CV_8UC1: the luma of the BGR image
  // (cv::COLOR_RGBA2GRAY weights, those of BGR2GRAY), converted straight from the read-back
  // buffer (no BGR image in between).
  cv::Mat render_gray(const std::vector<DrawItem>& items);
  // Shadow-map passes drawn and skipped (the light and every caster where
  // they were for the map in use: the same map).
  uint64_t shadow_passes() const { return shadow_passes_; }
  uint64_t shadow_passes_reused() const { return shadow_reused_; }

 private:
  void draw(const std::vector<DrawItem>& items);
  void draw_shadowed(const std::vector<DrawItem>& items);
  void render_shadow_map(const std::vector<DrawItem>& items, const Eigen::Matrix4f& light_view_proj);
  cv::Mat read_back(int channels);
  uint64_t shadow_passes_ = 0, shadow_reused_ = 0;
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int width_, height_;
  std::string renderer_name_;
  Eigen::Vector3f background_ = Eigen::Vector3f(0.55f, 0.58f, 0.62f);
};

// Unit primitives (URDF conventions): a box of side 1 centred at the origin
// with one texture cell per face in a 3 x 2 atlas (+x -x +y / -y +z -z), a
// cylinder of radius 1 and length 1 along z, a sphere of radius 1, a unit
// square in the xy plane facing +z with the full texture.
Mesh make_box_mesh();
Mesh make_cylinder_mesh(int segments = 24);
Mesh make_sphere_mesh(int rings = 12, int segments = 24);
Mesh make_quad_mesh();

}  // namespace vsgrasp::sim
