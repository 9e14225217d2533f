// The markerless hand tracker: the hand's CAD model made from the URDF
// (models/hand.cao, vsgrasp-make-hand-model), the joints' prediction of the
// hand, and the model-based detector on simulator renders of the hand with no
// plate, started from a prediction put off as the calibration puts it.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <opencv2/imgproc.hpp>
#include <random>
#include <sstream>

#include "support/test_support.hpp"
#include "vsgrasp/files/hand_plate_layout.hpp"
#include "vsgrasp/hand_tracker/fused_hand_detector.hpp"
#include "vsgrasp/hand_tracker/hand_cad_model.hpp"
#include "vsgrasp/hand_tracker/hand_edge_search.hpp"
#include "vsgrasp/hand_tracker/hand_pose_prediction.hpp"
#include "vsgrasp/hand_tracker/mbt_hand_detector.hpp"
#include "vsgrasp/robot_model/robot_model.hpp"
#include "vsgrasp/sim_app/simulator.hpp"
#include "vsgrasp/sim_render/look_at.hpp"
#include "vsgrasp/vision/pose_convert.hpp"

using namespace vsgrasp;
using namespace vsgrasp::hand;
using namespace vsgrasp::test;

namespace {

std::string read_all(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::shared_ptr<const RobotModel> pepper() {
  static auto m = RobotModel::load(source_path("models/pepper.urdf"));
  return m;
}

vpHomogeneousMatrix vp_of(const Eigen::Isometry3d& T) { return to_vp(to_pose(T)); }

// The simulator's hand with no plate, the arm held out in front, and views of it.
struct HandScene {
  sim::Simulator sim{sim::options_for_models(source_path("models"), true), {}};
  camera_info_t info = sim::camera_info_of(sim::options_for_models(source_path("models"), true).camera_spec);
  Eigen::Isometry3d wMh, wMm;
  HandScene() {
    sim::Scenario s;
    s.start_joints = {{"RShoulderPitch", 0.35}, {"RShoulderRoll", -0.5}, {"RElbowYaw", 0.35}, {"RElbowRoll", 0.7}, {"RWristYaw", -0.25}};
    s.image_noise_sigma = 0;
    s.hand_plate = "none";
    sim.reset(s, 1);
    wMh = sim.world().link_pose("r_gripper");
    wMm = sim.world().link_pose("RHandPlate");
  }
  // A camera at distance d above the back of the hand, tilted by `tilt` towards the fingers.
  Eigen::Isometry3d camera(double d, double tilt, double side = 0) const {
    const Eigen::Vector3d n = wMm.linear().col(2), x = wMm.linear().col(0), y = wMm.linear().col(1);
    const Eigen::Vector3d eye = wMm.translation() + d * (std::cos(tilt) * n - std::sin(tilt) * x + side * y).normalized();
    return sim::look_at(eye, wMm.translation());
  }
  cv::Mat gray(const Eigen::Isometry3d& wMc) {
    cv::RNG rng(3);
    cv::Mat bgr = sim.renderer()->render(sim.world(), wMc, sim::ImageEffects(), rng), g;
    cv::cvtColor(bgr, g, cv::COLOR_BGR2GRAY);
    return g;
  }
  vpHomogeneousMatrix cMh(const Eigen::Isometry3d& wMc) const { return vp_of(wMc.inverse() * wMh); }
};

MbtHandParams params() {
  MbtHandParams p;
  p.model = source_path("models/hand.cao");
  p.config = source_path("models/hand.xml");
  return p;
}

// A prediction of cMh (tMc = identity) off the truth by t (m) along a fixed direction and r (rad) about a fixed axis.
HandPrediction predicted(const vpHomogeneousMatrix& truth, double t, double r) {
  HandPrediction p;
  const Eigen::Vector3d a = Eigen::Vector3d(1, -2, 0.5).normalized() * t, w = Eigen::Vector3d(0.3, 1, -0.4).normalized() * r;
  p.tMh = vpHomogeneousMatrix(vpTranslationVector(a.x(), a.y(), a.z()), vpThetaUVector(w.x(), w.y(), w.z())) * truth;
  return p;
}

// The message goes on the bus: its marker count matches its markers.
void encodes(const tracked_pose_t& m) {
  EXPECT_EQ(m.nmarkers, static_cast<int32_t>(m.markers.size())) << m.detector;
  if (m.nmarkers != static_cast<int32_t>(m.markers.size())) return;
  std::vector<uint8_t> buf(static_cast<std::size_t>(m.getEncodedSize()));
  EXPECT_EQ(m.encode(buf.data(), 0, static_cast<int>(buf.size())), static_cast<int>(buf.size()));
}

}  // namespace

TEST(HandMbtModel, TheCommittedModelIsTheToolsOutput) {
  const std::string out = ::testing::TempDir() + "/hand_model_check.cao";
  const std::string cmd = binary_path("vsgrasp-make-hand-model") + " --urdf " + source_path("models/pepper.urdf") + " --out " + out +
                          " 2>/dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const std::string made = read_all(out), kept = read_all(source_path("models/hand.cao"));
  ASSERT_FALSE(made.empty());
  // The header names the URDF by its source path: compare from the geometry on.
  const auto from = [](const std::string& s) { return s.substr(s.find("# 3D points")); };
  EXPECT_EQ(from(made), from(kept)) << "models/hand.cao is stale: run vsgrasp-make-hand-model --out models/hand.cao";
}

TEST(HandMbtModel, InTheHandFrameUnderThePlate) {
  // The palm box's top face is the plate's back: the plate frame m sits 1 mm
  // (its thickness) above it, and h is where hand_plate.yaml's mMh puts it.
  const HandCadModel m = make_hand_cad_model(*pepper());
  const HandPlateLayout L = load_hand_plate_layout(source_path("models/hand_plate.yaml"));
  const Eigen::Isometry3d hMm =
      pepper()->fixed_transform("r_wrist", "r_gripper").inverse() * pepper()->fixed_transform("r_wrist", "RHandPlate");
  EXPECT_LT((hMm.matrix() - L.mMh.inverse().matrix()).norm(), 1e-9) << "URDF and hand_plate.yaml disagree on mMh";
  double top = -1, xmin = 1, xmax = -1;
  for (const auto& p : m.points) {
    if (std::abs(p.y()) < 0.031) top = std::max(top, p.z());
    xmin = std::min(xmin, p.x());
    xmax = std::max(xmax, p.x());
  }
  EXPECT_NEAR(top, hMm.translation().z() - 0.001, 1e-6);  // the forearm (r 29 mm about z = 13 mm) reaches 42 mm: |y| > 29 mm too
  EXPECT_EQ(m.cylinders.size(), 2u);  // the wrist's and the forearm's
  EXPECT_EQ(m.faces.size(), 12u);     // the palm and the fingers' outline
  // The open fingers reach 140 mm past the wrist joint, 90 mm past h; the forearm 165 mm behind it.
  EXPECT_NEAR(xmax, 0.090, 0.002);
  EXPECT_NEAR(xmin, -0.165, 1e-6);
  // Every face's normal points out of its box (ViSP's order).
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    const auto& q = m.faces[f];
    Eigen::Vector3d c = Eigen::Vector3d::Zero(), box = Eigen::Vector3d::Zero();
    for (int i : q) c += m.points[i] / 4.0;
    const std::size_t first = (f / 6) * 6;
    for (std::size_t g = first; g < first + 6; ++g)
      for (int i : m.faces[g]) box += m.points[i] / 24.0;
    const Eigen::Vector3d n = (m.points[q[1]] - m.points[q[0]]).cross(m.points[q[2]] - m.points[q[1]]);
    EXPECT_GT(n.dot(c - box), 0) << "face " << f;
  }
  // The fingers closed are another model: the tool models the opening it is given.
  HandCadOptions closed;
  closed.opening = 0;
  double xmax_closed = -1;
  for (const auto& p : make_hand_cad_model(*pepper(), closed).points) xmax_closed = std::max(xmax_closed, p.x());
  EXPECT_LT(xmax_closed, xmax - 0.02);
}

