#include "sim/hand_limiter.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ihm::sim {
namespace {

// A limit counts as holding a command back when asked for more than this share over it.
constexpr double kOver = 1.0 + 1e-9;
// A stalled finger drive (pads on the object) waits at least this far inside the pads, so that
// the pads press with the grip force and not on the drive's stop; farther for a strong grip on
// light fingers, which an engine pushes at most by what takes them to the stop in one step.
constexpr double kDriveStall_m = 0.0005;

double StallGap(const fixtures::GripperModel& g, double dt) {
  return std::max(kDriveStall_m, 1.5 * 2.0 * g.max_force_n * dt * dt / g.finger_mass_kg);
}

Eigen::Vector3d ClampNorm(const Eigen::Vector3d& v, double limit) {
  const double n = v.norm();
  return n > limit ? Eigen::Vector3d(v * (limit / n)) : v;
}

// The rotation vector (rad, world frame) of R: the short way round.
Eigen::Vector3d RotationVector(Eigen::Quaterniond R) {
  if (R.w() < 0) R.coeffs() = -R.coeffs();
  const Eigen::AngleAxisd aa(R);
  return aa.angle() < 1e-15 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(aa.axis() * aa.angle());
}

Eigen::Quaterniond FromRotationVector(const Eigen::Vector3d& r) {
  const double angle = r.norm();
  return angle < 1e-15 ? Eigen::Quaterniond::Identity()
                       : Eigen::Quaterniond(Eigen::AngleAxisd(angle, r / angle));
}

// The largest acceleration a from which steps that lower it by q each (to zero) add at most dv
// to the velocity: dt·(a + Σ_m max(0, a − m·q)) ≤ dv, solved on the piece a ∈ [n·q, (n+1)·q).
double RampableAccel(double dv, double q, double dt) {
  for (int n = 0; n < 100000; ++n) {
    const double a = (dv / dt + q * n * (n + 1) / 2.0) / (n + 1);
    if (a < (n + 1) * q) return std::max(a, n * q);
  }
  return dv / dt;
}

}  // namespace

double BrakingSpeed(double distance_m, double accel, double jerk) {
  if (distance_m <= 0.0) return 0.0;
  if (!std::isfinite(accel)) return std::numeric_limits<double>::infinity();
  if (!std::isfinite(jerk)) return std::sqrt(2.0 * accel * distance_m);
  // Below A²/J the braking never reaches full deceleration: d = v·√(v/J).
  const double knee_distance = accel * accel * accel / (jerk * jerk);
  if (distance_m <= knee_distance) return std::cbrt(distance_m * distance_m * jerk);
  // Above it, d = v²/(2A) + v·A/(2J).
  const double a2j = accel * accel / (2.0 * jerk);
  return -a2j + std::sqrt(a2j * a2j + 2.0 * accel * distance_m);
}

Eigen::Vector3d RateLimited3::Next(const Eigen::Vector3d& error_after_ref,
                                   const Eigen::Vector3d& v_ref, const Limits& limits, double dt,
                                   Eigen::Vector3d* demand) {
  // The speed that closes the error in this one step, or, where that is too fast, the braking
  // curve's (less what the acceleration now towards the error still adds before it can turn).
  const double distance = error_after_ref.norm();
  Eigen::Vector3d v_goal = ClampNorm(v_ref, limits.speed);
  demand->x() = (v_ref + error_after_ref / dt).norm();
  if (distance > 0.0) {
    const Eigen::Vector3d u = error_after_ref / distance;
    const double v_toward = std::max(0.0, (velocity_ - v_goal).dot(u));
    const double a_toward = std::max(0.0, accel_.dot(u));
    const double ramp_s = std::isfinite(limits.jerk) ? a_toward / limits.jerk : 0.0;
    const double left = distance - v_toward * (dt + ramp_s) - a_toward * ramp_s * ramp_s / 3.0;
    const double brake = BrakingSpeed(left, limits.accel, limits.jerk) - a_toward * ramp_s / 2.0;
    v_goal += u * std::clamp(brake, 0.0, distance / dt);
  }
  v_goal = ClampNorm(v_goal, limits.speed);
  // Accelerate towards it, arriving with no acceleration left: at most the acceleration that
  // steps of J·dt bring down to zero within Δv.
  const Eigen::Vector3d dv = v_goal - velocity_;
  const double dv_norm = dv.norm();
  demand->y() = dv_norm / dt;
  double a = std::min(dv_norm / dt, limits.accel);
  if (std::isfinite(limits.jerk)) a = std::min(a, RampableAccel(dv_norm, limits.jerk * dt, dt));
  const Eigen::Vector3d a_goal =
      dv_norm > 0.0 ? Eigen::Vector3d(dv * (a / dv_norm)) : Eigen::Vector3d::Zero();
  demand->z() = (a_goal - accel_).norm() / dt;
  accel_ += ClampNorm(a_goal - accel_, limits.jerk * dt);
  velocity_ = ClampNorm(velocity_ + accel_ * dt, limits.speed);
  return velocity_;
}

