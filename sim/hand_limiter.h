#pragma once
// What the hardware lets a hand do, whatever a strategy commands: every engine passes each
// hand's command through a HandLimiter before it drives the hand. The hand frame's target
// follows the command within the arm's Cartesian speed, acceleration and jerk (translation and
// rotation alike) and its reach from the base; the grip force stays within the gripper's range;
// the pads' distance changes no faster than the finger drive moves. A command within the limits
// passes unchanged; an ideal hand (a scene's "limits": "none") passes every command as it is.
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "core/log.h"
#include "core/pose.h"
#include "fixtures/arm_model.h"
#include "fixtures/gripper_model.h"
#include "sim/world.h"

namespace ihm::sim {

// A velocity of three components (m/s, or rad/s about world axes) driven towards a reference
// within a speed, an acceleration and a jerk limit, stopping short of the remaining error: the
// velocity an online jerk-limited trajectory generator would give the next step.
class RateLimited3 {
 public:
  struct Limits {
    double speed, accel, jerk;
  };
  // The velocity for the next step of dt, given the error left once the reference's own velocity
  // v_ref is followed for that step. Reports in *demand what the error asked of speed,
  // acceleration and jerk before they were limited.
  Eigen::Vector3d Next(const Eigen::Vector3d& error_after_ref, const Eigen::Vector3d& v_ref,
                       const Limits& limits, double dt, Eigen::Vector3d* demand);
  void Reset() { velocity_.setZero(), accel_.setZero(); }
  const Eigen::Vector3d& velocity() const { return velocity_; }
  const Eigen::Vector3d& accel() const { return accel_; }

 private:
  Eigen::Vector3d velocity_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_ = Eigen::Vector3d::Zero();
};

// The fastest speed from which a motion at zero acceleration can stop within distance_m under
// accel and jerk limits (a jerk-limited braking curve).
double BrakingSpeed(double distance_m, double accel, double jerk);

// What the engine drives a hand with this step.
struct LimitedCommand {
  Pose X_WH;  // the hand frame's target, within the arm's limits
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  // its velocity
  Eigen::Vector3d w_W = Eigen::Vector3d::Zero();  // and angular velocity
  double grip_force_n = 0;                        // within the gripper's force range (0: open)
  // The pads' distance may not go below min_width_m nor above max_width_m this step: where the
  // finger drive has got to. Absent for an ideal gripper.
  std::optional<double> min_width_m, max_width_m;
  // The drive waits on what the pads press (it stopped short of its way): they press with the
  // grip. Else they go where the drive takes them, with whatever force that needs.
  bool drive_stalled = false;
};

class HandLimiter {
 public:
  HandLimiter(int hand, const fixtures::GripperModel& gripper, const fixtures::ArmModel& arm,
              const Pose& X_WH_start, double width_start_m);
  // The command to drive the hand with for the next step of dt, from what was commanded and the
  // pads' distance now; what was held back is in limited().
  const LimitedCommand& Next(const HandCommand& commanded, double width_now_m, double dt);
  // This step's limits that held the command back, and by how much.
  const std::vector<LogLimit>& limited() const { return limited_; }
  bool ideal() const { return ideal_; }
  // The force a commanded grip presses with: within the gripper's range, 0 for an open hand.
  double GripForce(double commanded_n) const;

 private:
  void LimitPose(const HandCommand& commanded, double dt);
  void LimitGrip(const HandCommand& commanded, double width_now_m, double dt);
  void Report(const char* limit, double asked, double allowed);

  int hand_;
  fixtures::GripperModel gripper_;
  fixtures::ArmModel arm_;
  bool ideal_;
  LimitedCommand out_;
  std::optional<Pose> previous_commanded_;
  RateLimited3 translation_, rotation_;
  // The finger drive: where it has got to (pads' distance) and how fast it moves.
  double drive_width_m_, drive_speed_m_s_ = 0.0;
  int drive_direction_ = 0;  // -1 closing, +1 opening
  std::vector<LogLimit> limited_;
};

}  // namespace ihm::sim
