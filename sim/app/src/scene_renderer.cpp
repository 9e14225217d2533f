#include "vsgrasp/sim_app/scene_renderer.hpp"

#include <urdf_model/model.h>

#include "vsgrasp/robot_model/urdf_pose.hpp"

#include <opencv2/imgcodecs.hpp>

#include "vsgrasp/sim_app/disturbances.hpp"
#include "vsgrasp/sim_physics/sim_world.hpp"
#include "vsgrasp/sim_render/textures.hpp"

namespace vsgrasp::sim {

namespace {
Eigen::Isometry3d at(double x, double y, double z) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}
}  // namespace

SceneRenderer::SceneRenderer(std::shared_ptr<const RobotModel> model, const std::string& box_texture_path,
                             const HandPlateLayout& plate, const CameraSpec& camera, int samples)
    : model_(std::move(model)), camera_(camera), lens_(camera.pinhole, camera.distortion), plate_(plate) {
  const cv::Mat box_tex = cv::imread(box_texture_path, cv::IMREAD_COLOR);
  if (box_tex.empty()) throw RenderError(box_texture_path + ": cannot read the box texture");
  const PinholeCamera& rc = lens_.render_camera();
  gl_ = std::make_unique<GlRenderer>(rc.width, rc.height, samples);
  mesh_box_ = gl_->add_mesh(make_box_mesh());
  mesh_cyl_ = gl_->add_mesh(make_cylinder_mesh());
  mesh_sphere_ = gl_->add_mesh(make_sphere_mesh());
  mesh_quad_ = gl_->add_mesh(make_quad_mesh());
  tex_box_ = gl_->add_texture(box_tex);
  tex_floor_ = gl_->add_texture(make_floor_texture());
  for (int i = 0; i < 4; ++i) tex_wall_[i] = gl_->add_texture(make_wall_texture(1024, 512, static_cast<unsigned>(i + 1)));
  tex_wood_ = gl_->add_texture(make_wood_texture());
  tex_plate_ = gl_->add_texture(make_plate_texture(plate_, "roundel"));
  tex_distractor_ = gl_->add_texture(make_distractor_texture());

  // Robot visuals from the URDF.
  for (const auto& [name, link] : model_->urdf()->links_) {
    if (camera_.hidden_links.count(name)) continue;
    for (const auto& v : link->visual_array) {
      if (!v || !v->geometry) continue;
      Visual vis;
      vis.link = name;
      vis.link_M_visual = urdf_pose(v->origin);
      if (v->material) {
        const auto& c = v->material->color;
        vis.material.color = Eigen::Vector4f(c.r, c.g, c.b, c.a);
        vis.plate = v->material_name == "vsgrasp_hand_plate";
      }
      switch (v->geometry->type) {
        case urdf::Geometry::BOX: {
          const auto& b = static_cast<const urdf::Box&>(*v->geometry);
          vis.mesh = mesh_box_;
          vis.scale = Eigen::Vector3d(b.dim.x, b.dim.y, b.dim.z);
          break;
        }
        case urdf::Geometry::CYLINDER: {
          const auto& c = static_cast<const urdf::Cylinder&>(*v->geometry);
          vis.mesh = mesh_cyl_;
          vis.scale = Eigen::Vector3d(c.radius, c.radius, c.length);
          break;
        }
        case urdf::Geometry::SPHERE: {
          const double r = static_cast<const urdf::Sphere&>(*v->geometry).radius;
          vis.mesh = mesh_sphere_;
          vis.scale = Eigen::Vector3d(r, r, r);
          break;
        }
        default:
          throw RenderError(model_->source() + ": link '" + name + "': only box, cylinder and sphere visuals are supported");
      }
      robot_visuals_.push_back(vis);
      if (vis.plate) {
        // The marker face: a textured quad on the plate's +z side.
        Visual face = vis;
        face.mesh = mesh_quad_;
        face.link_M_visual = vis.link_M_visual * at(0, 0, vis.scale.z() / 2 + 2e-5);  // on the face, clear of z-fighting
        face.scale = Eigen::Vector3d(plate_.size_x, plate_.size_y, 1);
        face.material = Material();
        face.material.color = Eigen::Vector4f(1, 1, 1, 1);
        face.material.texture = tex_plate_;
        face.material.specular = 0.05f;
        robot_visuals_.push_back(face);
      }
    }
  }
}

SceneRenderer::~SceneRenderer() = default;

void SceneRenderer::set_plate_kind(const std::string& kind) {
  draw_plate_ = kind != "none";
  if (draw_plate_) gl_->update_texture(tex_plate_, make_plate_texture(plate_, kind));
}