HandLimiter::HandLimiter(int hand, const fixtures::GripperModel& gripper,
                         const fixtures::ArmModel& arm, const Pose& X_WH_start,
                         double width_start_m)
    : hand_(hand),
      gripper_(gripper),
      arm_(arm),
      ideal_(arm.ideal()),
      drive_width_m_(width_start_m) {
  out_.X_WH = X_WH_start;
}

const LimitedCommand& HandLimiter::Next(const HandCommand& commanded, double width_now_m,
                                        double dt) {
  limited_.clear();
  if (ideal_) {
    out_.X_WH = commanded.X_WH;
    out_.grip_force_n = commanded.grip_force_n;
    out_.max_width_m = commanded.grip_force_n > 0.0 ? std::nullopt : commanded.open_width_m;
    return out_;
  }
  LimitPose(commanded, dt);
  LimitGrip(commanded, width_now_m, dt);
  return out_;
}

void HandLimiter::Report(const char* limit, double asked, double allowed) {
  if (asked > allowed * kOver) limited_.push_back({hand_, limit, asked, allowed});
}

void HandLimiter::LimitPose(const HandCommand& commanded, double dt) {
  // Within reach: a target beyond it is taken to the nearest point the arm reaches.
  Eigen::Vector3d p_d = commanded.X_WH.translation();
  const Eigen::Vector3d base_W = arm_.X_WBase.translation();
  const double from_base = (p_d - base_W).norm();
  Report("reach", from_base, arm_.reach_m);
  if (from_base > arm_.reach_m) p_d = base_W + (p_d - base_W) * (arm_.reach_m / from_base);
  const Pose X_d(p_d, commanded.X_WH.rotation());
  // The target's own velocities, from the last command; followed within the limits.
  const Pose previous = previous_commanded_.value_or(X_d);
  previous_commanded_ = X_d;
  const Eigen::Vector3d v_ref = (X_d.translation() - previous.translation()) / dt;
  const Eigen::Vector3d w_ref = RotationVector(X_d.rotation() * previous.rotation().inverse()) / dt;
  const fixtures::CartesianLimits& l = arm_.limits;
  Eigen::Vector3d demand;
  const Eigen::Vector3d p = out_.X_WH.translation();
  const Eigen::Vector3d v = translation_.Next(
      p_d - p - v_ref * dt, v_ref, {l.speed_m_s, l.accel_m_s2, l.jerk_m_s3}, dt, &demand);
  Report("speed", demand.x(), l.speed_m_s);
  Report("accel", demand.y(), l.accel_m_s2);
  Report("jerk", demand.z(), l.jerk_m_s3);
  const Eigen::Quaterniond& R = out_.X_WH.rotation();
  const Eigen::Vector3d w = rotation_.Next(
      RotationVector(X_d.rotation() * R.inverse()) - w_ref * dt, w_ref,
      {l.angular_speed_rad_s, l.angular_accel_rad_s2, l.angular_jerk_rad_s3}, dt, &demand);
  Report("angular_speed", demand.x(), l.angular_speed_rad_s);
  Report("angular_accel", demand.y(), l.angular_accel_rad_s2);
  Report("angular_jerk", demand.z(), l.angular_jerk_rad_s3);
  out_.X_WH = Pose(p + v * dt, (FromRotationVector(w * dt) * R).normalized());
  out_.v_W = v;
  out_.w_W = w;
  // Arrived at a target at rest (within a nanometre and a nanoradian): there, and still.
  if (v_ref.isZero() && w_ref.isZero() && (out_.X_WH.translation() - p_d).norm() < 1e-9 &&
      out_.X_WH.rotation().angularDistance(X_d.rotation()) < 1e-9 && v.norm() < 1e-6 &&
      w.norm() < 1e-6) {
    out_.X_WH = X_d;
    out_.v_W.setZero();
    out_.w_W.setZero();
    translation_.Reset();
    rotation_.Reset();
  }
}

