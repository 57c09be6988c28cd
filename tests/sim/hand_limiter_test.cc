// The hardware's limits against closed forms: a step target gives the jerk-limited profile of the
// right peak and duration, a target out of reach is clamped and reported, the finger drive takes
// width/speed seconds, and an ideal hand passes every command as it is.
#include "sim/hand_limiter.h"

#include <cmath>

#include <gtest/gtest.h>

#include "tests/support/grippers.h"

namespace ihm::sim {
namespace {

constexpr double kDt = 0.001;

fixtures::ArmModel Arm(const char* preset) {
  GripperSpec spec;
  spec.preset = "franka_hand";
  spec.arm.preset = preset;
  return fixtures::ArmFromSpec(spec, "test", "grippers[0].arm");
}

// Where a limited motion went: its largest speed, acceleration and jerk (from the targets'
// differences), when it came to rest, and where.
struct Profile {
  double peak_speed = 0, peak_accel = 0, peak_jerk = 0;
  double rest_s = -1;
  Pose end;
  bool reported_speed = false;
};

Profile Drive(HandLimiter& limiter, const HandCommand& command, double seconds, bool angular) {
  Profile out;
  Eigen::Vector3d v_prev = Eigen::Vector3d::Zero(), a_prev = Eigen::Vector3d::Zero();
  for (int i = 0; i < static_cast<int>(std::lround(seconds / kDt)); ++i) {
    const LimitedCommand& c = limiter.Next(command, 0.05, kDt);
    const Eigen::Vector3d v = angular ? c.w_W : c.v_W;
    const Eigen::Vector3d a = (v - v_prev) / kDt;
    out.peak_speed = std::max(out.peak_speed, v.norm());
    out.peak_accel = std::max(out.peak_accel, a.norm());
    out.peak_jerk = std::max(out.peak_jerk, (a - a_prev).norm() / kDt);
    for (const LogLimit& l : limiter.limited())
      out.reported_speed |= l.limit == (angular ? "angular_speed" : "speed");
    if (out.rest_s < 0 && i > 0 && v.norm() == 0.0 && c.X_WH.IsApprox(command.X_WH, 1e-9))
      out.rest_s = (i + 1) * kDt;
    v_prev = v;
    a_prev = a;
    out.end = c.X_WH;
  }
  return out;
}

TEST(BrakingSpeed, InvertsTheJerkLimitedStoppingDistance) {
  const double A = 13.0, J = 6500.0;
  for (double v : {0.001, 0.01, 0.026, 0.5, 1.7}) {
    // From speed v at zero acceleration to rest: d = v·√(v/J) below A²/J, else v²/(2A) + v·A/(2J).
    const double d = v <= A * A / J ? v * std::sqrt(v / J) : v * v / (2 * A) + v * A / (2 * J);
    EXPECT_NEAR(BrakingSpeed(d, A, J), v, 1e-9 * v) << v;
  }
  EXPECT_NEAR(BrakingSpeed(0.2, 10.0, std::numeric_limits<double>::infinity()), 2.0, 1e-12);
}

TEST(HandLimiter, AStepTargetMovesAtTheArmsSpeedAccelerationAndJerk) {
  const fixtures::ArmModel arm = Arm("franka_panda");
  HandLimiter limiter(0, testing::GripperPreset("franka_hand"), arm, Pose(), 0.05);
  const double D = 0.4;  // far enough to cruise at 1.7 m/s
  const Profile p = Drive(limiter, {Pose::FromTranslation({D, 0, 0}), 0.0}, 1.0, false);
  const auto& l = arm.limits;
  EXPECT_NEAR(p.peak_speed, l.speed_m_s, 1e-9);
  EXPECT_LE(p.peak_accel, l.accel_m_s2 * (1 + 1e-9));
  EXPECT_GT(p.peak_accel, 0.99 * l.accel_m_s2);
  EXPECT_LE(p.peak_jerk, l.jerk_m_s3 * (1 + 1e-6));
  EXPECT_TRUE(p.reported_speed);
  // The time-optimal rest-to-rest profile: D/V + V/A + A/J.
  const double optimal_s =
      D / l.speed_m_s + l.speed_m_s / l.accel_m_s2 + l.accel_m_s2 / l.jerk_m_s3;
  EXPECT_GE(p.rest_s, optimal_s - 2 * kDt);
  EXPECT_LE(p.rest_s, optimal_s * 1.03);
  EXPECT_NEAR(p.end.translation().x(), D, 1e-9);
}

TEST(HandLimiter, AShortStepNeverReachesTopSpeedAndDoesNotOvershoot) {
  const fixtures::ArmModel arm = Arm("yumi_irb14000");
  HandLimiter limiter(0, testing::GripperPreset("yumi_smart_gripper"), arm, Pose(), 0.05);
  const double D = 0.02;
  const HandCommand to{Pose::FromTranslation({0, 0, D}), 0.0};
  double farthest = 0.0;
  Profile p;
  for (int i = 0; i < 500; ++i) {
    farthest = std::max(farthest, limiter.Next(to, 0.05, kDt).X_WH.translation().z());
  }
  p.end = limiter.Next(to, 0.05, kDt).X_WH;
  // Accelerating and braking at A (the jerk ramps add A/J each): the peak is √(A·D) at most.
  const double A = arm.limits.accel_m_s2;
  EXPECT_LT(farthest, D + 1e-5);
  EXPECT_NEAR(p.end.translation().z(), D, 1e-9);
  HandLimiter again(0, testing::GripperPreset("yumi_smart_gripper"), arm, Pose(), 0.05);
  const Profile q = Drive(again, to, 0.5, false);
  EXPECT_LE(q.peak_speed, std::sqrt(A * D) * 1.001);
  EXPECT_GT(q.peak_speed, 0.9 * std::sqrt(A * D) - A * A / arm.limits.jerk_m_s3);
  EXPECT_LE(q.rest_s, 2 * std::sqrt(D / A) + 2 * A / arm.limits.jerk_m_s3 + 0.03);
}

TEST(HandLimiter, AStepTurnTurnsAtTheArmsAngularLimits) {
  const fixtures::ArmModel arm = Arm("franka_panda");
  HandLimiter limiter(0, testing::GripperPreset("franka_hand"), arm, Pose(), 0.05);
  const double angle = M_PI;  // a half turn about z cruises at 2.5 rad/s
  const Pose turned(Eigen::Vector3d::Zero(),
                    Eigen::Quaterniond(Eigen::AngleAxisd(angle - 1e-3, Eigen::Vector3d::UnitZ())));
  const Profile p = Drive(limiter, {turned, 0.0}, 2.0, true);
  const auto& l = arm.limits;
  EXPECT_NEAR(p.peak_speed, l.angular_speed_rad_s, 1e-9);
  EXPECT_LE(p.peak_accel, l.angular_accel_rad_s2 * (1 + 1e-9));
  EXPECT_TRUE(p.reported_speed);
  const double optimal_s = (angle - 1e-3) / l.angular_speed_rad_s +
                           l.angular_speed_rad_s / l.angular_accel_rad_s2 +
                           l.angular_accel_rad_s2 / l.angular_jerk_rad_s3;
  EXPECT_GE(p.rest_s, optimal_s - 2 * kDt);
  EXPECT_LE(p.rest_s, optimal_s * 1.03);
  EXPECT_LT(p.end.rotation().angularDistance(turned.rotation()), 1e-9);
}

TEST(HandLimiter, ATargetOutOfReachIsTakenToTheNearestPointInReachAndReported) {
  fixtures::ArmModel arm = Arm("franka_panda");
  arm.X_WBase = Pose::FromTranslation({-0.4, 0, 0});
  HandLimiter limiter(0, testing::GripperPreset("franka_hand"), arm, Pose(), 0.05);
  const HandCommand far{Pose::FromTranslation({1.0, 0, 0}), 0.0};  // 1.4 m from the base
  const LimitedCommand* c = nullptr;
  for (int i = 0; i < 2000; ++i) c = &limiter.Next(far, 0.05, kDt);
  EXPECT_NEAR(c->X_WH.translation().x(), -0.4 + arm.reach_m, 1e-9);
  ASSERT_FALSE(limiter.limited().empty());
  EXPECT_EQ(limiter.limited()[0].limit, "reach");
  EXPECT_NEAR(limiter.limited()[0].asked, 1.4, 1e-12);
  EXPECT_NEAR(limiter.limited()[0].allowed, arm.reach_m, 1e-12);
}

TEST(HandLimiter, ASmoothMotionWithinTheLimitsPassesUnchanged) {
  HandLimiter limiter(0, testing::GripperPreset("yumi_smart_gripper"), Arm("yumi_irb14000"), Pose(),
                      0.05);
  for (int i = 0; i < 2000; ++i) {
    // From rest, 4 cm and 0.6 rad at 0.5 Hz: 6.3 cm/s and 0.94 rad/s at most, their accelerations
    // and jerks far within the YuMi's.
    const double t = i * kDt, s = 1 - std::cos(M_PI * t);
    const Pose X(Eigen::Vector3d(0.02 * s, 0, 0),
                 Eigen::Quaterniond(Eigen::AngleAxisd(0.3 * s, Eigen::Vector3d::UnitX())));
    const LimitedCommand& c = limiter.Next({X, 5.0}, 0.03, kDt);
    ASSERT_TRUE(c.X_WH.IsApprox(X, 1e-12)) << t;
    for (const LogLimit& l : limiter.limited()) ASSERT_EQ(l.limit, "finger_speed") << t;
  }
}

TEST(HandLimiter, AnIdealHandTakesEveryCommandAsItIs) {
  HandLimiter limiter(0, fixtures::Idealised(testing::GripperPreset("robotiq_2f85")),
                      fixtures::IdealArm(), Pose(), 0.05);
  const HandCommand jump{Pose(Eigen::Vector3d(3, -2, 1), Eigen::Quaterniond(0, 1, 0, 0)), 1.0};
  const LimitedCommand& c = limiter.Next(jump, 0.05, kDt);
  EXPECT_TRUE(c.X_WH.IsApprox(jump.X_WH, 0.0));
  EXPECT_EQ(c.grip_force_n,
            1.0);  // below the Robotiq's 20 N minimum: an ideal gripper presses with it
  EXPECT_FALSE(c.min_width_m || c.max_width_m);
  EXPECT_TRUE(limiter.limited().empty());
}

TEST(HandLimiter, TheFingerDriveClosesTheStrokeInWidthOverSpeedSeconds) {
  const fixtures::GripperModel yumi = testing::GripperPreset("yumi_smart_gripper");
  HandLimiter limiter(0, yumi, Arm("yumi_irb14000"), Pose(), yumi.max_width_m);
  double width = yumi.max_width_m;
  double closed_s = -1;
  for (int i = 0; i < 2000 && closed_s < 0; ++i) {
    const LimitedCommand& c = limiter.Next({Pose(), 10.0}, width, kDt);
    ASSERT_TRUE(c.min_width_m);
    width = *c.min_width_m;  // nothing between the pads: they follow the drive
    if (width <= 0.0) closed_s = (i + 1) * kDt;
  }
  // Up to speed and down to rest at its end stop within its acceleration, at speed between: w/v +
  // v/a.
  const double expected_s =
      yumi.max_width_m / yumi.finger_speed_m_s + yumi.finger_speed_m_s / yumi.finger_accel_m_s2;
  EXPECT_NEAR(closed_s, expected_s, 2 * kDt);
}

// Closing on an object 20 mm in, the drive has not braked yet: it reaches it in d/v + v/(2a), as
// fixtures::FingerReachSeconds says (and toss leads its catch by).
TEST(HandLimiter, TheFingerDriveReachesAnObjectInFingerReachSeconds) {
  const fixtures::GripperModel franka = testing::GripperPreset("franka_hand");
  HandLimiter limiter(0, franka, Arm("franka_panda"), Pose(), franka.max_width_m);
  constexpr double kGap_m = 0.02;
  double width = franka.max_width_m, reached_s = -1;
  for (int i = 0; i < 2000 && reached_s < 0; ++i) {
    width = *limiter.Next({Pose(), 10.0}, width, kDt).min_width_m;
    if (width <= franka.max_width_m - kGap_m) reached_s = (i + 1) * kDt;
  }
  EXPECT_NEAR(reached_s, fixtures::FingerReachSeconds(franka, kGap_m), 2 * kDt);
  EXPECT_NEAR(
      fixtures::FingerReachSeconds(franka, kGap_m),
      kGap_m / franka.finger_speed_m_s + franka.finger_speed_m_s / (2 * franka.finger_accel_m_s2),
      1e-12);
  EXPECT_EQ(fixtures::FingerReachSeconds(fixtures::Idealised(franka), kGap_m), 0.0);
}

TEST(HandLimiter, AGripBelowTheGrippersLeastForceIsRaisedToItAndReported) {
  const fixtures::GripperModel robotiq = testing::GripperPreset("robotiq_2f85");
  HandLimiter limiter(0, robotiq, Arm("ur5e"), Pose(), 0.05);
  EXPECT_EQ(limiter.Next({Pose(), 5.0}, 0.05, kDt).grip_force_n, robotiq.min_force_n);
  ASSERT_FALSE(limiter.limited().empty());
  EXPECT_EQ(limiter.limited()[0].limit, "min_force");
  EXPECT_EQ(limiter.Next({Pose(), 500.0}, 0.05, kDt).grip_force_n, robotiq.max_force_n);
  EXPECT_EQ(limiter.Next({Pose(), 0.0}, 0.05, kDt).grip_force_n, 0.0);
}

}  // namespace
}  // namespace ihm::sim
