#pragma once
// Stage 2's followed object: the tracker's object poses, in the torso frame
// (each carried there with the head angles read when its image was captured),
// checked against the prediction and low-pass filtered.
//
// The prediction is the last accepted pose: the base stands still in stage 2
// and the torso frame with it, so a box that does not move stays where it was
// accepted, and the head's motion is carried by the nominal head model. A box
// that is pushed moves at a bounded speed; a tracker that slides onto the
// hand's outline or re-initialises elsewhere jumps. A pose further from the
// prediction than
//   gate_translation + max_speed * dt   (and gate_rotation + max_angular_speed * dt)
// (dt: time since the last accepted image, frozen at the first contradicting
// one, so that a tracker stuck on a wrong place is not let in by waiting) contradicts it: it is not used,
// and the servo holds the arm still. When reanchor_images contradicting poses
// in a row agree among themselves (each within the gate of the one before),
// the box has been moved faster than the bound (a knock) and stays there: the
// followed pose starts afresh from the latest of them.
//
// Accepted poses are filtered: translation and rotation move towards the
// measured pose by 1 - exp(-dt / filter_time) (first-order low-pass in time;
// the rotation along the geodesic).
#include <cstdint>
#include <string>
#include <visp3/core/vpHomogeneousMatrix.h>

namespace vsgrasp::servo {

struct ObjectFollowOptions {
  double filter_time = 0.15;         // s (0: no filtering)
  double gate_translation = 0.012;   // m
  double gate_rotation = 0.15;       // rad
  double max_speed = 0.15;           // m/s
  double max_angular_speed = 2.0;    // rad/s
  int reanchor_images = 5;
  void validate() const;             // throws std::invalid_argument
};

class ObjectFollow {
 public:
  enum class Verdict { Anchored, Accepted, Contradicted, Reanchored };

  ObjectFollow() = default;
  explicit ObjectFollow(ObjectFollowOptions o) : o_(o) {}

  // Starts afresh at tMo (an image of time utime, us).
  void anchor(const vpHomogeneousMatrix& tMo, int64_t utime);
  // One tracked pose of the image `utime` (us, after the last one given); the
  // first one anchors. *why: the contradiction, in words ("" otherwise).
  Verdict update(const vpHomogeneousMatrix& tMo_measured, int64_t utime, std::string* why = nullptr);
  // Forgets everything: the next update anchors.
  void clear();

  bool anchored() const { return anchored_; }
  // The last image given contradicted the prediction (and was not used).
  bool contradicted() const { return contradicted_; }
  const std::string& contradiction() const { return why_; }  // why, while contradicted()
  const vpHomogeneousMatrix& tMo() const { return tMo_; }  // the followed pose (torso frame)
  int64_t accepted_utime() const { return accepted_utime_; }
  int64_t last_utime() const { return last_utime_; }
  const ObjectFollowOptions& options() const { return o_; }

  // Distance (m) and angle (rad) between two poses.
  static double distance(const vpHomogeneousMatrix& a, const vpHomogeneousMatrix& b);
  static double angle(const vpHomogeneousMatrix& a, const vpHomogeneousMatrix& b);

 private:
  bool within_gate(const vpHomogeneousMatrix& from, const vpHomogeneousMatrix& to, double dt, double* d,
                   double* bound) const;

  ObjectFollowOptions o_;
  bool anchored_ = false, contradicted_ = false;
  vpHomogeneousMatrix tMo_;
  std::string why_;
  int64_t accepted_utime_ = 0, last_utime_ = 0;
  int64_t contradicted_since_ = 0;  // the first image of the current contradiction (or the latest image)
  // The run of contradicting poses that agree among themselves.
  vpHomogeneousMatrix candidate_;
  int64_t candidate_utime_ = 0;
  int candidates_ = 0;
};

}  // namespace vsgrasp::servo