TEST(HandMbtPrediction, IsTheNominalModelsHandInTheCamera) {
  HandPosePrediction pred(pepper());
  const Eigen::VectorXd head = (Eigen::VectorXd(2) << 0.1, 0.3).finished();
  const Eigen::VectorXd arm = (Eigen::VectorXd(5) << 0.35, -0.5, 0.35, 0.7, -0.25).finished();
  joint_state_t js;
  js.utime = 1000000;
  const std::vector<std::string> names = {"HeadYaw", "HeadPitch", "RShoulderPitch", "RShoulderRoll", "RElbowYaw", "RElbowRoll", "RWristYaw"};
  for (std::size_t i = 0; i < names.size(); ++i) {
    js.name.push_back(names[i]);
    js.position.push_back(i < 2 ? head[static_cast<Eigen::Index>(i)] : arm[static_cast<Eigen::Index>(i - 2)]);
    js.velocity.push_back(0);
    js.effort.push_back(0);
  }
  js.num_joints = static_cast<int32_t>(names.size());
  ASSERT_TRUE(pred.add(js));
  const Eigen::Isometry3d tMc = pepper()->chain("torso", "CameraBottom_optical_frame").fk(head);
  const Eigen::Isometry3d tMh = pepper()->chain("torso", "r_gripper").fk(arm);
  const auto p = pred.at(1000000 + 20000, 50000);
  ASSERT_TRUE(p.has_value());
  EXPECT_LT(translation_distance(p->cMh(), vp_of(tMc.inverse() * tMh)), 1e-9);
  EXPECT_FALSE(pred.at(1000000 + 80000, 50000).has_value()) << "a reading 80 ms away predicts nothing at 50 ms";
  // The reading nearest the image's time.
  js.utime = 1100000;
  js.position[0] = 0.2;
  ASSERT_TRUE(pred.add(js));
  EXPECT_EQ(pred.at(1040000, 100000)->utime, 1000000);
  EXPECT_EQ(pred.at(1060000, 100000)->utime, 1100000);
  // A reading without the arm is refused, with the joint named.
  joint_state_t bad = js;
  bad.name[4] = "LElbowYaw";
  std::string why;
  EXPECT_FALSE(pred.add(bad, &why));
  EXPECT_NE(why.find("RElbowYaw"), std::string::npos) << why;
}

