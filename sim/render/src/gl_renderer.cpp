#include "vsgrasp/sim_render/gl_renderer.hpp"

#define GL_GLEXT_PROTOTYPES 1
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/glcorearb.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace vsgrasp::sim {

namespace {

// Lighting per vertex (Gouraud): llvmpipe runs fragment shaders on the CPU,
// so the fragment stage is kept to one texture fetch and a multiply.
const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec2 a_uv;
uniform mat4 u_model;
uniform mat3 u_normal;
uniform mat4 u_view_proj;
uniform vec4 u_color;
uniform vec3 u_light_dir;
uniform float u_light;
uniform float u_ambient;
uniform float u_specular;
uniform float u_shininess;
uniform vec3 u_eye;
out vec2 v_uv;
out vec3 v_shade;
out vec3 v_spec;
void main() {
  vec4 w = u_model * vec4(a_pos, 1.0);
  vec3 n = normalize(u_normal * a_normal);
  vec3 view = normalize(u_eye - w.xyz);
  if (dot(n, view) < 0.0) n = -n;  // two-sided lighting
  float diffuse = max(dot(n, u_light_dir), 0.0);
  vec3 h = normalize(u_light_dir + view);
  v_shade = u_color.rgb * u_light * (u_ambient + (1.0 - u_ambient) * diffuse);
  v_spec = vec3(u_specular * pow(max(dot(n, h), 0.0), u_shininess) * u_light);
  v_uv = a_uv;
  gl_Position = u_view_proj * w;
}
)";

const char* kFragmentShader = R"(#version 330 core
in vec2 v_uv;
in vec3 v_shade;
in vec3 v_spec;
uniform int u_has_texture;
uniform sampler2D u_texture;
out vec4 frag;
void main() {
  vec3 base = u_has_texture == 1 ? texture(u_texture, v_uv).rgb : vec3(1.0);
  frag = vec4(clamp(base * v_shade + v_spec, 0.0, 1.0), 1.0);
}
)";

// With shadows: the same lighting, but the diffuse and specular parts are
// kept apart from the ambient one so that the fragment stage can take them
// out where the shadow map says the light is blocked (3x3 PCF).
const char* kShadowVertexShader = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec2 a_uv;
uniform mat4 u_model;
uniform mat3 u_normal;
uniform mat4 u_view_proj;
uniform mat4 u_light_view_proj;
uniform vec4 u_color;
uniform vec3 u_light_dir;
uniform float u_light;
uniform float u_ambient;
uniform float u_specular;
uniform float u_shininess;
uniform vec3 u_eye;
out vec2 v_uv;
out vec3 v_ambient;
out vec3 v_direct;
out vec3 v_spec;
out vec3 v_light_pos;
void main() {
  vec4 w = u_model * vec4(a_pos, 1.0);
  vec3 n = normalize(u_normal * a_normal);
  vec3 view = normalize(u_eye - w.xyz);
  if (dot(n, view) < 0.0) n = -n;
  float diffuse = max(dot(n, u_light_dir), 0.0);
  vec3 h = normalize(u_light_dir + view);
  v_ambient = u_color.rgb * u_light * u_ambient;
  v_direct = u_color.rgb * u_light * (1.0 - u_ambient) * diffuse;
  v_spec = vec3(u_specular * pow(max(dot(n, h), 0.0), u_shininess) * u_light);
  // Offset along the normal against shadow acne on lit faces.
  vec4 l = u_light_view_proj * vec4(w.xyz + 0.004 * n, 1.0);
  v_light_pos = l.xyz * 0.5 + 0.5;
  v_uv = a_uv;
  gl_Position = u_view_proj * w;
}
)";

