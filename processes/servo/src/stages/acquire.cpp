// ACQUIRE: the object must be TRACKING for acquire_frames images in a row.
//
// Until then, a step-and-dwell head search: the head looks in directions
// search_yaw_step apart at search_pitch, centre out (0, +step, -step,
// +2 step, ...) within search_yaw_min..max and the joint limits, and holds
// still at each until the tracker has answered search_dwell_images images
// captured there (the far-range detection needs a still image; its time per
// image and the camera's latency decide how long that takes), or
// search_dwell_timeout; an image on which the initialiser is on its way to a
// pose (found once, or verifying) does not count, so the head stays while it
// converges. After search_scans_before_base scans without the
// object, the base turns by search_base_turn and the scan starts again.
//
// Found, the head keeps looking at it; if it is further than
// acquire_turn_min_distance (near, it is where the taught pose wants it, off
// to the side) and its bearing from the base is beyond
// acquire_turn_threshold, the base turns towards it (on odometry, to the yaw
// the bearing gave, so both modes turn alike) while the head turns back by
// as much (feed-forward), so that the object stays in view; then BASE_APPROACH.
//
// From afar (the box under 30 px wide beyond about 1.1 m, where the
// model-based initialiser finds no pose), the far approach: the object
// tracker's far fixes (INITIALISING with a coarse cMo, far_fix.hpp) give the
// direction the box is seen in; that ray, from the camera's pose at the
// image's head angles, meets the horizontal plane of the box's centre (its
// height in the base frame from the teach: the table does not move) where the
// box stands, a range PnP on a 25 px box gives only to a tenth (the texture
// search's fix, from the box's height in the image, to a fifth). A fix is
// refused, and counted by why (the tally ends ACQUIRE's transition reason),
// where it cannot be the box (a textured patch on the wall or the floor):
// its ray does not go down to that plane; its own point (the ray at its
// range) lies under the floor or more than kFarMaxAbove above the plane; the
// plane is met beyond 1.8 times or within 1/1.8 of its range; or there lies
// farther than kFarMaxRange (2.2 m) from the base, more than the paper's start
// gives. kFarFixesToDrive fixes of different images that agree on the plane
// within kFarAgreement (a few cm, in the odometry frame) make a goal: the
// base turns towards that point and drives to kFarStopRange from it, the head
// looking at it; fixes that do not agree gather as the next goal meanwhile;
// there it waits kFarDwell for the initialiser. A goal reached without
// TRACKING is abandoned (its fixes ignored from then on: a distractor's) and
// the head search goes on. Nothing here is ever servoed on: TRACKING alone
// ends ACQUIRE.
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "stages/motion.hpp"
#include "stages/stage.hpp"
#include "text.hpp"
#include "vsgrasp/servo/stage_needs.hpp"