TEST(HandMbtDetector, FindsTheHandWithoutMarkersFromAPredictionOffByTheCalibration) {
  HandScene scene;
  MbtHandDetector det(params());
  det.set_camera(scene.info);
  double worst_t = 0, worst_r = 0, sum_t = 0;
  int views = 0;
  for (double d : {0.3, 0.4})
    for (double tilt : {0.2, 0.5}) {
      const Eigen::Isometry3d wMc = scene.camera(d, tilt, 0.2);
      const vpHomogeneousMatrix truth = scene.cMh(wMc);
      det.reset();
      det.set_prediction(predicted(truth, 0.010, 2 * M_PI / 180));
      const tracked_pose_t m = det.process(scene.gray(wMc), 5);
      ASSERT_EQ(m.status, tracked_pose_t::STATUS_TRACKING) << m.reason << " d " << d << " tilt " << tilt;
      EXPECT_EQ(m.source_utime, 5);
      EXPECT_EQ(m.detector, "mbt");
      EXPECT_EQ(m.child_frame, "h");
      EXPECT_GT(m.nfeatures_edge, 20);
      const double dt = translation_distance(to_vp(m.pose), truth), dr = rotation_distance(to_vp(m.pose), truth);
      worst_t = std::max(worst_t, dt);
      worst_r = std::max(worst_r, dr);
      // Measured: up to 13 mm and 13 deg on these views, off to the side
      // (the tracker's own bias: processes/README.md), short of the 3 mm /
      // 2 deg target that the bench's median meets in orientation.
      EXPECT_LT(dt, 0.014) << "d " << d << " tilt " << tilt;
      EXPECT_LT(dr, 15 * M_PI / 180) << "d " << d << " tilt " << tilt;
      sum_t += dt;
      ++views;
    }
  EXPECT_LT(sum_t / views, 0.010) << "no nearer the hand than the prediction, on average";
  std::printf("mbt from 10 mm / 2 deg off, %d views at 0.3-0.4 m: worst %.2f mm, %.2f deg\n", views, worst_t * 1000,
              worst_r * 180 / M_PI);
}