const char* kShadowFragmentShader = R"(#version 330 core
in vec2 v_uv;
in vec3 v_ambient;
in vec3 v_direct;
in vec3 v_spec;
in vec3 v_light_pos;
uniform int u_has_texture;
uniform sampler2D u_texture;
uniform sampler2DShadow u_shadow_map;
uniform float u_shadow_texel;
out vec4 frag;
void main() {
  vec3 base = u_has_texture == 1 ? texture(u_texture, v_uv).rgb : vec3(1.0);
  float lit = 1.0;
  if (all(greaterThan(v_light_pos, vec3(0.0))) && all(lessThan(v_light_pos, vec3(1.0)))) {
    lit = 0.0;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        lit += texture(u_shadow_map, v_light_pos + vec3(dx, dy, 0) * u_shadow_texel);
    lit /= 9.0;
  }
  frag = vec4(clamp(base * (v_ambient + lit * v_direct) + lit * v_spec, 0.0, 1.0), 1.0);
}
)";

const char* kDepthVertexShader = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
uniform mat4 u_model;
uniform mat4 u_light_view_proj;
void main() { gl_Position = u_light_view_proj * (u_model * vec4(a_pos, 1.0)); }
)";

const char* kDepthFragmentShader = R"(#version 330 core
void main() {}
)";

constexpr int kShadowMapSize = 2048;

GLuint compile(GLenum type, const char* src) {
  GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    throw RenderError(std::string("shader compilation failed: ") + log);
  }
  return s;
}

Eigen::Matrix4f to_matrix(const Eigen::Isometry3d& T, const Eigen::Vector3d& scale) {
  Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
  M.topLeftCorner<3, 3>() = T.linear() * scale.asDiagonal();
  M.topRightCorner<3, 1>() = T.translation();
  return M.cast<float>();
}

}  // namespace

struct GlRenderer::Impl {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  GLuint fbo_ms = 0, color_ms = 0, depth_ms = 0;  // multisampled target
  GLuint fbo = 0, color = 0, depth = 0;            // resolved target
  int samples = 1;
  GLuint program = 0;
  GLint u_model, u_normal, u_view_proj, u_color, u_has_texture, u_texture, u_light_dir, u_light, u_ambient,
      u_specular, u_shininess, u_eye;
  // Shadows: the lit program with the shadow map, and the depth pass.
  struct Lit {
    GLuint program = 0;
    GLint u_model, u_normal, u_view_proj, u_light_view_proj, u_color, u_has_texture, u_texture, u_light_dir, u_light,
        u_ambient, u_specular, u_shininess, u_eye, u_shadow_map, u_shadow_texel;
  } shadowed;
  GLuint depth_program = 0, shadow_fbo = 0, shadow_map = 0;
  GLint d_model = -1, d_light_view_proj = -1;
  bool shadows = false;
  Eigen::Vector3d shadow_centre = Eigen::Vector3d::Zero();
  double shadow_radius = 1.0;
  // What the shadow map in use was drawn from: the light's view and every
  // caster (mesh, model matrix). The same again draws the same map.
  bool shadow_valid = false;
  Eigen::Matrix4f shadow_lvp = Eigen::Matrix4f::Zero();
  std::vector<std::pair<int, Eigen::Matrix4f>> shadow_casters, casters_now;
  cv::Mat readback;  // BGRA, reused frame to frame (the images returned are fresh)
  struct GpuMesh {
    GLuint vao, vbo, ebo;
    GLsizei count;
  };
  std::vector<GpuMesh> meshes;
  std::vector<GLuint> textures;
  Eigen::Matrix4f view_proj = Eigen::Matrix4f::Identity();
  Eigen::Vector3f eye = Eigen::Vector3f::Zero();
  Eigen::Vector3f light_dir = Eigen::Vector3f(0, 0, 1);
  float light = 1.f;

  // The per-item uniforms of a lit program (the plain one or the shadowed one).
  struct ItemUniforms {
    GLint model, normal, color, has_texture, ambient, specular, shininess;
  };
  // Draws every item with a lit program already in use and its per-frame uniforms set.
  void draw_lit(const std::vector<DrawItem>& items, const ItemUniforms& u) const;
};

