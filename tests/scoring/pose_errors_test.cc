#include "scoring/pose_errors.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace ihm::scoring {
namespace {

Pose Rotated(double angle, const Eigen::Vector3d& axis,
             const Eigen::Vector3d& p = Eigen::Vector3d::Zero()) {
  return Pose(p, Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis.normalized())));
}

TEST(ReachedPoseError, IdentityIsZero) {
  const Pose H_i({0.1, 0, 0}, Eigen::Quaterniond::Identity());
  const Pose H_d = Rotated(0.4, {1, 2, 3}, {0.05, 0.02, -0.01});
  const PoseError e = ReachedPoseError(H_d, H_d, H_i);
  EXPECT_EQ(e.err_pos_m, 0.0);
  EXPECT_EQ(*e.err_pos_pct, 0.0);
  EXPECT_NEAR(e.err_or_pct, 0.0, 1e-12);
}

TEST(ReachedPoseError, PositionAndPercentAgainstHandComputedValues) {
  const Pose H_i({0, 0, 0}, Eigen::Quaterniond::Identity());
  const Pose H_d({0.04, 0, 0}, Eigen::Quaterniond::Identity());
  const Pose H_r({0.04, 0.003, -0.004}, Eigen::Quaterniond::Identity());
  const PoseError e = ReachedPoseError(H_d, H_r, H_i);
  EXPECT_NEAR(e.err_pos_m, 0.005, 1e-15);    // a 3-4-5 triangle
  EXPECT_NEAR(*e.err_pos_pct, 12.5, 1e-12);  // 100 · 5 mm / 40 mm
}

TEST(ReachedPoseError, KnownRotationsFollowEq3) {
  const Pose H_i;
  for (double angle : {0.01, 0.3, std::numbers::pi / 2, 2.5, std::numbers::pi}) {
    const PoseError e = ReachedPoseError(Pose(), Rotated(angle, {0, 0, 1}), H_i);
    // |q_d − q_r| = 2 sin(θ/4) for unit quaternions θ apart (the shorter of ±q).
    EXPECT_NEAR(e.err_or_pct, 100 * 2 * std::sin(angle / 4) / std::sqrt(2.0), 1e-10) << angle;
  }
  // 180° is the largest orientation error: 100 %.
  EXPECT_NEAR(ReachedPoseError(Pose(), Rotated(std::numbers::pi, {1, 1, 0}), H_i).err_or_pct, 100.0,
              1e-10);
}

TEST(ReachedPoseError, QAndMinusQAreTheSameRotation) {
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.2, -1, 0.4).normalized()));
  const Eigen::Quaterniond minus_q(-q.w(), -q.x(), -q.y(), -q.z());
  EXPECT_NEAR(
      ReachedPoseError(Pose({0, 0, 0}, q), Pose({0, 0, 0}, minus_q), Pose({1, 0, 0}, q)).err_or_pct,
      0.0, 1e-12);
}

TEST(ReachedPoseError, PercentIsUndefinedWhenDesiredEqualsInitialPosition) {
  const Pose H_i = Rotated(0.2, {0, 1, 0}, {0.01, 0.02, 0.03});
  const Pose H_d = Rotated(0.9, {0, 1, 0}, {0.01, 0.02, 0.03});  // pure rotation task
  const PoseError e = ReachedPoseError(H_d, Pose({0.01, 0.02, 0.04}, H_d.rotation()), H_i);
  EXPECT_FALSE(e.err_pos_pct.has_value());
  EXPECT_NE(e.err_pos_pct_reason.find("s_d = s_i"), std::string::npos);
  EXPECT_NEAR(e.err_pos_m, 0.01, 1e-15);
}

TEST(SetupPoseError, TenPercentRuleDiscards) {
  const Pose H_i({0, 0, 0}, Eigen::Quaterniond::Identity());
  const Pose H_d({0.05, 0, 0}, Eigen::Quaterniond::Identity());
  // 4 mm off over a 5 cm goal: 8 %, kept; 6 mm: 12 %, discarded.
  EXPECT_FALSE(SetupDiscarded(SetupPoseError(H_i, Pose({0, 0.004, 0}, H_i.rotation()), H_d)));
  const PoseError far = SetupPoseError(H_i, Pose({0, 0.006, 0}, H_i.rotation()), H_d);
  EXPECT_NEAR(*far.err_pos_pct, 12.0, 1e-12);
  EXPECT_TRUE(SetupDiscarded(far));
  // Orientation alone: 2 sin(θ/4)/√2 > 10 % from θ ≈ 16.2°.
  EXPECT_FALSE(SetupDiscarded(SetupPoseError(H_i, Rotated(0.27, {1, 0, 0}), H_d)));
  EXPECT_TRUE(SetupDiscarded(SetupPoseError(H_i, Rotated(0.30, {1, 0, 0}), H_d)));
}

}  // namespace
}  // namespace ihm::scoring
