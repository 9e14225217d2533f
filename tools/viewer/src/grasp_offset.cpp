#include "vsgrasp/viewer/grasp_offset.hpp"

#include <cmath>
#include <filesystem>
#include <visp3/core/vpQuaternionVector.h>
#include <visp3/core/vpRotationMatrix.h>
#include <visp3/core/vpThetaUVector.h>

namespace vsgrasp::viewer {

namespace {

// Numbers of a node: a scalar list, a sequence, or a sequence of sequences.
std::vector<double> flat_numbers(const ConfigNode& n) {
  if (n.is_sequence()) {
    std::vector<double> out;
    for (std::size_t i = 0; i < n.size(); ++i) {
      const ConfigNode& item = n.at(i);
      if (item.is_sequence()) {
        const auto row = item.as_doubles();
        out.insert(out.end(), row.begin(), row.end());
      } else {
        out.push_back(item.as_double());
      }
    }
    return out;
  }
  return n.as_doubles();
}

const ConfigNode* first_child(const ConfigNode& n, std::initializer_list<const char*> keys) {
  if (!n.is_map()) return nullptr;
  for (const char* k : keys)
    if (n.has(k)) return &n.child(k);
  return nullptr;
}

vpRotationMatrix orthonormal(const ConfigNode& where, const std::vector<double>& r9) {
  vpRotationMatrix R;
  for (unsigned i = 0; i < 3; ++i)
    for (unsigned j = 0; j < 3; ++j) R[i][j] = r9[3 * i + j];
  // Accept rounding in a hand-written matrix, not a wrong one.
  vpMatrix RtR = R.t() * static_cast<vpMatrix>(R);
  for (unsigned i = 0; i < 3; ++i)
    for (unsigned j = 0; j < 3; ++j)
      if (std::abs(RtR[i][j] - (i == j ? 1.0 : 0.0)) > 1e-3) where.fail("the rotation part is not a rotation matrix");
  if (R.getCol(0).t() * static_cast<vpColVector>(vpColVector::crossProd(R.getCol(1), R.getCol(2))) < 0)
    where.fail("the rotation part is a reflection");
  return vpRotationMatrix(vpThetaUVector(R));  // re-orthonormalised through theta-u
}

vpRotationMatrix quaternion(const ConfigNode& where, const std::vector<double>& q) {
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (!(std::abs(n - 1) < 1e-2)) where.fail("the quaternion (w, x, y, z) is not of unit norm");
  return vpRotationMatrix(vpQuaternionVector(q[1] / n, q[2] / n, q[3] / n, q[0] / n));
}

vpHomogeneousMatrix from_matrix(const ConfigNode& where, const std::vector<double>& m) {
  if (m.size() == 12 || m.size() == 16) {
    if (m.size() == 16 && (std::abs(m[12]) > 1e-6 || std::abs(m[13]) > 1e-6 || std::abs(m[14]) > 1e-6 ||
                           std::abs(m[15] - 1) > 1e-6))
      where.fail("the last row of a 4x4 transform must be 0 0 0 1");
    const std::vector<double> r9 = {m[0], m[1], m[2], m[4], m[5], m[6], m[8], m[9], m[10]};
    return vpHomogeneousMatrix(vpTranslationVector(m[3], m[7], m[11]), orthonormal(where, r9));
  }
  if (m.size() == 6) return vpHomogeneousMatrix(m[0], m[1], m[2], m[3], m[4], m[5]);
  if (m.size() == 7) return vpHomogeneousMatrix(vpTranslationVector(m[0], m[1], m[2]), quaternion(where, {m[3], m[4], m[5], m[6]}));
  where.fail("expected a 4x4 matrix (16 numbers), 6 numbers (t, theta-u) or 7 (t, quaternion); got " +
             std::to_string(m.size()) + " numbers");
}

vpHomogeneousMatrix from_node(const ConfigNode& n) {
  if (!n.is_map()) return from_matrix(n, flat_numbers(n));
  if (const ConfigNode* m = first_child(n, {"matrix", "M", "data", "T", "transform"})) return from_matrix(*m, flat_numbers(*m));
  const ConfigNode* t = first_child(n, {"t", "translation", "position", "xyz", "p"});
  if (!t) n.fail("expected a translation (t: [x, y, z]) and a rotation (thetau: [a, b, c]), or a 4x4 matrix");
  const auto tv = t->as_doubles(3);
  vpRotationMatrix R;  // identity
  if (const ConfigNode* r = first_child(n, {"thetau", "theta_u", "tu", "thetaU"})) {
    const auto v = r->as_doubles(3);
    R = vpRotationMatrix(vpThetaUVector(v[0], v[1], v[2]));
  } else if (const ConfigNode* q = first_child(n, {"quaternion", "q", "quat"})) {
    R = quaternion(*q, q->as_doubles(4));
  } else if (const ConfigNode* rot = first_child(n, {"rotation", "R"})) {
    const auto v = flat_numbers(*rot);
    if (v.size() == 3)
      R = vpRotationMatrix(vpThetaUVector(v[0], v[1], v[2]));
    else if (v.size() == 9)
      R = orthonormal(*rot, v);
    else if (v.size() == 4)
      R = quaternion(*rot, v);
    else
      rot->fail("expected 3 (theta-u), 4 (quaternion w x y z) or 9 (matrix) numbers, got " + std::to_string(v.size()));
  }
  return vpHomogeneousMatrix(vpTranslationVector(tv[0], tv[1], tv[2]), R);
}

}  // namespace

vpHomogeneousMatrix grasp_offset_from_config(const ConfigNode& root) {
  if (const ConfigNode* n = first_child(root, {"oMh", "oMh*", "oMh_star", "oMhd", "oMdh", "grasp_offset", "offset"}))
    return from_node(*n);
  return from_node(root);
}

std::optional<vpHomogeneousMatrix> load_grasp_offset(const std::string& path) {
  std::error_code ec;
  if (path.empty() || !std::filesystem::exists(path, ec)) return std::nullopt;
  return grasp_offset_from_config(*load_config(path));
}

}  // namespace vsgrasp::viewer