void GlRenderer::Impl::draw_lit(const std::vector<DrawItem>& items, const ItemUniforms& u) const {
  for (const DrawItem& it : items) {
    if (it.mesh < 0 || it.mesh >= static_cast<int>(meshes.size())) continue;
    const Eigen::Matrix4f M = to_matrix(it.world_M_mesh, it.scale);
    const Eigen::Matrix3f N = M.topLeftCorner<3, 3>().inverse().transpose();
    glUniformMatrix4fv(u.model, 1, GL_FALSE, M.data());
    glUniformMatrix3fv(u.normal, 1, GL_FALSE, N.data());
    glUniform4fv(u.color, 1, it.material.color.data());
    const bool tex = it.material.texture >= 0 && it.material.texture < static_cast<int>(textures.size());
    glUniform1i(u.has_texture, tex ? 1 : 0);
    if (tex) glBindTexture(GL_TEXTURE_2D, textures[static_cast<std::size_t>(it.material.texture)]);
    glUniform1f(u.ambient, it.material.ambient);
    glUniform1f(u.specular, it.material.specular);
    glUniform1f(u.shininess, it.material.shininess);
    const auto& m = meshes[static_cast<std::size_t>(it.mesh)];
    glBindVertexArray(m.vao);
    glDrawElements(GL_TRIANGLES, m.count, GL_UNSIGNED_INT, nullptr);
  }
  glBindVertexArray(0);
}