TEST(HandMbtDetector, TracksTheHandAsTheCameraMovesAndCarriesThePoseByTheJoints) {
  HandScene scene;
  MbtHandDetector det(params());
  det.set_camera(scene.info);
  // The camera moves 4 mm a frame; the prediction (tMc the camera's motion)
  // moves with it, 1 cm off: the track follows from the last pose.
  for (int k = 0; k < 6; ++k) {
    Eigen::Isometry3d wMc = scene.camera(0.35, 0.3, 0.1);
    wMc.translation() += Eigen::Vector3d(0.004 * k, -0.002 * k, 0);
    const vpHomogeneousMatrix truth = scene.cMh(wMc);
    HandPrediction p = predicted(truth, 0.010, 2 * M_PI / 180);
    p.tMc = vp_of(wMc);  // torso = world here
    p.tMh = p.tMc * p.tMh;
    const tracked_pose_t m = [&] {
      det.set_prediction(p);
      return det.process(scene.gray(wMc), k);
    }();
    ASSERT_EQ(m.status, tracked_pose_t::STATUS_TRACKING) << "frame " << k << ": " << m.reason;
    EXPECT_LT(translation_distance(to_vp(m.pose), truth), 0.008) << "frame " << k;
    if (k > 0) EXPECT_EQ(det.iterations(), 1) << "frame " << k << ": tracked on, not started again";
  }
}

TEST(HandMbtDetector, LostWithAReason) {
  HandScene scene;
  MbtHandDetector det(params());
  const Eigen::Isometry3d wMc = scene.camera(0.35, 0.3);
  const cv::Mat img = scene.gray(wMc);
  tracked_pose_t m = det.process(img, 1);
  EXPECT_EQ(m.status, tracked_pose_t::STATUS_LOST);
  EXPECT_NE(m.reason.find("calibration"), std::string::npos) << m.reason;
  det.set_camera(scene.info);
  m = det.process(img, 2);
  EXPECT_EQ(m.status, tracked_pose_t::STATUS_LOST);
  EXPECT_NE(m.reason.find("ROBOT_STATE"), std::string::npos) << m.reason;
  // No hand where the joints put it: an empty view of the floor.
  Eigen::Isometry3d away = wMc;
  away.translation() += Eigen::Vector3d(0.0, 0.0, -0.25);
  det.set_prediction(predicted(scene.cMh(wMc), 0.01, 0.02));
  cv::Mat floor = scene.gray(sim::look_at(scene.wMm.translation() + Eigen::Vector3d(0.6, -0.8, 0.5),
                                          scene.wMm.translation() + Eigen::Vector3d(0.6, -0.8, -0.6)));
  m = det.process(floor, 3);
  EXPECT_EQ(m.status, tracked_pose_t::STATUS_LOST) << "a hand found on the bare floor";
  EXPECT_FALSE(m.reason.empty());
  EXPECT_FALSE(det.tracking());
  // A wrong-sized image.
  m = det.process(cv::Mat(100, 100, CV_8UC1, cv::Scalar(0)), 4);
  EXPECT_EQ(m.status, tracked_pose_t::STATUS_LOST);
  EXPECT_NE(m.reason.find("8-bit grey"), std::string::npos) << m.reason;
  // Missing files name themselves.
  MbtHandParams bad = params();
  bad.model = "/nonexistent/hand.cao";
  try {
    MbtHandDetector d2(bad);
    FAIL() << "a missing model was accepted";
  } catch (const MbtHandError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/hand.cao"), std::string::npos);
  }
}

