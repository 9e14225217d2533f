#include "vsgrasp/grasp_offset/grasp_offset.hpp"

#include <cctype>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <visp3/core/vpThetaUVector.h>
#include <visp3/core/vpTranslationVector.h>

#include "vsgrasp/files/config.hpp"
#include "vsgrasp/vision/pose_convert.hpp"

namespace vsgrasp::servo {

vpHomogeneousMatrix pose_from_t_thetau(const double t[3], const double tu[3]) {
  return vpHomogeneousMatrix(vpTranslationVector(t[0], t[1], t[2]), vpThetaUVector(tu[0], tu[1], tu[2]));
}

namespace {
vpHomogeneousMatrix read_pose(const ConfigNode& n) {
  if (!n.is_map()) n.fail("expected a map {t: [x, y, z], thetau: [ux, uy, uz]}");
  const auto t = n.get_doubles("t", 3);
  const auto tu = n.get_doubles("thetau", 3);
  for (double v : t)
    if (!std::isfinite(v) || std::abs(v) > 10) n.child("t").fail("translation must be finite and within 10 m");
  for (double v : tu)
    if (!std::isfinite(v)) n.child("thetau").fail("theta-u must be finite");
  if (std::sqrt(tu[0] * tu[0] + tu[1] * tu[1] + tu[2] * tu[2]) > M_PI + 1e-6)
    n.child("thetau").fail("theta-u angle must be at most pi");
  return pose_from_t_thetau(t.data(), tu.data());
}

void write_pose(std::ostream& os, const char* key, const vpHomogeneousMatrix& M, const char* comment) {
  const vpTranslationVector t = M.getTranslationVector();
  const vpThetaUVector tu(M.getRotationMatrix());
  os << key << ": {t: [" << t[0] << ", " << t[1] << ", " << t[2] << "], thetau: [" << tu[0] << ", " << tu[1] << ", "
     << tu[2] << "]}  # " << comment << "\n";
}

vpHomogeneousMatrix rz(double a) {
  return vpHomogeneousMatrix(vpTranslationVector(0, 0, 0), vpThetaUVector(0, 0, a));
}
}  // namespace

GraspOffset load_grasp_offset(const std::string& path) {
  const auto root = load_config(path);
  if (!root->is_map()) root->fail("expected a map with oMh, cMdBox and head");
  for (const auto& k : root->keys())
    if (k != "oMh" && k != "cMdBox" && k != "head" && k != "arm" && k != "symmetry_order" && k != "taught")
      root->child(k).fail("unknown key (expected oMh, cMdBox, head, arm, symmetry_order, taught)");
  GraspOffset g;
  g.oMh_star = read_pose(root->child("oMh"));
  g.cMdBox = read_pose(root->child("cMdBox"));
  const ConfigNode& head = root->child("head");
  g.head_yaw = head.get_double("HeadYaw");
  g.head_pitch = head.get_double("HeadPitch");
  if (!std::isfinite(g.head_yaw) || !std::isfinite(g.head_pitch) || std::abs(g.head_yaw) > 2.1 ||
      std::abs(g.head_pitch) > 0.8)
    head.fail("head angles must be finite and within the head's limits");
  g.symmetry_order = root->get_int("symmetry_order", 1);
  if (g.symmetry_order < 0 || g.symmetry_order > 8)
    root->child("symmetry_order").fail("must be 0 (any rotation about z) or 1..8");
  g.taught = root->get_string("taught", "");
  if (root->has("arm")) {
    g.arm_taught = root->get_doubles("arm", 5);
    for (double v : g.arm_taught)
      if (!std::isfinite(v) || std::abs(v) > 2.1) root->child("arm").fail("arm joints must be finite, within +-2.1 rad");
  }
  return g;
}

void save_grasp_offset(const GraspOffset& g, const std::string& path) {
  std::ostringstream os;
  os << std::setprecision(10);
  os << "# vsgrasp taught grasp (written by vsgrasp-servo's teach mode; see processes/README.md)\n";
  write_pose(os, "oMh", g.oMh_star, "desired hand pose in the object frame (m, rad)");
  write_pose(os, "cMdBox", g.cMdBox, "desired object pose in the camera at the head angles below");
  os << "head: {HeadYaw: " << g.head_yaw << ", HeadPitch: " << g.head_pitch << "}\n";
  if (g.arm_taught.size() == 5)
    os << "arm: [" << g.arm_taught[0] << ", " << g.arm_taught[1] << ", " << g.arm_taught[2] << ", " << g.arm_taught[3]
       << ", " << g.arm_taught[4] << "]  # arm joints at the teach (reported)\n";
  os << "symmetry_order: " << g.symmetry_order << "\n";
  // A YAML double-quoted scalar: backslash, quote and control characters
  // escaped, so that any text loads back as it was.
  std::string taught;
  for (const char c : g.taught) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      taught += '\\';
      taught += c;
    } else if (u < 0x20 || u == 0x7f) {
      char hex[5];
      std::snprintf(hex, sizeof hex, "\\x%02x", u);
      taught += hex;
    } else {
      taught += c;
    }
  }
  os << "taught: \"" << taught << "\"\n";
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp);
    if (!f) throw std::runtime_error("cannot write " + tmp);
    f << os.str();
    if (!f.good()) throw std::runtime_error("cannot write " + tmp);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw std::runtime_error("cannot rename " + tmp + " to " + path);
}