GlRenderer::GlRenderer(int width, int height, int samples) : impl_(std::make_unique<Impl>()), width_(width), height_(height) {
  if (width <= 0 || height <= 0) throw RenderError("render size must be positive");
  Impl& g = *impl_;
  auto get_platform_display =
      reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (!get_platform_display) throw RenderError("EGL: eglGetPlatformDisplayEXT not available");
  g.display = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (g.display == EGL_NO_DISPLAY) throw RenderError("EGL: no surfaceless Mesa display (is libegl-mesa0 installed?)");
  EGLint major = 0, minor = 0;
  if (!eglInitialize(g.display, &major, &minor)) throw RenderError("EGL: eglInitialize failed");
  if (!eglBindAPI(EGL_OPENGL_API)) throw RenderError("EGL: cannot bind the OpenGL API");
  const EGLint config_attribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                                   EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_DEPTH_SIZE, 24, EGL_NONE};
  EGLConfig config;
  EGLint n = 0;
  if (!eglChooseConfig(g.display, config_attribs, &config, 1, &n) || n < 1) {
    // Surfaceless contexts need no config on Mesa.
    config = nullptr;
  }
  const EGLint ctx_attribs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                                EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
  g.context = eglCreateContext(g.display, config, EGL_NO_CONTEXT, ctx_attribs);
  if (g.context == EGL_NO_CONTEXT) throw RenderError("EGL: cannot create an OpenGL 3.3 core context");
  if (!eglMakeCurrent(g.display, EGL_NO_SURFACE, EGL_NO_SURFACE, g.context))
    throw RenderError("EGL: eglMakeCurrent (surfaceless) failed");
  const char* name = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  renderer_name_ = name ? name : "?";

  GLint max_samples = 1;
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  g.samples = std::max(1, std::min(samples, static_cast<int>(max_samples)));
  auto make_target = [&](GLuint& fbo, GLuint& color, GLuint& depth, int s) {
    glGenFramebuffers(1, &fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glGenRenderbuffers(1, &color);
    glBindRenderbuffer(GL_RENDERBUFFER, color);
    if (s > 1) glRenderbufferStorageMultisample(GL_RENDERBUFFER, s, GL_RGBA8, width, height);
    else glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color);
    glGenRenderbuffers(1, &depth);
    glBindRenderbuffer(GL_RENDERBUFFER, depth);
    if (s > 1) glRenderbufferStorageMultisample(GL_RENDERBUFFER, s, GL_DEPTH_COMPONENT24, width, height);
    else glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) throw RenderError("OpenGL: framebuffer incomplete");
  };
  make_target(g.fbo, g.color, g.depth, 1);
  if (g.samples > 1) make_target(g.fbo_ms, g.color_ms, g.depth_ms, g.samples);

  GLuint vs = compile(GL_VERTEX_SHADER, kVertexShader), fs = compile(GL_FRAGMENT_SHADER, kFragmentShader);
  g.program = glCreateProgram();
  glAttachShader(g.program, vs);
  glAttachShader(g.program, fs);
  glLinkProgram(g.program);
  GLint ok = 0;
  glGetProgramiv(g.program, GL_LINK_STATUS, &ok);
  if (!ok) throw RenderError("OpenGL: shader program link failed");
  glDeleteShader(vs);
  glDeleteShader(fs);
  auto loc = [&](const char* n) { return glGetUniformLocation(g.program, n); };
  g.u_model = loc("u_model");
  g.u_normal = loc("u_normal");
  g.u_view_proj = loc("u_view_proj");
  g.u_color = loc("u_color");
  g.u_has_texture = loc("u_has_texture");
  g.u_texture = loc("u_texture");
  g.u_light_dir = loc("u_light_dir");
  g.u_light = loc("u_light");
  g.u_ambient = loc("u_ambient");
  g.u_specular = loc("u_specular");
  g.u_shininess = loc("u_shininess");
  g.u_eye = loc("u_eye");
  auto link = [](const char* vsrc, const char* fsrc) {
    GLuint v = compile(GL_VERTEX_SHADER, vsrc), f = compile(GL_FRAGMENT_SHADER, fsrc);
    GLuint p = glCreateProgram();
    glAttachShader(p, v);
    glAttachShader(p, f);
    glLinkProgram(p);
    GLint linked = 0;
    glGetProgramiv(p, GL_LINK_STATUS, &linked);
    if (!linked) throw RenderError("OpenGL: shader program link failed");
    glDeleteShader(v);
    glDeleteShader(f);
    return p;
  };
  {
    Impl::Lit& l = g.shadowed;
    l.program = link(kShadowVertexShader, kShadowFragmentShader);
    auto sloc = [&](const char* n) { return glGetUniformLocation(l.program, n); };
    l.u_model = sloc("u_model");
    l.u_normal = sloc("u_normal");
    l.u_view_proj = sloc("u_view_proj");
    l.u_light_view_proj = sloc("u_light_view_proj");
    l.u_color = sloc("u_color");
    l.u_has_texture = sloc("u_has_texture");
    l.u_texture = sloc("u_texture");
    l.u_light_dir = sloc("u_light_dir");
    l.u_light = sloc("u_light");
    l.u_ambient = sloc("u_ambient");
    l.u_specular = sloc("u_specular");
    l.u_shininess = sloc("u_shininess");
    l.u_eye = sloc("u_eye");
    l.u_shadow_map = sloc("u_shadow_map");
    l.u_shadow_texel = sloc("u_shadow_texel");
    g.depth_program = link(kDepthVertexShader, kDepthFragmentShader);
    g.d_model = glGetUniformLocation(g.depth_program, "u_model");
    g.d_light_view_proj = glGetUniformLocation(g.depth_program, "u_light_view_proj");
    glGenTextures(1, &g.shadow_map);
    glBindTexture(GL_TEXTURE_2D, g.shadow_map);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT24, kShadowMapSize, kShadowMapSize, 0, GL_DEPTH_COMPONENT,
                 GL_UNSIGNED_INT, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
    glGenFramebuffers(1, &g.shadow_fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, g.shadow_fbo);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, g.shadow_map, 0);
    glDrawBuffer(GL_NONE);
    glReadBuffer(GL_NONE);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw RenderError("OpenGL: shadow map framebuffer incomplete");
  }
  glEnable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
}