TEST(HandMbtDetector, ConvergesFromAPredictionThreeCentimetresOff) {
  // The paper profile's calibration error: 30 mm and 4 deg. The coarse
  // edge-agreement search over that uncertainty, then ViSP's fine tracking.
  HandScene scene;
  MbtHandDetector det(params());
  det.set_camera(scene.info);
  int views = 0;
  for (double d : {0.3, 0.4})
    for (double tilt : {0.2, 0.5}) {
      const Eigen::Isometry3d wMc = scene.camera(d, tilt, 0.2);
      const vpHomogeneousMatrix truth = scene.cMh(wMc);
      det.reset();
      det.set_prediction(predicted(truth, 0.030, 4 * M_PI / 180));
      const tracked_pose_t m = det.process(scene.gray(wMc), 7);
      ASSERT_EQ(m.status, tracked_pose_t::STATUS_TRACKING) << m.reason << " d " << d << " tilt " << tilt;
      EXPECT_GT(det.hypotheses(), 1) << "the coarse search handed several starts to the fine tracker";
      EXPECT_GT(det.edge_agreement(), 0.3);
      // Measured: within 10 mm and 13 deg (the same views from 10 mm off give the same).
      EXPECT_LT(translation_distance(to_vp(m.pose), truth), 0.012) << "d " << d << " tilt " << tilt;
      EXPECT_LT(rotation_distance(to_vp(m.pose), truth), 15 * M_PI / 180) << "d " << d << " tilt " << tilt;
      ++views;
    }
  EXPECT_EQ(views, 4);
}

TEST(HandMbtEdgeSearch, ScoresTheTruePoseAboveShiftedOnes) {
  HandScene scene;
  HandEdgeSearch search(load_hand_edge_model(source_path("models/hand.cao")), HandEdgeSearchParams{});
  EXPECT_EQ(search.model().faces.size(), 12u);
  EXPECT_EQ(search.model().edges.size(), 24u);  // two boxes' edges, each once
  EXPECT_EQ(search.model().cylinders.size(), 2u);
  const Eigen::Isometry3d wMc = scene.camera(0.35, 0.3, 0.1);
  const vpHomogeneousMatrix truth = scene.cMh(wMc);
  vpCameraParameters cam(scene.info.K[0], scene.info.K[4], scene.info.K[2], scene.info.K[5]);
  search.set_image(scene.gray(wMc), cam);
  const double at_truth = search.score(truth);
  EXPECT_GT(at_truth, 0.4);
  for (double dx : {-0.015, 0.015}) {
    vpHomogeneousMatrix off = truth;
    off[0][3] += dx;
    EXPECT_LT(search.score(off), at_truth - 0.1) << "shifted " << dx * 1000 << " mm";
  }
  // The search from 30 mm off finds the hand within a few millimetres.
  vpHomogeneousMatrix start = truth;
  start[0][3] += 0.02;
  start[1][3] -= 0.022;
  const auto h = search.search(start);
  ASSERT_FALSE(h.empty());
  // The search climbs to the score's best: at least the truth's. Measured
  // 15 mm and 11 deg off with 0.70 against the truth's 0.62 (the score
  // prefers a turned pose on this view: the fine tracker's and the health
  // checks' work); 14 mm when the grid kept the prediction's orientation.
  EXPECT_GE(h.front().score, at_truth) << rotation_distance(h.front().cMh, truth) * 180 / M_PI << " deg off";
  EXPECT_LT(translation_distance(h.front().cMh, truth), 0.6 * translation_distance(start, truth))
      << "found score " << h.front().score << ", at the truth " << at_truth << ", "
      << rotation_distance(h.front().cMh, truth) * 180 / M_PI << " deg off";
  // A blank image agrees with nothing.
  search.set_image(cv::Mat(scene.info.height, scene.info.width, CV_8UC1, cv::Scalar(90)), cam);
  EXPECT_LT(search.score(truth), 0.01);
}

TEST(HandMbtEdgeSearch, RefineLeavesAPoseWithNoEdgesToGoOntoAlone) {
  HandScene scene;
  HandEdgeSearch search(load_hand_edge_model(source_path("models/hand.cao")), HandEdgeSearchParams{});
  vpCameraParameters cam(scene.info.K[0], scene.info.K[4], scene.info.K[2], scene.info.K[5]);
  const vpHomogeneousMatrix truth = scene.cMh(scene.camera(0.4, 0.3, 0.1));
  search.set_image(scene.gray(scene.camera(0.4, 0.3, 0.1)), cam);
  vpHomogeneousMatrix at = truth;
  const HandEdgeSearch::Refinement seen = search.refine(at);
  EXPECT_GT(seen.sites, 40);
  EXPECT_GT(seen.matched, 0.5) << "the model's edges at the truth lie on the image's";
  // A plain image: nothing to refine onto, the pose stays.
  search.set_image(cv::Mat(scene.info.height, scene.info.width, CV_8UC1, cv::Scalar(90)), cam);
  vpHomogeneousMatrix same = truth;
  const HandEdgeSearch::Refinement r = search.refine(same);
  EXPECT_FALSE(r.moved);
  EXPECT_EQ(r.matched, 0);
  EXPECT_LT(translation_distance(same, truth), 1e-12);
}

