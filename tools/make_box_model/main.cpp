// vsgrasp-make-box-model: writes the object's CAD model (ViSP .cao), its
// .init points and its texture atlas for a box of the given size. The
// simulator draws the box with this texture; the object tracker tracks it
// with this model. Deterministic: the same size and seed give the same files.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

namespace {

// One face cell of the 3 x 2 atlas (faces +x -x +y / -y +z -z), drawn with
// a face-specific colour scheme, a big label, text lines and random shapes so
// that keypoints and KLT features find texture everywhere.
void draw_face(cv::Mat cell, int face, std::mt19937& rng) {
  static const cv::Scalar bg[6] = {{40, 90, 200}, {200, 120, 30}, {60, 170, 60}, {150, 40, 150}, {30, 160, 200}, {90, 90, 90}};
  cell.setTo(bg[face]);
  std::uniform_int_distribution<int> ux(0, cell.cols - 1), uy(0, cell.rows - 1), uc(0, 255), ur(6, cell.cols / 5), dark(0, 50),
      light(190, 255);
  std::bernoulli_distribution coin(0.5);
  for (int i = 0; i < 70; ++i) {
    // Dark or light shapes, so that the texture keeps its contrast in grey
    // (the trackers work on grey images): keypoints and KLT need it.
    const bool d = coin(rng);
    const cv::Scalar c(d ? dark(rng) : light(rng), d ? dark(rng) : light(rng), d ? dark(rng) : light(rng));
    const cv::Point p(ux(rng), uy(rng));
    switch (i % 4) {
      case 0: cv::circle(cell, p, ur(rng), c, cv::FILLED, cv::LINE_AA); break;
      case 1: cv::rectangle(cell, p, p + cv::Point(ur(rng), ur(rng)), c, cv::FILLED, cv::LINE_AA); break;
      case 2: cv::line(cell, p, cv::Point(ux(rng), uy(rng)), c, 3, cv::LINE_AA); break;
      default: {
        std::vector<cv::Point> tri = {p, p + cv::Point(ur(rng), 0), p + cv::Point(0, ur(rng))};
        cv::fillConvexPoly(cell, tri, c, cv::LINE_AA);
      }
    }
  }
  static const char* labels[6] = {"X+", "X-", "Y+", "Y-", "TOP", "BOT"};
  const double scale = cell.cols / 90.0;
  cv::putText(cell, labels[face], cv::Point(cell.cols / 10, cell.rows / 4), cv::FONT_HERSHEY_DUPLEX, scale,
              cv::Scalar(255, 255, 255), std::max(2, cell.cols / 40), cv::LINE_AA);
  for (int line = 0; line < 6; ++line)
    cv::putText(cell, "vsgrasp " + std::to_string(face * 7 + line), cv::Point(cell.cols / 12, cell.rows / 3 + line * cell.rows / 10),
                cv::FONT_HERSHEY_SIMPLEX, scale * 0.35, cv::Scalar(255 - 40 * line, 240, 40 * line), 2, cv::LINE_AA);
  cv::rectangle(cell, cv::Rect(0, 0, cell.cols, cell.rows), cv::Scalar(20, 20, 20), std::max(2, cell.cols / 60));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("Write the box CAD model (.cao, .init) and texture atlas");
  std::vector<double> size = {0.043, 0.043, 0.141};
  std::string out = "models";
  int cell = 256;
  unsigned seed = 20240601;
  app.add_option("--size", size, "box sides x y z (m)")->expected(3)->delimiter(',');
  app.add_option("--out-dir", out, "output folder");
  app.add_option("--cell", cell, "texture pixels per atlas cell width (height is 3x)");
  app.add_option("--seed", seed);
  CLI11_PARSE(app, argc, argv);
  if (size.size() != 3 || size[0] <= 0 || size[1] <= 0 || size[2] <= 0) {
    std::fprintf(stderr, "--size needs 3 positive numbers\n");
    return 2;
  }
  const double hx = size[0] / 2, hy = size[1] / 2, hz = size[2] / 2;

  // Object frame o: box centre, z along the long side (up when standing).
  const double P[8][3] = {{-hx, -hy, -hz}, {hx, -hy, -hz}, {hx, hy, -hz}, {-hx, hy, -hz},
                          {-hx, -hy, hz},  {hx, -hy, hz},  {hx, hy, hz},  {-hx, hy, hz}};
  // Faces with outward normals by the right-hand rule, as ViSP expects.
  const int F[6][4] = {{1, 2, 6, 5}, {0, 4, 7, 3}, {2, 3, 7, 6}, {0, 1, 5, 4}, {4, 5, 6, 7}, {0, 3, 2, 1}};
  std::ofstream cao(out + "/box.cao");
  cao << "V1\n# vsgrasp box: " << size[0] << " x " << size[1] << " x " << size[2]
      << " m, frame at the centre, z along the long side\n# 3D points\n8\n";
  for (const auto& p : P) cao << p[0] << " " << p[1] << " " << p[2] << "\n";
  cao << "# 3D lines\n0\n# Faces from 3D lines\n0\n# Faces from 3D points\n6\n";
  for (const auto& f : F) cao << "4 " << f[0] << " " << f[1] << " " << f[2] << " " << f[3] << "\n";
  cao << "# 3D cylinders\n0\n# 3D circles\n0\n";
  std::ofstream init(out + "/box.init");
  init << "4\n";
  for (int i : {4, 5, 6, 1}) init << P[i][0] << " " << P[i][1] << " " << P[i][2] << "\n";

  std::mt19937 rng(seed);
  cv::Mat atlas(2 * 3 * cell, 3 * cell, CV_8UC3);
  for (int f = 0; f < 6; ++f) draw_face(atlas(cv::Rect((f % 3) * cell, (f / 3) * 3 * cell, cell, 3 * cell)), f, rng);
  if (!cv::imwrite(out + "/box_texture.png", atlas)) {
    std::fprintf(stderr, "cannot write %s/box_texture.png\n", out.c_str());
    return 2;
  }
  std::printf("wrote %s/box.cao, box.init, box_texture.png (%dx%d)\n", out.c_str(), atlas.cols, atlas.rows);
  return 0;
}