GlRenderer::~GlRenderer() {
  Impl& g = *impl_;
  if (g.display != EGL_NO_DISPLAY) {
    if (g.context != EGL_NO_CONTEXT) {
      for (auto& m : g.meshes) {
        glDeleteVertexArrays(1, &m.vao);
        glDeleteBuffers(1, &m.vbo);
        glDeleteBuffers(1, &m.ebo);
      }
      if (!g.textures.empty()) glDeleteTextures(static_cast<GLsizei>(g.textures.size()), g.textures.data());
      if (g.shadow_map) glDeleteTextures(1, &g.shadow_map);
      if (g.shadow_fbo) glDeleteFramebuffers(1, &g.shadow_fbo);
      eglMakeCurrent(g.display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      eglDestroyContext(g.display, g.context);
    }
    eglTerminate(g.display);
  }
}

int GlRenderer::add_mesh(const Mesh& mesh) {
  Impl::GpuMesh m{};
  glGenVertexArrays(1, &m.vao);
  glBindVertexArray(m.vao);
  glGenBuffers(1, &m.vbo);
  glBindBuffer(GL_ARRAY_BUFFER, m.vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.vertices.size() * sizeof(float)), mesh.vertices.data(), GL_STATIC_DRAW);
  glGenBuffers(1, &m.ebo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, m.ebo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.indices.size() * sizeof(uint32_t)), mesh.indices.data(), GL_STATIC_DRAW);
  const GLsizei stride = 8 * sizeof(float);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(0));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(3 * sizeof(float)));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(6 * sizeof(float)));
  glBindVertexArray(0);
  m.count = static_cast<GLsizei>(mesh.indices.size());
  impl_->meshes.push_back(m);
  return static_cast<int>(impl_->meshes.size()) - 1;
}

int GlRenderer::add_texture(const cv::Mat& image) {
  GLuint t = 0;
  glGenTextures(1, &t);
  impl_->textures.push_back(t);
  const int id = static_cast<int>(impl_->textures.size()) - 1;
  update_texture(id, image);
  return id;
}

void GlRenderer::update_texture(int id, const cv::Mat& image) {
  if (id < 0 || id >= static_cast<int>(impl_->textures.size())) throw RenderError("unknown texture");
  if (image.empty() || image.depth() != CV_8U || (image.channels() != 3 && image.channels() != 4))
    throw RenderError("textures must be 8-bit BGR or BGRA images");
  cv::Mat rgba;
  cv::cvtColor(image, rgba, image.channels() == 3 ? cv::COLOR_BGR2RGBA : cv::COLOR_BGRA2RGBA);
  // Texture coordinate v = 0 is the image's top row.
  glBindTexture(GL_TEXTURE_2D, impl_->textures[static_cast<std::size_t>(id)]);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, rgba.cols, rgba.rows, 0, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data);
  glGenerateMipmap(GL_TEXTURE_2D);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
}

void GlRenderer::set_camera(const PinholeCamera& c, const Eigen::Isometry3d& world_M_camera) {
  // Clip coordinates straight from the optical frame; framebuffer row 0 is
  // the image's top row, pixel centres at (u + 0.5, v + 0.5) in window space.
  const double W = c.width, H = c.height, n = c.near_clip, f = c.far_clip;
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  P(0, 0) = 2 * c.fx / W;
  P(0, 2) = 2 * (c.cx + 0.5) / W - 1;
  P(1, 1) = 2 * c.fy / H;
  P(1, 2) = 2 * (c.cy + 0.5) / H - 1;
  P(2, 2) = (f + n) / (f - n);
  P(2, 3) = -2 * f * n / (f - n);
  P(3, 2) = 1;
  const Eigen::Matrix4d V = world_M_camera.inverse().matrix();
  impl_->view_proj = (P * V).cast<float>();
  impl_->eye = world_M_camera.translation().cast<float>();
}

void GlRenderer::set_light(const Eigen::Vector3d& direction, double intensity) {
  impl_->light_dir = direction.normalized().cast<float>();
  impl_->light = static_cast<float>(intensity);
}

void GlRenderer::set_shadows(bool enabled, const Eigen::Vector3d& centre, double radius) {
  if (enabled && !(radius > 0)) throw RenderError("shadow region radius must be positive");
  impl_->shadows = enabled;
  impl_->shadow_centre = centre;
  impl_->shadow_radius = radius;
}

