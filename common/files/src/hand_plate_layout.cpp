#include "vsgrasp/files/hand_plate_layout.hpp"

#include <cmath>

#include "vsgrasp/files/config.hpp"

namespace vsgrasp {

std::vector<Eigen::Vector3d> HandPlateLayout::qr_corners() const {
  // Texture u runs along +x, v along -y (see the renderer's quad).
  const double h = qr_size / 2;
  return {{-h, h, 0}, {h, h, 0}, {h, -h, 0}, {-h, -h, 0}};
}

HandPlateLayout load_hand_plate_layout(const std::string& path) {
  const auto root = load_config(path);
  HandPlateLayout L;
  L.source = path;
  const ConfigNode& plate = root->child("plate");
  L.link = plate.get_string("link", L.link);
  const auto size = plate.get_doubles("size", 2);
  L.size_x = size[0];
  L.size_y = size[1];
  if (!(L.size_x > 0 && L.size_y > 0)) plate.child("size").fail("plate sides must be positive");
  const ConfigNode& r = root->child("roundels");
  L.outer_diameter = r.get_double("outer_diameter");
  L.inner_diameter = r.get_double("inner_diameter");
  if (!(L.inner_diameter > 0 && L.inner_diameter < L.outer_diameter))
    r.child("inner_diameter").fail("need 0 < inner_diameter < outer_diameter");
  const ConfigNode& c = r.child("centres");
  if (!c.is_sequence() || c.size() != 4) c.fail("expected a list of 4 centres");
  for (std::size_t i = 0; i < 4; ++i) {
    const auto p = c.at(i).as_doubles(2);
    L.centres.emplace_back(p[0], p[1]);
    if (std::abs(p[0]) + L.outer_diameter / 2 > L.size_x / 2 || std::abs(p[1]) + L.outer_diameter / 2 > L.size_y / 2)
      c.at(i).fail("roundel does not fit on the plate");
  }
  for (std::size_t i = 0; i < 4; ++i)
    for (std::size_t j = i + 1; j < 4; ++j)
      if ((L.centres[i] - L.centres[j]).norm() < L.outer_diameter)
        c.at(j).fail("roundels " + std::to_string(i) + " and " + std::to_string(j) + " overlap");
  if (root->has("qr")) {
    const ConfigNode& q = root->child("qr");
    L.qr_size = q.get_double("size", L.qr_size);
    L.qr_text = q.get_string("text", L.qr_text);
    if (!(L.qr_size > 0 && L.qr_size <= std::min(L.size_x, L.size_y))) q.child("size").fail("QR code must fit on the plate");
  }
  const ConfigNode& h = root->child("hand_frame");
  const auto t = h.get_doubles("translation", 3), rpy = h.get_doubles("rpy", 3);
  L.mMh.linear() = (Eigen::AngleAxisd(rpy[2], Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy[1], Eigen::Vector3d::UnitY()) *
                    Eigen::AngleAxisd(rpy[0], Eigen::Vector3d::UnitX()))
                       .toRotationMatrix();
  L.mMh.translation() = Eigen::Vector3d(t[0], t[1], t[2]);
  return L;
}

}  // namespace vsgrasp