namespace {
// Rotation angle a about the object's z axis that minimises the rotation
// distance between A Rz(a) B and C: sampled, then refined.
double best_z_rotation(const vpHomogeneousMatrix& A, const vpHomogeneousMatrix& B, const vpHomogeneousMatrix& C, int n) {
  auto cost = [&](double a) { return rotation_distance(A * rz(a) * B, C); };
  const int k_max = n > 0 ? n : 72;
  double best = 0, best_d = INFINITY;
  for (int k = 0; k < k_max; ++k) {
    const double a = 2 * M_PI * k / k_max;
    const double d = cost(a);
    if (d < best_d) {
      best_d = d;
      best = a;
    }
  }
  if (n == 0) {  // continuous: golden-section search around the best sample
    double lo = best - 2 * M_PI / k_max, hi = best + 2 * M_PI / k_max;
    for (int i = 0; i < 40; ++i) {
      const double m1 = hi - (hi - lo) * 0.618, m2 = lo + (hi - lo) * 0.618;
      if (cost(m1) < cost(m2)) hi = m2;
      else lo = m1;
    }
    best = 0.5 * (lo + hi);
  }
  return best;
}
}  // namespace

vpHomogeneousMatrix closest_symmetric_offset(const vpHomogeneousMatrix& oMh_star, int n, const vpHomogeneousMatrix& cMo,
                                            const vpHomogeneousMatrix& cMh_reference) {
  if (n == 1) return oMh_star;
  return rz(best_z_rotation(cMo, oMh_star, cMh_reference, n)) * oMh_star;
}

vpHomogeneousMatrix closest_symmetric_object_pose(const vpHomogeneousMatrix& desired, int n,
                                                 const vpHomogeneousMatrix& measured) {
  if (n == 1) return desired;
  return desired * rz(best_z_rotation(desired, vpHomogeneousMatrix(), measured, n));
}

std::string teach_file_problem(const std::string& name) {
  if (name.empty()) return "teach_file is empty";
  if (name.size() > 64) return "teach_file is longer than 64 characters";
  if (name.front() == '.') return "teach_file '" + name + "' starts with '.'";
  for (char ch : name)
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' || ch == '.'))
      return "teach_file '" + name + "' is not a bare file name (only letters, digits, '_', '-', '.')";
  if (name.size() < 6 || name.compare(name.size() - 5, 5, ".yaml") != 0)
    return "teach_file '" + name + "' does not end in .yaml";
  return "";
}

std::string teach_path(const std::string& configured_file, const std::string& name) {
  const std::size_t slash = configured_file.rfind('/');
  return slash == std::string::npos ? name : configured_file.substr(0, slash + 1) + name;
}

}  // namespace vsgrasp::servo
