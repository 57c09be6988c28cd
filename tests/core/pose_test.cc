#include "core/pose.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace ihm {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(Pose, DefaultIsIdentity) {
  const Pose X;
  EXPECT_EQ(X.translation(), Eigen::Vector3d::Zero());
  EXPECT_EQ(X.quat_wxyz(), (std::array<double, 4>{1, 0, 0, 0}));
}

TEST(Pose, QuatWxyzKeepsScalarFirst) {
  // 90° about z: w = cos 45°, z = sin 45°.
  const double h = std::sqrt(0.5);
  const Pose X = Pose::FromPositionQuatWxyz({0, 0, 0}, {h, 0, 0, h});
  const auto q = X.quat_wxyz();
  EXPECT_NEAR(q[0], h, 1e-15);
  EXPECT_NEAR(q[3], h, 1e-15);
  EXPECT_TRUE((X * Eigen::Vector3d(1, 0, 0)).isApprox(Eigen::Vector3d(0, 1, 0), 1e-12));
}

TEST(Pose, ComposeAndInverse) {
  const Pose X_AB({0.1, 0.2, 0.3}, Eigen::Quaterniond(Eigen::AngleAxisd(
                                       0.7, Eigen::Vector3d(1, 2, 3).normalized())));
  const Pose X_BC({-0.4, 0.0, 0.05},
                  Eigen::Quaterniond(Eigen::AngleAxisd(-1.1, Eigen::Vector3d::UnitY())));
  const Eigen::Vector3d p_C(0.01, -0.02, 0.03);
  EXPECT_TRUE(((X_AB * X_BC) * p_C).isApprox(X_AB * (X_BC * p_C), 1e-12));
  EXPECT_TRUE((X_AB * X_AB.inverse()).IsApprox(Pose(), 1e-12));
  EXPECT_TRUE((X_AB.inverse() * (X_AB * p_C)).isApprox(p_C, 1e-12));
}

TEST(Pose, EulerConventionsDiffer) {
  // Rx(90°)·Rz(90°) maps x to z; Rz(90°)·Rx(90°) maps x to y.
  const Eigen::Quaterniond xyz = QuatFromEuler(kPi / 2, 0, kPi / 2, EulerOrder::kRxRyRz);
  const Eigen::Quaterniond zyx = QuatFromEuler(kPi / 2, 0, kPi / 2, EulerOrder::kRzRyRx);
  EXPECT_TRUE((xyz * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitZ(), 1e-12));
  EXPECT_TRUE((zyx * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-12));
}

TEST(Pose, QuatDistanceTreatsMinusQAsTheSameRotation) {
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()));
  const Eigen::Quaterniond minus_q(-q.w(), -q.x(), -q.y(), -q.z());
  EXPECT_NEAR(QuatDistance(q, minus_q), 0.0, 1e-15);
  // A rotation by θ: |q_a − q_b| = 2 sin(θ/4), so Eq. 3 gives 100 · 2 sin(θ/4) / √2.
  const Eigen::Quaterniond r(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ()));
  EXPECT_NEAR(QuatDistance(Eigen::Quaterniond::Identity(), r),
              2 * std::sin(kPi / 8) / std::sqrt(2.0), 1e-12);
  // Opposite rotations by 180° about perpendicular axes are the farthest apart: 1.
  const Eigen::Quaterniond a(Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()));
  EXPECT_NEAR(QuatDistance(Eigen::Quaterniond::Identity(), a), 1.0, 1e-12);
}

}  // namespace
TEST(Pose, SplitsATurnIntoItsTwistAboutZAndItsSwing) {
  const Eigen::Quaterniond twist(Eigen::AngleAxisd(2.5, Eigen::Vector3d::UnitZ()));
  const Eigen::Quaterniond swing(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 0).normalized()));
  EXPECT_NEAR(TwistAboutZ(twist * swing), 2.5, 1e-12);
  EXPECT_NEAR(SwingAngle(twist * swing), 0.3, 1e-12);
  EXPECT_NEAR(TwistAboutZ(Eigen::Quaterniond(Eigen::AngleAxisd(-3.0, Eigen::Vector3d::UnitZ()))),
              -3.0, 1e-12);
  const Pose in_plane = InPlanePart(Pose({0.1, 0.2, 0.3}, twist * swing));
  EXPECT_TRUE(in_plane.IsApprox(Pose({0.1, 0.2, 0.0}, twist), 1e-12));
}

}  // namespace ihm
