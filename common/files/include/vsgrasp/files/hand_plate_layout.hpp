#pragma once
// The marker plate on the hand (models/hand_plate.yaml): plate size, the 4
// roundels (or the QR code) in the plate frame m, and mMh, the hand grasp
// frame in the plate frame. Read by the simulator (to draw it) and by the
// hand tracker (to find and identify it).
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace vsgrasp {

struct HandPlateLayout {
  std::string source;
  std::string link = "RHandPlate";
  double size_x = 0.058, size_y = 0.056;
  double outer_diameter = 0.01273, inner_diameter = 0.00522;
  std::vector<Eigen::Vector2d> centres;  // roundel centres in m (z = 0)
  double qr_size = 0.04;
  std::string qr_text = "vsgrasp hand";
  Eigen::Isometry3d mMh = Eigen::Isometry3d::Identity();

  // 3D centre of roundel i in the plate frame.
  Eigen::Vector3d centre3(std::size_t i) const { return {centres[i].x(), centres[i].y(), 0.0}; }
  // QR corners in the plate frame: top-left, top-right, bottom-right, bottom-left of the texture.
  std::vector<Eigen::Vector3d> qr_corners() const;
};

// Loads and checks the layout; throws ConfigError naming the file, key and problem.
HandPlateLayout load_hand_plate_layout(const std::string& path);

}  // namespace vsgrasp