std::vector<DrawItem> SceneRenderer::scene(const SimWorld& world, const Eigen::Isometry3d& world_M_camera) const {
  // Near things first: llvmpipe then rejects hidden fragments by depth
  // before shading them.
  std::vector<DrawItem> items;
  auto add = [&](int mesh, const Eigen::Isometry3d& pose, const Eigen::Vector3d& scale, const Material& m) {
    DrawItem d;
    d.mesh = mesh;
    d.world_M_mesh = pose;
    d.scale = scale;
    d.material = m;
    items.push_back(d);
  };
  const OccluderPlacement occ = occluder_at(world.scenario(), world.time(), world_M_camera.translation(),
                                            world.box_pose().translation());
  if (occ.visible) {
    Material om;
    om.color = Eigen::Vector4f(0.25f, 0.3f, 0.45f, 1);
    om.specular = 0.05f;
    if (occ.kind == sim_scenario_t::OCCLUDER_CYLINDER)
      add(mesh_cyl_, occ.pose, {occ.size.x() / 2, occ.size.y() / 2, occ.size.z()}, om);
    else
      add(mesh_box_, occ.pose, occ.size, om);
  }
  for (const Visual& v : robot_visuals_)
    if (draw_plate_ || !v.plate) add(v.mesh, world.link_pose(v.link) * v.link_M_visual, v.scale, v.material);
  Material boxm;
  boxm.texture = tex_box_;
  boxm.color = Eigen::Vector4f(1, 1, 1, 1);
  boxm.specular = 0.1f;
  const auto& s = world.scenario();
  add(mesh_box_, world.box_pose(), {s.box_size[0], s.box_size[1], s.box_size[2]}, boxm);
  if (world.has_distractor()) {
    Material dm;
    dm.texture = tex_distractor_;
    dm.color = Eigen::Vector4f(1, 1, 1, 1);
    dm.specular = 0.2f;
    const double* d = s.distractor_size;
    if (s.distractor == sim_scenario_t::DISTRACTOR_CYLINDER)
      add(mesh_cyl_, world.distractor_pose(), {d[0] / 2, d[0] / 2, d[2]}, dm);
    else
      add(mesh_box_, world.distractor_pose(), {d[0], d[1], d[2]}, dm);
  }
  // The table before the floor and the walls: most of the image is the table,
  // and the floor behind it is then rejected by depth instead of shaded.
  for (const SceneBox& b : world.scene_boxes()) {
    if (b.name == "floor") continue;
    Material m;
    if (b.name == "table") {
      m.texture = tex_wood_;
      m.color = Eigen::Vector4f(1, 1, 1, 1);
    } else {
      m.color = Eigen::Vector4f(0.3f, 0.3f, 0.32f, 1);
    }
    add(mesh_box_, b.pose, b.size, m);
  }
  Material floor;
  floor.texture = tex_floor_;
  floor.color = Eigen::Vector4f(1, 1, 1, 1);
  add(mesh_quad_, at(0.5, 0, 0), {6, 6, 1}, floor);
  items.back().casts_shadow = false;
  for (int i = 0; i < 4; ++i) {  // walls 3 m away, 2.5 m high, facing the room
    Material wall;
    wall.texture = tex_wall_[i];
    wall.color = Eigen::Vector4f(1, 1, 1, 1);
    wall.specular = 0.0f;
    const double yaw = i * M_PI / 2;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitZ()))
                     .toRotationMatrix();
    T.translation() = Eigen::Vector3d(0.5 + 3.0 * std::cos(yaw), 3.0 * std::sin(yaw), 1.25);
    add(mesh_quad_, T, {6, 2.5, 1}, wall);
    items.back().casts_shadow = false;  // the light is inside the room
  }
  return items;
}

void SceneRenderer::set_view(const SimWorld& world, const Eigen::Isometry3d& world_M_camera) {
  const Scenario& s = world.scenario();
  gl_->set_camera(lens_.render_camera(), world_M_camera);
  gl_->set_light(light_direction(s, world.time()), light_intensity_at(s, world.time()));
  // Shadows over the table and the robot in front of it (1.2 mm per texel).
  gl_->set_shadows(s.shadows, Eigen::Vector3d(0.45, 0.0, 0.5), 1.2);
}

cv::Mat SceneRenderer::render_pinhole(const SimWorld& world, const Eigen::Isometry3d& world_M_camera) {
  set_view(world, world_M_camera);
  return gl_->render(scene(world, world_M_camera));
}

Eigen::Vector3d light_direction(const Scenario& s, double t) {
  const Eigen::Vector3d d0(s.light_direction[0], s.light_direction[1], s.light_direction[2]);
  if (s.light_drift == 0) return d0;
  return Eigen::AngleAxisd(s.light_drift * t, Eigen::Vector3d::UnitZ()) * d0;
}

cv::Mat SceneRenderer::render_pinhole(const SimWorld& world) { return render_pinhole(world, world.link_pose(camera_.link)); }

cv::Mat SceneRenderer::render(const SimWorld& world, const ImageEffects& effects, cv::RNG& rng) {
  return render(world, world.link_pose(camera_.link), effects, rng);
}

cv::Mat SceneRenderer::render(const SimWorld& world, const Eigen::Isometry3d& world_M_camera, const ImageEffects& effects,
                              cv::RNG& rng) {
  cv::Mat img = lens_.apply(render_pinhole(world, world_M_camera));
  apply_effects(img, effects, noise_, rng);
  return img;
}

cv::Mat SceneRenderer::render_gray(const SimWorld& world, const ImageEffects& effects, cv::RNG& rng) {
  const Eigen::Isometry3d world_M_camera = world.link_pose(camera_.link);
  set_view(world, world_M_camera);
  cv::Mat img = lens_.apply(gl_->render_gray(scene(world, world_M_camera)));
  apply_effects(img, effects, noise_, rng);
  return img;
}

}  // namespace vsgrasp::sim