namespace {
// Orthographic view along the light onto a sphere around `centre`: clip
// coordinates of the shadow map.
Eigen::Matrix4f light_view_proj(const Eigen::Vector3f& towards_light, const Eigen::Vector3d& centre, double radius) {
  const Eigen::Vector3d z = -towards_light.cast<double>().normalized();  // looking along the light
  const Eigen::Vector3d a = std::abs(z.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
  const Eigen::Vector3d x = a.cross(z).normalized(), y = z.cross(x);
  Eigen::Matrix4d V = Eigen::Matrix4d::Identity();
  V.block<1, 3>(0, 0) = x.transpose();
  V.block<1, 3>(1, 0) = y.transpose();
  V.block<1, 3>(2, 0) = z.transpose();
  V.block<3, 1>(0, 3) = -V.topLeftCorner<3, 3>() * centre;
  Eigen::Matrix4d P = Eigen::Matrix4d::Identity();
  P(0, 0) = P(1, 1) = 1.0 / radius;
  P(2, 2) = 1.0 / (2 * radius);  // depth -2r..2r -> -1..1
  return (P * V).cast<float>();
}
}  // namespace

void GlRenderer::render_shadow_map(const std::vector<DrawItem>& items, const Eigen::Matrix4f& lvp) {
  Impl& g = *impl_;
  g.casters_now.clear();
  for (const DrawItem& it : items)
    if (it.mesh >= 0 && it.mesh < static_cast<int>(g.meshes.size()) && it.casts_shadow)
      g.casters_now.emplace_back(it.mesh, to_matrix(it.world_M_mesh, it.scale));
  // A light that did not move over casters that did not move: the map in use is this one.
  if (g.shadow_valid && lvp == g.shadow_lvp && g.casters_now == g.shadow_casters) {
    ++shadow_reused_;
    return;
  }
  ++shadow_passes_;
  g.shadow_valid = true;
  g.shadow_lvp = lvp;
  std::swap(g.shadow_casters, g.casters_now);
  glBindFramebuffer(GL_FRAMEBUFFER, g.shadow_fbo);
  glViewport(0, 0, kShadowMapSize, kShadowMapSize);
  glClear(GL_DEPTH_BUFFER_BIT);
  glUseProgram(g.depth_program);
  glUniformMatrix4fv(g.d_light_view_proj, 1, GL_FALSE, lvp.data());
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(2.0f, 4.0f);
  for (const auto& [mesh, M] : g.shadow_casters) {
    glUniformMatrix4fv(g.d_model, 1, GL_FALSE, M.data());
    const auto& m = g.meshes[static_cast<std::size_t>(mesh)];
    glBindVertexArray(m.vao);
    glDrawElements(GL_TRIANGLES, m.count, GL_UNSIGNED_INT, nullptr);
  }
  glDisable(GL_POLYGON_OFFSET_FILL);
  glBindVertexArray(0);
}

cv::Mat GlRenderer::render(const std::vector<DrawItem>& items) {
  draw(items);
  return read_back(3);
}

cv::Mat GlRenderer::render_gray(const std::vector<DrawItem>& items) {
  draw(items);
  return read_back(1);
}

void GlRenderer::draw(const std::vector<DrawItem>& items) {
  Impl& g = *impl_;
  if (g.shadows) return draw_shadowed(items);
  glBindFramebuffer(GL_FRAMEBUFFER, g.samples > 1 ? g.fbo_ms : g.fbo);
  glViewport(0, 0, width_, height_);
  glClearColor(background_.x(), background_.y(), background_.z(), 1.f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glUseProgram(g.program);
  glUniformMatrix4fv(g.u_view_proj, 1, GL_FALSE, g.view_proj.data());
  glUniform3fv(g.u_light_dir, 1, g.light_dir.data());
  glUniform1f(g.u_light, g.light);
  glUniform3fv(g.u_eye, 1, g.eye.data());
  glUniform1i(g.u_texture, 0);
  glActiveTexture(GL_TEXTURE0);
  g.draw_lit(items, {g.u_model, g.u_normal, g.u_color, g.u_has_texture, g.u_ambient, g.u_specular, g.u_shininess});
}

void GlRenderer::draw_shadowed(const std::vector<DrawItem>& items) {
  Impl& g = *impl_;
  const Eigen::Matrix4f lvp = light_view_proj(g.light_dir, g.shadow_centre, g.shadow_radius);
  render_shadow_map(items, lvp);
  const Impl::Lit& l = g.shadowed;
  glBindFramebuffer(GL_FRAMEBUFFER, g.samples > 1 ? g.fbo_ms : g.fbo);
  glViewport(0, 0, width_, height_);
  glClearColor(background_.x(), background_.y(), background_.z(), 1.f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glUseProgram(l.program);
  glUniformMatrix4fv(l.u_view_proj, 1, GL_FALSE, g.view_proj.data());
  glUniformMatrix4fv(l.u_light_view_proj, 1, GL_FALSE, lvp.data());
  glUniform3fv(l.u_light_dir, 1, g.light_dir.data());
  glUniform1f(l.u_light, g.light);
  glUniform3fv(l.u_eye, 1, g.eye.data());
  glUniform1i(l.u_texture, 0);
  glUniform1i(l.u_shadow_map, 1);
  glUniform1f(l.u_shadow_texel, 1.0f / kShadowMapSize);
  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_2D, g.shadow_map);
  glActiveTexture(GL_TEXTURE0);
  g.draw_lit(items, {l.u_model, l.u_normal, l.u_color, l.u_has_texture, l.u_ambient, l.u_specular, l.u_shininess});
}

cv::Mat GlRenderer::read_back(int channels) {
  Impl& g = *impl_;
  if (g.samples > 1) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, g.fbo_ms);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, g.fbo);
    glBlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  }
  glBindFramebuffer(GL_READ_FRAMEBUFFER, g.fbo);
  // RGBA, the renderbuffer's own order: llvmpipe copies it out as it is
  // (another order would be swizzled on the way); OpenCV converts from there.
  g.readback.create(height_, width_, CV_8UC4);
  cv::Mat out;
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, g.readback.data);
  cv::cvtColor(g.readback, out, channels == 1 ? cv::COLOR_RGBA2GRAY : cv::COLOR_RGBA2BGR);
  if (glGetError() != GL_NO_ERROR) throw RenderError("OpenGL error while rendering");
  return out;
}

