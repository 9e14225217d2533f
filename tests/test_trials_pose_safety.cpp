// vsgrasp-trials' count of commands computed from a LOST object pose (a
// SERVO_STATUS of BASE_APPROACH or ARM_SERVO with a non-zero command whose
// image's OBJECT_POSE was not TRACKING) and of HOLD cycles on an object pose
// that contradicted the servo's followed one.
#include <gtest/gtest.h>

#include <sstream>

#include "vsgrasp/trials/csv_writer.hpp"
#include "vsgrasp/trials/summary.hpp"
#include "vsgrasp/trials/trial_recorder.hpp"

using namespace vsgrasp;
using namespace vsgrasp::trials;
using S = servo_status_t;

namespace {

constexpr int64_t kSec = 1000000;

servo_status_t cycle(int64_t image, int8_t state, const char* name, double velocity,
                     const std::string& reason = "") {
  servo_status_t m{};
  m.utime = image + 20000;
  m.source_utime = image;
  m.state = state;
  m.state_name = name;
  m.mode = "pbvs";
  m.transition_reason = reason;
  m.ncommand = 2;
  m.command_name = {"RElbowRoll", "base_vx"};
  m.command_velocity = {velocity, 0.0};
  m.min_joint_limit_margin = 0.5;
  return m;
}

tracked_pose_t object(int64_t image, int8_t status) {
  tracked_pose_t m{};
  m.utime = image + 10000;
  m.source_utime = image;
  m.parent_frame = "c";
  m.child_frame = "o";
  m.status = status;
  m.pose.quaternion[0] = 1;
  return m;
}

TEST(TrialRecorderPoseSafety, CommandsOnALostObjectPoseAndContradictedHoldsAreCounted) {
  TrialSpec spec;
  spec.group = "pbvs";
  spec.mode = "pbvs";
  TrialRecorder r(spec, RecorderLimits{});
  r.start(100 * kSec);
  int64_t t = 100 * kSec;
  auto image = [&](int8_t pose, int8_t state, const char* name, double v, const std::string& why = "") {
    t += 66667;
    r.on_object_pose(object(t, pose));
    r.on_servo_status(cycle(t, state, name, v, why));
  };
  const int8_t TRACKING = tracked_pose_t::STATUS_TRACKING, LOST = tracked_pose_t::STATUS_LOST;
  image(TRACKING, S::STATE_ACQUIRE, "ACQUIRE", 0.0);
  image(TRACKING, S::STATE_BASE_APPROACH, "BASE_APPROACH", 0.2);  // fine
  image(LOST, S::STATE_BASE_APPROACH, "BASE_APPROACH", 0.2);      // moved on a LOST pose
  image(LOST, S::STATE_HOLD, "HOLD", 0.0, "HOLD: object LOST");   // held: fine
  image(TRACKING, S::STATE_ARM_SERVO, "ARM_SERVO", 0.3);
  image(LOST, S::STATE_ARM_SERVO, "ARM_SERVO", 0.3);              // stage 2 on a LOST pose
  image(LOST, S::STATE_ARM_SERVO, "ARM_SERVO", 0.0);              // still: fine
  image(TRACKING, S::STATE_HOLD, "HOLD", 0.0, "HOLD: object pose contradicts the followed one: 40 mm");
  image(TRACKING, S::STATE_HOLD, "HOLD", 0.0, "HOLD: object pose contradicts the followed one: 41 mm");
  // A status whose image's OBJECT_POSE never came is not counted either way.
  t += 66667;
  r.on_servo_status(cycle(t, S::STATE_ARM_SERVO, "ARM_SERVO", 0.3));
  const TrialRecord& rec = r.record();
  EXPECT_EQ(rec.lost_pose_commands_base, 1);
  EXPECT_EQ(rec.lost_pose_commands_arm, 1);
  EXPECT_EQ(rec.contradicted_holds, 2);

  const std::vector<GroupSummary> groups = summarise({rec});
  ASSERT_EQ(groups.size(), 1u);
  EXPECT_NE(pose_safety_line(groups[0]).find("1 in BASE_APPROACH, 1 in ARM_SERVO"), std::string::npos)
      << pose_safety_line(groups[0]);
  std::ostringstream csv;
  write_trials_csv(csv, {rec});
  EXPECT_NE(csv.str().find("lost_pose_commands_base,lost_pose_commands_arm,contradicted_holds"), std::string::npos);
}

}  // namespace