namespace vsgrasp::servo::stages {

namespace {
double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }

// The head angles of look direction i (centre out), within the limits.
Eigen::Vector2d look_direction(const StageContext& c, int i, int* count) {
  const ServoConfig& k = c.config;
  const KinematicChain& head = c.kin.head();
  const double margin = 0.05;
  const double lo = std::max(k.search_yaw_min, head.lower()[0] + margin);
  const double hi = std::min(k.search_yaw_max, head.upper()[0] - margin);
  const double pitch = std::clamp(k.search_pitch, head.lower()[1] + margin, head.upper()[1] - margin);
  // 0, +step, -step, +2 step, -2 step, ... while inside [lo, hi]; the ends
  // themselves are looked at last if a step does not land on them.
  std::vector<double> yaws;
  const double centre = std::clamp(0.0, lo, hi);
  yaws.push_back(centre);
  for (int n = 1; n < 64; ++n) {
    bool any = false;
    for (double side : {1.0, -1.0}) {
      const double y = centre + side * n * k.search_yaw_step;
      const double prev = centre + side * (n - 1) * k.search_yaw_step;
      if (y <= hi && y >= lo) {
        yaws.push_back(y);
        any = true;
      } else if ((side > 0 && prev < hi - 1e-6) || (side < 0 && prev > lo + 1e-6)) {
        yaws.push_back(side > 0 ? hi : lo);
        any = true;
      }
    }
    if (!any) break;
  }
  *count = static_cast<int>(yaws.size());
  return Eigen::Vector2d(yaws[static_cast<std::size_t>(std::clamp(i, 0, *count - 1))], pitch);
}

// The far approach's figures. kFarStopRange: the base origin this far from
// the box on the floor puts the camera about 1 m from it, inside the range
// where the initialiser finds a pose (to 1.15 m).
constexpr double kFarAgreement = 0.08;   // m between the fixes of a goal on the floor
constexpr int kFarFixesToDrive = 2;      // fixes of different images that agree before the base drives
constexpr double kFarStopRange = 0.95;   // m, base origin to the box on the floor
constexpr double kFarMaxLinear = 0.25;   // m/s
constexpr double kFarTurnGain = 1.5;     // 1/s on the bearing
constexpr double kFarDriveBearing = 0.5; // rad: beyond, the base turns on the spot first
constexpr double kFarFixMaxAge = 3.0;    // s: older, the goal is not driven to
constexpr double kFarDwell = 4.0;        // s stopped near the goal before it is abandoned
constexpr double kFarAbandonRadius = 0.3; // m
constexpr double kFarRangeAgreement = 1.8; // the plane's range within this factor of the fix's
// What the head's view of the table can give: the paper's start puts the box
// at most about 1.75 m from the base on the floor (1.5 m to the table's near
// edge, 0.12 m behind it, 0.65 m aside); the object tracker refuses fixes
// beyond 2.2 m of the camera (keypoint_initialiser.hpp, far_max_distance).
constexpr double kFarMaxRange = 2.2;     // m, base origin to the fix's point on the box's plane
// The fix's own point (the camera's ray at the fix's range) must stand above
// the floor and not far above the box's plane: the texture search's range is
// good to about a fifth, which at 1.5 m and 12 deg down is 6 cm of height;
// 0.3 m is five times that.
constexpr double kFarMaxAbove = 0.3;     // m above the box's plane

const char* far_refusal_name(FarRefusal r) {
  switch (r) {
    case FarRefusal::RayAbovePlane: return "ray above the box's plane";
    case FarRefusal::BelowFloor: return "below the floor";
    case FarRefusal::AboveTable: return "far above the table";
    case FarRefusal::RangeDisagrees: return "range off the plane's";
    case FarRefusal::BeyondReach: return "beyond 2.2 m";
    case FarRefusal::Abandoned: return "at an abandoned goal";
    case FarRefusal::Count: break;
  }
  return "?";
}

// Where the far fix of object.far puts the box on its plane (x, y in the
// odometry frame), or why it is refused.
struct FarFixOnFloor {
  std::optional<Eigen::Vector2d> wP;
  FarRefusal refusal = FarRefusal::RayAbovePlane;
};
FarFixOnFloor far_fix_on_floor(const StageContext& c) {
  FarFixOnFloor out;
  const PoseInput& object = c.in.object;
  const vpHomogeneousMatrix bMc = c.kin.bMc(head_at(c, object.source_utime));
  const vpHomogeneousMatrix bMo_taught = c.kin.bMc(Eigen::Vector2d(c.offset.head_yaw, c.offset.head_pitch)) * c.offset.cMdBox;
  const vpHomogeneousMatrix bMo = bMc * *object.far;
  const Eigen::Vector3d o(bMc[0][3], bMc[1][3], bMc[2][3]);
  Eigen::Vector3d d(bMo[0][3] - o[0], bMo[1][3] - o[1], bMo[2][3] - o[2]);
  const double range = d.norm();
  out.refusal = FarRefusal::RayAbovePlane;
  if (!(range > 0)) return out;
  d /= range;
  // Down towards the box's plane, where the fix's own range says the box is:
  // a ray that misses the plane, a point under the floor or far above the
  // table, or a plane met far from that range (kFarRangeAgreement) is not on
  // the box (a textured patch on the wall or the floor).
  const double plane = bMo_taught[2][3];
  if (!(d[2] < -1e-3) || !(o[2] > plane)) return out;
  const double own_z = o[2] + range * d[2];
  if (own_z < 0) {
    out.refusal = FarRefusal::BelowFloor;
    return out;
  }
  if (own_z > plane + kFarMaxAbove) {
    out.refusal = FarRefusal::AboveTable;
    return out;
  }
  const double s = (plane - o[2]) / d[2];
  if (!(s > range / kFarRangeAgreement && s < range * kFarRangeAgreement)) {
    out.refusal = FarRefusal::RangeDisagrees;
    return out;
  }
  const Eigen::Vector3d p = o + s * d;
  if (std::hypot(p[0], p[1]) > kFarMaxRange) {
    out.refusal = FarRefusal::BeyondReach;
    return out;
  }
  const vpHomogeneousMatrix w = wMb(c.in.robot) * vpHomogeneousMatrix(p[0], p[1], p[2], 0, 0, 0);
  out.wP = Eigen::Vector2d(w[0][3], w[1][3]);
  return out;
}

// A new far fix of object.far into the goal: refused (counted by reason), or
// agreeing with the goal (its point averaged in), or with the candidate, which
// becomes the goal once kFarFixesToDrive fixes agree on it (not while the base
// waits at a goal it reached).
void read_far_fix(const StageContext& c, AcquireScratch& s) {
  ++s.far_fixes;
  const FarFixOnFloor f = far_fix_on_floor(c);
  if (!f.wP) {
    ++s.far_refused[static_cast<std::size_t>(f.refusal)];
    return;
  }
  const Eigen::Vector2d g = *f.wP;
  for (const Eigen::Vector2d& a : s.far_abandoned)
    if ((a - g).norm() < kFarAbandonRadius) {
      ++s.far_refused[static_cast<std::size_t>(FarRefusal::Abandoned)];
      return;
    }
  if (s.far_goal && (*s.far_goal - g).norm() < kFarAgreement) {
    ++s.far_agreeing;
    *s.far_goal = 0.5 * (*s.far_goal + g);  // the later fix weighs more: the base moves towards it
    s.far_candidate.reset();
    s.far_candidate_fixes = 0;
    return;
  }
  if (s.far_candidate && (*s.far_candidate - g).norm() < kFarAgreement) {
    ++s.far_candidate_fixes;
    *s.far_candidate = 0.5 * (*s.far_candidate + g);
  } else {
    s.far_candidate = g;
    s.far_candidate_fixes = 1;
  }
  if (s.far_candidate_fixes >= kFarFixesToDrive && s.far_arrived_utime == 0) {
    s.far_goal = s.far_candidate;
    s.far_agreeing = s.far_candidate_fixes;
    s.far_candidate.reset();
    s.far_candidate_fixes = 0;
  }
}

// One cycle of the far approach, or nothing (no goal: the head search goes on).
std::optional<StageStep> far_approach(const StageContext& c, AcquireScratch& s) {
  const PoseInput& object = c.in.object;
  const RobotInput& robot = c.in.robot;
  if (object.far && object.source_utime != s.far_utime) {
    s.far_utime = object.source_utime;
    read_far_fix(c, s);
  }
  if (!s.far_goal) return std::nullopt;
  if (s.far_arrived_utime == 0 && (c.now - s.far_utime) * 1e-6 > kFarFixMaxAge) {
    s.far_goal.reset();
    s.far_agreeing = 0;
    return std::nullopt;
  }
  // The goal in the base frame.
  const vpHomogeneousMatrix bMg = wMb(robot).inverse() * vpHomogeneousMatrix((*s.far_goal)[0], (*s.far_goal)[1], 0, 0, 0, 0);
  const double gx = bMg[0][3], gy = bMg[1][3], r = std::hypot(gx, gy), bearing = std::atan2(gy, gx);
  StageStep step;
  if (s.far_arrived_utime == 0 && r > kFarStopRange) {
    step.motion.base[2] = std::clamp(kFarTurnGain * bearing, -c.config.search_base_wz, c.config.search_base_wz);
    if (std::abs(bearing) < kFarDriveBearing)
      step.motion.base[0] = std::min(kFarMaxLinear, r - kFarStopRange + 0.05) * std::cos(bearing);
  } else if (s.far_arrived_utime == 0) {
    s.far_arrived_utime = c.now;
  }
  if (s.far_arrived_utime != 0 && (c.now - s.far_arrived_utime) * 1e-6 > kFarDwell) {
    s.far_abandoned.push_back(*s.far_goal);
    s.far_goal.reset();
    s.far_agreeing = 0;
    s.far_candidate.reset();
    s.far_candidate_fixes = 0;
    s.far_arrived_utime = 0;
    s.look = 0;
    s.arrived_utime = 0;
    return std::nullopt;
  }
  // The head at the box: its centre on the plane, in the torso frame.
  const vpHomogeneousMatrix bMc = c.kin.bMc(robot.head), tMc = c.kin.tMc(robot.head);
  const vpHomogeneousMatrix bMo_taught = c.kin.bMc(Eigen::Vector2d(c.offset.head_yaw, c.offset.head_pitch)) * c.offset.cMdBox;
  const vpHomogeneousMatrix tMp = tMc * bMc.inverse() * vpHomogeneousMatrix(gx, gy, bMo_taught[2][3], 0, 0, 0);
  step.motion.head = head_look_at(c, Eigen::Vector3d(tMp[0][3], tMp[1][3], tMp[2][3]));
  step.motion.head[0] = std::clamp(step.motion.head[0] - step.motion.base[2], -c.config.search_head_speed, c.config.search_head_speed);
  s.turn_to.reset();  // a search turn gives way
  s.turn_to_object = false;
  return step;
}

// The object tracker's initialiser has found the box once and waits for the
// next image to agree, or verifies the pose it starts from
// (object_tracker.cpp's INITIALISING reasons).
bool initialiser_converging(const PoseInput& object) {
  return object.status == tracked_pose_t::STATUS_INITIALISING &&
         (object.reason.rfind("found, waiting", 0) == 0 || object.reason.rfind("initialised, verifying", 0) == 0);
}

// "; far fixes: N read, M refused (k reason, ...)", or "" without far fixes.
std::string far_tally(const AcquireScratch& s) {
  if (s.far_fixes == 0) return "";
  int refused = 0;
  std::string why;
  for (std::size_t i = 0; i < s.far_refused.size(); ++i) {
    if (s.far_refused[i] == 0) continue;
    refused += s.far_refused[i];
    why += (why.empty() ? "" : ", ") + std::to_string(s.far_refused[i]) + " " + far_refusal_name(static_cast<FarRefusal>(i));
  }
  return "; far fixes: " + std::to_string(s.far_fixes) + " read, " + std::to_string(refused) + " refused" +
         (why.empty() ? "" : " (" + why + ")");
}

// The base turning to s.turn_to on odometry: wz, and the head's yaw rate that keeps its gaze.
double turn_rate(const StageContext& c, const AcquireScratch& s) {
  const ServoConfig& k = c.config;
  const double err = wrap(*s.turn_to - c.in.robot.odometry[2]);
  return std::clamp(k.acquire_turn_gain * err, -k.search_base_wz, k.search_base_wz);
}
}  // namespace