// ---- primitives -------------------------------------------------------------

namespace {
void push_vertex(Mesh& m, const Eigen::Vector3f& p, const Eigen::Vector3f& n, float u, float v) {
  m.vertices.insert(m.vertices.end(), {p.x(), p.y(), p.z(), n.x(), n.y(), n.z(), u, v});
}
}  // namespace

Mesh make_box_mesh() {
  Mesh m;
  // Faces +x -x +y -y +z -z; atlas cell (col, row) of a 3 x 2 grid.
  const Eigen::Vector3f normals[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int f = 0; f < 6; ++f) {
    const Eigen::Vector3f n = normals[f];
    // Face axes (u right, v down in the texture) seen from outside.
    Eigen::Vector3f up = std::abs(n.z()) > 0.5f ? Eigen::Vector3f(1, 0, 0) : Eigen::Vector3f(0, 0, 1);
    if (n.z() < -0.5f) up = Eigen::Vector3f(-1, 0, 0);
    const Eigen::Vector3f right = up.cross(n);
    const Eigen::Vector3f c = 0.5f * n;
    const float u0 = static_cast<float>(f % 3) / 3.f, v0 = static_cast<float>(f / 3) / 2.f;
    const float du = 1.f / 3.f, dv = 0.5f;
    const uint32_t base = static_cast<uint32_t>(m.vertices.size() / 8);
    push_vertex(m, c - 0.5f * right + 0.5f * up, n, u0, v0);            // top-left
    push_vertex(m, c + 0.5f * right + 0.5f * up, n, u0 + du, v0);       // top-right
    push_vertex(m, c + 0.5f * right - 0.5f * up, n, u0 + du, v0 + dv);  // bottom-right
    push_vertex(m, c - 0.5f * right - 0.5f * up, n, u0, v0 + dv);       // bottom-left
    m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
  }
  return m;
}