double HandLimiter::GripForce(double commanded_n) const {
  if (commanded_n <= 0.0) return 0.0;
  return std::clamp(commanded_n, ideal_ ? 0.0 : gripper_.min_force_n, gripper_.max_force_n);
}

void HandLimiter::LimitGrip(const HandCommand& commanded, double width_now_m, double dt) {
  // The force range: a closed grip presses with at least the least force the drive holds.
  const double grip = commanded.grip_force_n;
  if (grip > 0.0) {
    Report("max_force", grip, gripper_.max_force_n);
    if (grip < gripper_.min_force_n)
      limited_.push_back({hand_, "min_force", grip, gripper_.min_force_n});
  }
  out_.grip_force_n = GripForce(grip);
  // The drive: towards closed or open at its speed, reached within its acceleration; starting
  // from where the pads are when it turns round, and waiting where they stall.
  const int direction = grip > 0.0 ? -1 : 1;
  if (direction != drive_direction_) {
    drive_direction_ = direction;
    drive_width_m_ = width_now_m;
    drive_speed_m_s_ = 0.0;
  }
  // Opening to a width, it brakes so as to stop there.
  const double stop_m =
      direction > 0
          ? std::min(gripper_.max_width_m, commanded.open_width_m.value_or(gripper_.max_width_m))
          : 0.0;
  const double to_go_m = std::max(0.0, (stop_m - drive_width_m_) * direction);
  const double braking_m_s = std::sqrt(2.0 * gripper_.finger_accel_m_s2 * to_go_m);
  drive_speed_m_s_ =
      std::min({gripper_.finger_speed_m_s, drive_speed_m_s_ + gripper_.finger_accel_m_s2 * dt,
                braking_m_s, to_go_m / dt});
  drive_width_m_ += direction * drive_speed_m_s_ * dt;
  // A drive past the pads by more than the stall gap has stalled on what they press: it waits
  // there.
  const double stall_m = width_now_m + direction * StallGap(gripper_, dt);
  if ((drive_width_m_ - stall_m) * direction > 0.0) {
    drive_width_m_ = stall_m;
    drive_speed_m_s_ = 0.0;
  }
  drive_width_m_ = std::clamp(drive_width_m_, 0.0, gripper_.max_width_m);
  // Closing, the pads go no nearer than the drive (an object pushing them apart harder than the
  // grip opens them, as a force-controlled drive yields); opening, no wider.
  out_.drive_stalled = std::abs(width_now_m - drive_width_m_) > StallGap(gripper_, dt) / 2;
  out_.min_width_m = direction < 0 ? std::optional<double>(drive_width_m_) : std::nullopt;
  out_.max_width_m = direction > 0 ? std::optional<double>(drive_width_m_) : std::nullopt;
  if (drive_speed_m_s_ >= gripper_.finger_speed_m_s)
    limited_.push_back({hand_, "finger_speed", drive_speed_m_s_, gripper_.finger_speed_m_s});
}

}  // namespace ihm::sim
