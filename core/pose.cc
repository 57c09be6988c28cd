#include "core/pose.h"

#include <algorithm>
#include <cmath>

namespace ihm {

Pose::Pose(const Eigen::Vector3d& p_AB, const Eigen::Quaterniond& R_AB)
    : p_AB_(p_AB), R_AB_(R_AB.normalized()) {}

Pose Pose::FromPositionQuatWxyz(const Eigen::Vector3d& p_AB,
                                const std::array<double, 4>& quat_wxyz) {
  // Eigen's four-scalar constructor takes (w, x, y, z), unlike its coeffs() (x, y, z, w).
  return Pose(p_AB, Eigen::Quaterniond(quat_wxyz[0], quat_wxyz[1], quat_wxyz[2], quat_wxyz[3]));
}

Pose Pose::FromTranslation(const Eigen::Vector3d& p_AB) {
  return Pose(p_AB, Eigen::Quaterniond::Identity());
}

std::array<double, 4> Pose::quat_wxyz() const {
  return {R_AB_.w(), R_AB_.x(), R_AB_.y(), R_AB_.z()};
}

Pose Pose::operator*(const Pose& X_BC) const {
  return Pose(p_AB_ + R_AB_ * X_BC.p_AB_, R_AB_ * X_BC.R_AB_);
}

Eigen::Vector3d Pose::operator*(const Eigen::Vector3d& p_BQ) const { return p_AB_ + R_AB_ * p_BQ; }

Pose Pose::inverse() const {
  const Eigen::Quaterniond R_BA = R_AB_.conjugate();
  return Pose(-(R_BA * p_AB_), R_BA);
}

bool Pose::IsApprox(const Pose& other, double tolerance) const {
  return (p_AB_ - other.p_AB_).norm() <= tolerance && QuatDistance(R_AB_, other.R_AB_) <= tolerance;
}

Eigen::Quaterniond QuatFromEuler(double tx, double ty, double tz, EulerOrder order) {
  const Eigen::Quaterniond rx(Eigen::AngleAxisd(tx, Eigen::Vector3d::UnitX()));
  const Eigen::Quaterniond ry(Eigen::AngleAxisd(ty, Eigen::Vector3d::UnitY()));
  const Eigen::Quaterniond rz(Eigen::AngleAxisd(tz, Eigen::Vector3d::UnitZ()));
  switch (order) {
    case EulerOrder::kRxRyRz:
      return (rx * ry * rz).normalized();
    case EulerOrder::kRzRyRx:
      return (rz * ry * rx).normalized();
  }
  return Eigen::Quaterniond::Identity();
}

double QuatDistance(const Eigen::Quaterniond& q_a, const Eigen::Quaterniond& q_b) {
  const double minus = (q_a.coeffs() - q_b.coeffs()).norm();
  const double plus = (q_a.coeffs() + q_b.coeffs()).norm();
  return std::min(minus, plus) / std::sqrt(2.0);
}

double TwistAboutZ(const Eigen::Quaterniond& q) {
  if (std::hypot(q.w(), q.z()) < 1e-12) return 0.0;  // a half-turn swing: no twist to speak of
  return std::remainder(2.0 * std::atan2(q.z(), q.w()), 2.0 * M_PI);
}

double SwingAngle(const Eigen::Quaterniond& q) {
  return 2.0 * std::acos(std::min(1.0, std::hypot(q.w(), q.z())));
}

Pose InPlanePart(const Pose& X) {
  return Pose(
      Eigen::Vector3d(X.translation().x(), X.translation().y(), 0.0),
      Eigen::Quaterniond(Eigen::AngleAxisd(TwistAboutZ(X.rotation()), Eigen::Vector3d::UnitZ())));
}

}  // namespace ihm