Mesh make_cylinder_mesh(int segments) {
  Mesh m;
  for (int i = 0; i <= segments; ++i) {
    const float a = 2.f * static_cast<float>(M_PI) * static_cast<float>(i) / static_cast<float>(segments);
    const Eigen::Vector3f n(std::cos(a), std::sin(a), 0);
    push_vertex(m, Eigen::Vector3f(n.x(), n.y(), -0.5f), n, static_cast<float>(i) / static_cast<float>(segments), 1);
    push_vertex(m, Eigen::Vector3f(n.x(), n.y(), 0.5f), n, static_cast<float>(i) / static_cast<float>(segments), 0);
  }
  for (uint32_t i = 0; i < static_cast<uint32_t>(segments); ++i) {
    const uint32_t a = 2 * i, b = 2 * i + 1, c = 2 * i + 2, d = 2 * i + 3;
    m.indices.insert(m.indices.end(), {a, c, b, b, c, d});
  }
  for (int side = 0; side < 2; ++side) {
    const float z = side ? 0.5f : -0.5f;
    const Eigen::Vector3f n(0, 0, side ? 1.f : -1.f);
    const uint32_t centre = static_cast<uint32_t>(m.vertices.size() / 8);
    push_vertex(m, Eigen::Vector3f(0, 0, z), n, 0.5f, 0.5f);
    for (int i = 0; i <= segments; ++i) {
      const float a = 2.f * static_cast<float>(M_PI) * static_cast<float>(i) / static_cast<float>(segments);
      push_vertex(m, Eigen::Vector3f(std::cos(a), std::sin(a), z), n, 0.5f + 0.5f * std::cos(a), 0.5f + 0.5f * std::sin(a));
    }
    for (uint32_t i = 0; i < static_cast<uint32_t>(segments); ++i)
      m.indices.insert(m.indices.end(), {centre, centre + 1 + i, centre + 2 + i});
  }
  return m;
}

Mesh make_sphere_mesh(int rings, int segments) {
  Mesh m;
  for (int r = 0; r <= rings; ++r) {
    const float phi = static_cast<float>(M_PI) * static_cast<float>(r) / static_cast<float>(rings);
    for (int s = 0; s <= segments; ++s) {
      const float th = 2.f * static_cast<float>(M_PI) * static_cast<float>(s) / static_cast<float>(segments);
      const Eigen::Vector3f n(std::sin(phi) * std::cos(th), std::sin(phi) * std::sin(th), std::cos(phi));
      push_vertex(m, n, n, static_cast<float>(s) / static_cast<float>(segments), static_cast<float>(r) / static_cast<float>(rings));
    }
  }
  const uint32_t w = static_cast<uint32_t>(segments + 1);
  for (uint32_t r = 0; r < static_cast<uint32_t>(rings); ++r)
    for (uint32_t s = 0; s < static_cast<uint32_t>(segments); ++s) {
      const uint32_t a = r * w + s, b = a + w;
      m.indices.insert(m.indices.end(), {a, b, a + 1, a + 1, b, b + 1});
    }
  return m;
}

Mesh make_quad_mesh() {
  Mesh m;
  const Eigen::Vector3f n(0, 0, 1);
  // Texture top row at +x... image x (u) along +y? Keep it plain: u along +x, v along -y.
  push_vertex(m, Eigen::Vector3f(-0.5f, 0.5f, 0), n, 0, 0);
  push_vertex(m, Eigen::Vector3f(0.5f, 0.5f, 0), n, 1, 0);
  push_vertex(m, Eigen::Vector3f(0.5f, -0.5f, 0), n, 1, 1);
  push_vertex(m, Eigen::Vector3f(-0.5f, -0.5f, 0), n, 0, 1);
  m.indices = {0, 1, 2, 0, 2, 3};
  return m;
}

}  // namespace vsgrasp::sim