TEST(HandMbtDetector, TheSubPixelRefinementTurnsViSPsPoseNearerTheHand) {
  // ViSP's moving edges sit on whole pixels; the refinement interpolates the
  // image's edges between pixels. On the bench (two seeds, about 120 tracked
  // views each) it takes 0.4-0.5 deg off each view's orientation error (the
  // median of the pairs); the position gain is 1 mm on one seed and none on
  // the other (the model's edges put the hand 4-5 mm too far even at the
  // truth, processes/README.md). Here: 4 views, the orientation.
  HandScene scene;
  double sum_t[2] = {0, 0}, sum_r[2] = {0, 0};
  for (bool refine : {false, true}) {
    MbtHandParams p = params();
    p.refine = refine;
    MbtHandDetector det(p);
    det.set_camera(scene.info);
    for (double d : {0.3, 0.4})
      for (double tilt : {0.2, 0.5}) {
        const Eigen::Isometry3d wMc = scene.camera(d, tilt, 0.2);
        const vpHomogeneousMatrix truth = scene.cMh(wMc);
        det.reset();
        det.set_prediction(predicted(truth, 0.010, 2 * M_PI / 180));
        const tracked_pose_t m = det.process(scene.gray(wMc), 5);
        ASSERT_EQ(m.status, tracked_pose_t::STATUS_TRACKING) << m.reason;
        if (refine) {
          EXPECT_GT(det.refinement().sites, 40);
          EXPECT_GT(det.refinement().matched, 0.3) << "d " << d << " tilt " << tilt;
        } else {
          EXPECT_EQ(det.refinement().sites, 0);
        }
        sum_t[refine] += translation_distance(to_vp(m.pose), truth);
        sum_r[refine] += rotation_distance(to_vp(m.pose), truth);
      }
  }
  std::printf("mean error on 4 views: %.2f mm %.2f deg without the refinement, %.2f mm %.2f deg with\n", sum_t[0] / 4 * 1000,
              sum_r[0] / 4 * 180 / M_PI, sum_t[1] / 4 * 1000, sum_r[1] / 4 * 180 / M_PI);
  EXPECT_LT(sum_r[1], sum_r[0]);
  EXPECT_LT(sum_t[1], sum_t[0] + 4 * 0.001) << "no more than 1 mm farther on average";
}

TEST(HandMbtDetector, ABarAcrossTheBackOfTheHandHidesPartOfItNotAllOfIt) {
  // A dark bar (a cable, a finger of the other hand) across the back: the
  // face is plain where it is not hidden. Without that rule it is LOST as
  // "not plain", as the floor's tiles are.
  HandScene scene;
  const Eigen::Isometry3d wMc = scene.camera(0.35, 0.3, 0.1);
  const vpHomogeneousMatrix truth = scene.cMh(wMc);
  cv::Mat img = scene.gray(wMc);
  const Eigen::Vector3d back = wMc.inverse() * scene.wMm.translation();
  const double u = scene.info.K[0] * back.x() / back.z() + scene.info.K[2];
  cv::rectangle(img, cv::Rect(static_cast<int>(u) - 4, 0, 18, img.rows), cv::Scalar(40), cv::FILLED);
  for (double fraction : {0.6, 1.0}) {
    MbtHandParams p = params();
    p.min_back_plain_fraction = fraction;
    MbtHandDetector det(p);
    det.set_camera(scene.info);
    det.set_prediction(predicted(truth, 0.010, 2 * M_PI / 180));
    const tracked_pose_t m = det.process(img, 9);
    if (fraction < 1) {
      ASSERT_EQ(m.status, tracked_pose_t::STATUS_TRACKING) << m.reason;
      EXPECT_LT(translation_distance(to_vp(m.pose), truth), 0.008);
    } else {
      EXPECT_EQ(m.status, tracked_pose_t::STATUS_LOST);
      EXPECT_NE(m.reason.find("not plain"), std::string::npos) << m.reason;
    }
  }
}

