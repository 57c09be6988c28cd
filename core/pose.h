#pragma once
#include <array>
#include <numbers>

#include <Eigen/Geometry>

namespace ihm {

// One degree in radians: angles are radians inside, degrees in files and messages.
inline constexpr double kDeg = std::numbers::pi / 180.0;

// A rigid transform X_AB: the pose of frame B expressed in frame A (Drake's monogram notation).
// Positions in metres. The rotation is kept as a unit quaternion; every accessor that exposes its
// coefficients says their order in its name, because the paper's data, Eigen's coeffs() and
// Bullet disagree on it.
class Pose {
 public:
  Pose() = default;  // identity
  Pose(const Eigen::Vector3d& p_AB, const Eigen::Quaterniond& R_AB);

  // quat_wxyz = {w, x, y, z}; it must be of unit norm (the caller checks input).
  static Pose FromPositionQuatWxyz(const Eigen::Vector3d& p_AB,
                                   const std::array<double, 4>& quat_wxyz);
  static Pose FromTranslation(const Eigen::Vector3d& p_AB);

  const Eigen::Vector3d& translation() const { return p_AB_; }
  const Eigen::Quaterniond& rotation() const { return R_AB_; }
  std::array<double, 4> quat_wxyz() const;

  // X_AC = X_AB * X_BC.
  Pose operator*(const Pose& X_BC) const;
  // p_AQ = X_AB * p_BQ.
  Eigen::Vector3d operator*(const Eigen::Vector3d& p_BQ) const;
  // X_BA.
  Pose inverse() const;

  bool IsApprox(const Pose& other, double tolerance = 1e-12) const;

 private:
  Eigen::Vector3d p_AB_ = Eigen::Vector3d::Zero();
  Eigen::Quaterniond R_AB_ = Eigen::Quaterniond::Identity();
};

// The two readings of three Euler angles (radians) found in robotics data.
enum class EulerOrder {
  kRxRyRz,  // R = Rx(tx) · Ry(ty) · Rz(tz); the paper's bih_dataset convention
  kRzRyRx,  // R = Rz(tz) · Ry(ty) · Rx(tx); the ROS/tf "RPY" reading
};

Eigen::Quaterniond QuatFromEuler(double tx, double ty, double tz, EulerOrder order);

// The paper's Eq. 3 without the factor 100: min(|q_a − q_b|, |q_a + q_b|) / √2, in [0, 1].
double QuatDistance(const Eigen::Quaterniond& q_a, const Eigen::Quaterniond& q_b);

// A rotation's turn about z (its twist, in (−π, π]) and the rest, its swing: q = twist · swing.
double TwistAboutZ(const Eigen::Quaterniond& q);
double SwingAngle(const Eigen::Quaterniond& q);  // how far the rotation tilts z (rad)
// The part of a pose that stays in its frame's x–y plane: the twist about z and the shift in x, y.
Pose InPlanePart(const Pose& X);

}  // namespace ihm