StageStep acquire(const StageContext& c, AcquireScratch& s) {
  const ServoConfig& k = c.config;
  StageStep step;
  const PoseInput& object = c.in.object;
  const bool turning = s.turn_to.has_value() && std::abs(wrap(*s.turn_to - c.in.robot.odometry[2])) >= k.acquire_turn_tolerance;
  if (s.turn_to && !turning) {
    // The turn is over.
    if (s.turn_to_object && object.tracking() && pose_problem(object, "object", c.now, k.stale_bound).empty()) {
      step.next = Transition{servo_status_t::STATE_BASE_APPROACH,
                             "object TRACKING for " + std::to_string(s.frames) + " frames, base turned towards it" + far_tally(s)};
      return step;
    }
    s.turn_to.reset();  // a search turn, or the object lost while turning: scan again from the centre
    s.turn_to_object = false;
    s.look = 0;
    s.arrived_utime = 0;
  }
  const double wz = turning ? turn_rate(c, s) : 0.0;
  step.motion.base[2] = wz;

  if (object.tracking() && pose_problem(object, "object", c.now, k.stale_bound).empty()) {
    if (object.source_utime != s.last_counted_utime) {
      ++s.frames;
      s.last_counted_utime = object.source_utime;
    }
    step.motion.head = head_look_at_object(c);
    step.motion.head[0] -= wz;  // the base's turn, cancelled at the head
    step.motion.head[0] = std::clamp(step.motion.head[0], -k.search_head_speed, k.search_head_speed);
    if (s.frames < k.acquire_frames || turning) return step;
    // Found: its bearing from the base, with the head angles of its image.
    const vpHomogeneousMatrix bMo = c.kin.bMc(head_at(c, object.source_utime)) * object.M;
    const double bearing = std::atan2(bMo[1][3], bMo[0][3]);
    if (std::hypot(bMo[0][3], bMo[1][3]) > k.acquire_turn_min_distance && std::abs(bearing) > k.acquire_turn_threshold) {
      s.turn_to = c.in.robot.odometry[2] + bearing;
      s.turn_to_object = true;
      step.motion.base[2] = turn_rate(c, s);
      step.motion.head[0] = std::clamp(step.motion.head[0] - step.motion.base[2], -k.search_head_speed, k.search_head_speed);
      return step;
    }
    step.next = Transition{servo_status_t::STATE_BASE_APPROACH, "object TRACKING for " + std::to_string(s.frames) +
                                                                    " frames, bearing " + fixed(bearing * 180 / M_PI) + " deg" +
                                                                    far_tally(s)};
    step.motion.head.setZero();
    return step;
  }
  s.frames = 0;
  // The initialiser on its way to a pose (found once, or verifying): the base
  // and the head hold still for it (a moving camera spoils the second
  // detection and the first tracked images), but for a turn under way.
  if (!turning && initialiser_converging(object) && (c.now - object.source_utime) * 1e-6 <= k.stale_bound) return step;
  if (std::optional<StageStep> far = far_approach(c, s)) return *far;
  if (turning) {
    // Still turning (towards the object, which went out of view, or a search
    // turn): the head keeps its direction in the world.
    step.motion.head[0] = std::clamp(-wz, -k.search_head_speed, k.search_head_speed);
    return step;
  }

  // The head search.
  int count = 0;
  const Eigen::Vector2d target = look_direction(c, s.look, &count);
  const Eigen::Vector2d err = target - c.in.robot.head;
  if (s.arrived_utime == 0) {
    if (err.cwiseAbs().maxCoeff() > k.head_tolerance) {
      // Proportional near the target, at search_head_speed otherwise.
      Eigen::Vector2d v = k.search_head_gain * err;
      const double m = v.cwiseAbs().maxCoeff();
      if (m > k.search_head_speed) v *= k.search_head_speed / m;
      step.motion.head = v;
      return step;
    }
    s.arrived_utime = c.in.robot.utime > 0 ? c.in.robot.utime : c.now;
    s.dwell_images = 0;
    s.last_dwell_utime = 0;
  }
  // Holding still: count the answered images captured since the head arrived,
  // but for those where the initialiser is on its way to a pose (its first
  // detection waiting for a second to agree, or a pose to verify): the head
  // stays for them, up to search_dwell_timeout.
  if (object.received && object.source_utime > s.arrived_utime && object.source_utime != s.last_dwell_utime) {
    if (!initialiser_converging(object)) ++s.dwell_images;
    s.last_dwell_utime = object.source_utime;
  }
  const bool dwelt = s.dwell_images >= k.search_dwell_images || (c.now - s.arrived_utime) * 1e-6 > k.search_dwell_timeout;
  if (!dwelt) return step;
  s.arrived_utime = 0;
  if (++s.look < count) return step;
  s.look = 0;
  ++s.scans;
  if (s.scans % k.search_scans_before_base == 0) {
    // A new scan after the base turned (a scan sees about 195 deg).
    s.turn_to = c.in.robot.odometry[2] + k.search_base_turn;
    s.turn_to_object = false;
  }
  return step;
}

}  // namespace vsgrasp::servo::stages