TEST(HandFused, RoundelsWhenAllFourAreSeenTheModelOtherwiseAndTheyAgree) {
  HandScene scene;
  const HandPlateLayout layout = load_hand_plate_layout(source_path("models/hand_plate.yaml"));
  // The model on the plated hand differs from the roundels by 5 mm and 6.4
  // deg at worst here (the plate's own edges): agreement is checked at wider bounds.
  FusedHandParams fp;
  fp.agree_m = 0.03;
  fp.agree_deg = 15;
  FusedHandDetector fused(layout, HandTrackerParams{}, params(), fp);
  fused.set_camera(scene.info);
  scene.sim.renderer()->set_plate_kind("roundel");
  // The roundels: the pose is theirs; from the second frame the model-based
  // tracker, seeded by them, is compared with them.
  for (int k = 0; k < 3; ++k) {
    Eigen::Isometry3d wMc = scene.camera(0.35, 0.25, 0.1);
    wMc.translation() += Eigen::Vector3d(0.002 * k, 0, 0);
    const vpHomogeneousMatrix truth = scene.cMh(wMc);
    fused.set_prediction(predicted(truth, 0.02, 0.03));
    const tracked_pose_t m = fused.process(scene.gray(wMc), k);
    ASSERT_EQ(m.status, tracked_pose_t::STATUS_TRACKING) << "frame " << k << ": " << m.reason;
    EXPECT_EQ(m.detector, "fused:roundel");
    EXPECT_LT(translation_distance(to_vp(m.pose), truth), 0.005);
  }
  EXPECT_EQ(fused.counts().by_roundel, 3u);
  EXPECT_EQ(fused.counts().compared, 2u) << "the model-based tracker on the seeded frames";
  EXPECT_EQ(fused.counts().disagreed, 0u) << "worst " << fused.counts().worst_m * 1000 << " mm, " << fused.counts().worst_deg << " deg";
  ASSERT_TRUE(fused.last_difference().has_value());
  std::printf("fused: roundels and mbt %.1f mm, %.1f deg apart at worst\n", fused.counts().worst_m * 1000, fused.counts().worst_deg);
  // The plate gone (no roundels): the model-based tracker carries on.
  scene.sim.renderer()->set_plate_kind("none");
  Eigen::Isometry3d wMc = scene.camera(0.35, 0.25, 0.1);
  wMc.translation() += Eigen::Vector3d(0.006, 0, 0);
  const vpHomogeneousMatrix truth = scene.cMh(wMc);
  fused.set_prediction(predicted(truth, 0.02, 0.03));
  const tracked_pose_t m = fused.process(scene.gray(wMc), 3);
  ASSERT_EQ(m.status, tracked_pose_t::STATUS_TRACKING) << m.reason;
  EXPECT_EQ(m.detector, "fused:mbt");
  EXPECT_LT(translation_distance(to_vp(m.pose), truth), 0.010);
  encodes(m);
  EXPECT_EQ(fused.counts().by_mbt, 1u);
  // Nothing to see: LOST, with both reasons.
  fused.reset();
  const tracked_pose_t lost = fused.process(cv::Mat(scene.info.height, scene.info.width, CV_8UC1, cv::Scalar(90)), 4);
  EXPECT_EQ(lost.status, tracked_pose_t::STATUS_LOST);
  EXPECT_NE(lost.reason.find("roundels: "), std::string::npos) << lost.reason;
  EXPECT_NE(lost.reason.find("model-based: "), std::string::npos) << lost.reason;
  encodes(lost);
  // A plate with roundels hidden: the ones still seen travel with the
  // model-based pose (the hand tracker crashed encoding a count without them).
  scene.sim.renderer()->set_plate_kind("roundel");
  const Eigen::Isometry3d near = scene.camera(0.35, 0.25, 0.1);
  cv::Mat partly = scene.gray(near);
  cv::rectangle(partly, cv::Rect(0, 0, partly.cols / 2, partly.rows), cv::Scalar(90), cv::FILLED);
  fused.reset();
  fused.set_prediction(predicted(scene.cMh(near), 0.02, 0.03));
  encodes(fused.process(partly, 5));
}
