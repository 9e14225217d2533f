// vsgrasp-trials' object error during ARM_SERVO: every OBJECT_POSE of the
// stage against SIM_TRUTH at its image (objects/trial<K>.csv), TRACKING or
// not, and the pooled per-image median and 95th percentile of the summary.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "vsgrasp/trials/csv_reader.hpp"
#include "vsgrasp/trials/csv_writer.hpp"
#include "vsgrasp/trials/summary.hpp"
#include "vsgrasp/trials/trial_recorder.hpp"

using namespace vsgrasp;
using namespace vsgrasp::trials;
using S = servo_status_t;

namespace {

constexpr int64_t kSec = 1000000;

servo_status_t status(int64_t utime, int8_t state, const char* name) {
  servo_status_t m{};
  m.utime = utime;
  m.source_utime = utime;
  m.state = state;
  m.state_name = name;
  m.mode = "pbvs";
  m.min_joint_limit_margin = 0.5;
  return m;
}

pose_t pose(double x, double y, double z, double qw = 1, double qx = 0, double qy = 0, double qz = 0) {
  pose_t p{};
  p.translation[0] = x, p.translation[1] = y, p.translation[2] = z;
  p.quaternion[0] = qw, p.quaternion[1] = qx, p.quaternion[2] = qy, p.quaternion[3] = qz;
  return p;
}

// The camera at (0, 0, 1) in the world turned 90 deg about z, the box at
// (0.1, 0.5, 1.2), the hand 8 cm above it: cMo's translation is
// Rz(90)^T (0.1, 0.5, 0.2) = (0.5, -0.1, 0.2), its rotation Rz(-90).
sim_truth_t truth(int64_t frame) {
  sim_truth_t m{};
  m.utime = frame + 5000;
  m.frame_utime = frame;
  const double h = std::sqrt(0.5);
  m.wMc = pose(0, 0, 1, h, 0, 0, h);
  m.wMo = pose(0.1, 0.5, 1.2);
  m.wMh = pose(0.1, 0.5, 1.28);
  m.num_joints = 0;
  m.ncontacts = 0;
  return m;
}

tracked_pose_t object(int64_t frame, int8_t status, const pose_t& cMo, const std::string& reason = "") {
  tracked_pose_t m{};
  m.utime = frame + 30000;
  m.source_utime = frame;
  m.status = status;
  m.reason = reason;
  m.parent_frame = "c";
  m.child_frame = "o";
  m.pose = cMo;
  m.nfeatures = 120;
  m.reprojection_error = 12.5;
  return m;
}

TEST(TrialRecorderObjectError, EachArmServoPoseAgainstTheTruthOfItsImage) {
  TrialSpec spec;
  spec.group = "pbvs";
  spec.mode = "pbvs";
  spec.index = 3;
  TrialRecorder r(spec, RecorderLimits{});
  r.start(100 * kSec);
  int64_t t = 100 * kSec;
  const double h = std::sqrt(0.5);
  const int8_t TRACKING = tracked_pose_t::STATUS_TRACKING, LOST = tracked_pose_t::STATUS_LOST;
  // Before ARM_SERVO: not recorded.
  r.on_servo_status(status(t, S::STATE_BASE_APPROACH, "BASE_APPROACH"));
  r.on_sim_truth(truth(t));
  r.on_object_pose(object(t, TRACKING, pose(0.5, -0.1, 0.2, h, 0, 0, -h)));
  t += 66667;
  r.on_servo_status(status(t, S::STATE_ARM_SERVO, "ARM_SERVO"));
  // Exact, then 3 mm off along z and turned 2 degrees more about z, then LOST.
  const int64_t t_exact = t;
  r.on_sim_truth(truth(t));
  r.on_object_pose(object(t, TRACKING, pose(0.5, -0.1, 0.2, h, 0, 0, -h)));
  t += 66667;
  r.on_sim_truth(truth(t));
  const double a = (-90.0 - 2.0) * M_PI / 180.0;
  r.on_object_pose(object(t, TRACKING, pose(0.5, -0.1, 0.203, std::cos(a / 2), 0, 0, std::sin(a / 2))));
  t += 66667;
  r.on_sim_truth(truth(t));
  r.on_object_pose(object(t, LOST, pose(0, 0, 0), "occluded by the hand: 12% of the box outside its silhouette"));
  // A TRACKING pose whose image has no truth within 50 ms: a row, no error.
  t += 66667;
  r.on_object_pose(object(t + 200000, TRACKING, pose(0.5, -0.1, 0.2, h, 0, 0, -h)));

  const TrialRecord& rec = r.record();
  ASSERT_EQ(rec.object_samples.size(), 4u);
  EXPECT_NEAR(rec.object_samples[0].t, (t_exact - 100 * kSec) * 1e-6, 1e-9);
  EXPECT_NEAR(rec.object_samples[0].error, 0.0, 1e-9);
  EXPECT_NEAR(rec.object_samples[0].rotation_error, 0.0, 1e-6);
  EXPECT_NEAR(rec.object_samples[0].hand_distance, 0.08, 1e-9);
  EXPECT_NEAR(rec.object_samples[1].error, 0.003, 1e-9);
  EXPECT_NEAR(rec.object_samples[1].error_xyz[2], 0.003, 1e-9);  // depth
  EXPECT_NEAR(rec.object_samples[1].error_xyz[0], 0.0, 1e-9);
  EXPECT_NEAR(rec.object_samples[1].rotation_error * 180 / M_PI, 2.0, 1e-6);
  EXPECT_EQ(rec.object_samples[2].status, LOST);
  EXPECT_TRUE(std::isnan(rec.object_samples[2].error));
  EXPECT_TRUE(std::isnan(rec.object_samples[3].error));
  EXPECT_EQ(rec.object_not_tracking, 1);
  ASSERT_EQ(rec.object_errors.size(), 2u);

  // The per-image CSV, as the results page reads it back.
  std::ostringstream os;
  write_objects_csv(os, rec);
  std::istringstream is(os.str());
  const auto rows = read_csv(is);
  ASSERT_EQ(rows.size(), 4u);
  for (const char* c : {"t_s", "error_mm", "rot_deg", "ez_mm", "state", "hand_distance_m", "reason"})
    EXPECT_EQ(rows[0].count(c), 1u) << c;
  EXPECT_NEAR(std::stod(rows[1].at("error_mm")), 3.0, 1e-6);
  EXPECT_NEAR(std::stod(rows[1].at("rot_deg")), 2.0, 1e-5);
  EXPECT_EQ(rows[2].at("state"), "0");
  EXPECT_EQ(rows[2].at("error_mm"), "");
  EXPECT_NE(rows[2].at("reason").find("occluded by the hand"), std::string::npos);
}

TEST(TrialRecorderObjectError, TheSummaryPoolsEveryImageOfTheCampaign) {
  // Two trials: one with nine 1 mm images, one with one 30 mm image. Each
  // trial's median says 1 and 30; pooled per image, the median is 1 mm and
  // the 95th percentile 30 mm.
  TrialRecord a, b;
  a.spec.group = b.spec.group = "pbvs";
  a.object_errors.assign(9, 0.001);
  b.object_errors = {0.030};
  b.object_not_tracking = 4;
  const std::vector<GroupSummary> groups = summarise({a, b});
  ASSERT_EQ(groups.size(), 1u);
  ASSERT_EQ(groups[0].object_errors_mm.size(), 10u);
  EXPECT_DOUBLE_EQ(percentile_of(groups[0].object_errors_mm, 0.5), 1.0);
  EXPECT_DOUBLE_EQ(percentile_of(groups[0].object_errors_mm, 0.95), 30.0);
  const std::string line = object_error_line(groups[0]);
  EXPECT_NE(line.find("median 1.0 mm, 95th percentile 30.0 mm over 10 TRACKING images (4 not TRACKING)"),
            std::string::npos)
      << line;
}

}  // namespace
