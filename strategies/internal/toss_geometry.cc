#include "strategies/internal/toss_geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ihm::strategies::internal {

// The collision pieces reach a little past the vertex scan: margins for what counts as struck.
std::vector<Box> ObjectBoxes(const TriangleMesh& mesh_O, int slabs) {
  Eigen::AlignedBox3d all;
  for (const auto& v : mesh_O.vertices) all.extend(v);
  int axis = 0;
  all.sizes().maxCoeff(&axis);
  std::vector<Eigen::AlignedBox3d> boxes(slabs);
  for (const auto& v : mesh_O.vertices) {
    const double s = (v[axis] - all.min()[axis]) / std::max(all.sizes()[axis], 1e-9);
    boxes[std::clamp(static_cast<int>(s * slabs), 0, slabs - 1)].extend(v);
  }
  std::vector<Box> out;
  for (const auto& b : boxes) {
    if (!b.isEmpty()) out.push_back({Pose::FromTranslation(b.center()), b.sizes()});
  }
  return out;
}

constexpr double kStrikeMargin_m = 0.002;
std::optional<double> StruckByOpening(const TriangleMesh& mesh_O,
                                      const fixtures::GripperModel& gripper, const Pose& X_OH,
                                      double width_m) {
  const double tip_x = gripper.pad_size_m.x() / 2 + kStrikeMargin_m;
  const double root_x = gripper.pad_size_m.x() / 2 - gripper.finger_length_m - kStrikeMargin_m;
  const double side_y = gripper.pad_size_m.y() / 2 + kStrikeMargin_m;
  const double behind = width_m / 2 + gripper.pad_size_m.z();
  const double reach = gripper.max_width_m / 2 + gripper.pad_size_m.z() + kStrikeMargin_m;
  const Pose X_HO = X_OH.inverse();
  std::optional<double> nearest;
  for (const auto& v_O : mesh_O.vertices) {
    const Eigen::Vector3d v = X_HO * v_O;
    if (v.x() < root_x || v.x() > tip_x || std::abs(v.y()) > side_y) continue;
    const double z = std::abs(v.z());
    if (z > behind && z < reach && (!nearest || z < *nearest)) nearest = z;
  }
  return nearest;
}

constexpr double kStrikeDepth_m = 0.002;
std::optional<double> SpinStrikesHand(const TriangleMesh& mesh_O,
                                      const fixtures::GripperModel& gripper, const Pose& X_HO,
                                      double turn_rad) {
  const std::vector<Box> hand_H = HandBoxes(gripper, gripper.max_width_m);
  const auto inside = [&](const Eigen::Vector3d& p_H) {
    for (const Box& b : hand_H) {
      const Eigen::Vector3d p_B = b.X_FB.inverse() * p_H;
      if ((p_B.cwiseAbs() - b.size_m / 2).maxCoeff() < -kStrikeDepth_m) return true;
    }
    return false;
  };
  constexpr int kSteps = 16;
  for (int k = 0; k <= kSteps; ++k) {
    const Eigen::AngleAxisd R(turn_rad * k / kSteps, Eigen::Vector3d::UnitZ());
    for (const auto& v_O : mesh_O.vertices) {
      if (!inside(R * (X_HO * v_O))) continue;
      if (k == 0) return std::nullopt;  // touching already: nothing to judge by
      return turn_rad * k / kSteps;
    }
  }
  return std::nullopt;
}

std::optional<Pose> BackedOff(const Pose& X_OH, const std::vector<Box>& hand_H,
                              const TriangleMesh& mesh_O, const std::vector<Box>& object_O,
                              double clearance_m) {
  double reach = 0.0, front = -std::numeric_limits<double>::infinity();
  for (const Box& b : hand_H) {
    for (const Eigen::Vector3d& c : BoxCorners(b)) {
      reach = std::max(reach, std::hypot(c.y(), c.z()));
      front = std::max(front, c.x());
    }
  }
  double back = 0.0;
  const Pose X_HO = X_OH.inverse();
  for (const auto& v_O : mesh_O.vertices) {
    const Eigen::Vector3d v = X_HO * v_O;
    if (std::hypot(v.y(), v.z()) < reach + clearance_m)
      back = std::max(back, front + clearance_m - v.x());
  }
  for (double s = back; s <= 0.3; s += 0.002) {
    const Pose X = X_OH * Pose::FromTranslation(Eigen::Vector3d(-s, 0, 0));
    if (!LoadCollides(X, hand_H, object_O, clearance_m)) return X;
  }
  return std::nullopt;
}

double SpinAxisStray(const Eigen::Matrix3d& I_O, const Eigen::Vector3d& axis_O, double spin_rad_s,
                     double duration_s) {
  const Eigen::Matrix3d I_inv = I_O.inverse();
  Eigen::Vector3d omega = axis_O.normalized() * spin_rad_s;  // body frame
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();     // body to start
  const auto omega_dot = [&](const Eigen::Vector3d& w) -> Eigen::Vector3d {
    return -I_inv * w.cross(I_O * w);
  };
  const auto q_dot = [](const Eigen::Quaterniond& r, const Eigen::Vector3d& w) {
    const Eigen::Quaterniond d = r * Eigen::Quaterniond(0, w.x(), w.y(), w.z());
    return Eigen::Vector4d(0.5 * d.coeffs());
  };
  const auto add = [](const Eigen::Quaterniond& r, const Eigen::Vector4d& d, double h) {
    return Eigen::Quaterniond(Eigen::Vector4d(r.coeffs() + h * d));
  };
  constexpr double kStep_s = 0.001;
  for (double t = 0.0; t < duration_s; t += kStep_s) {
    const double h = std::min(kStep_s, duration_s - t);
    const Eigen::Vector3d k1 = omega_dot(omega), k2 = omega_dot(omega + h / 2 * k1),
                          k3 = omega_dot(omega + h / 2 * k2), k4 = omega_dot(omega + h * k3);
    const Eigen::Vector4d r1 = q_dot(q, omega), r2 = q_dot(add(q, r1, h / 2), omega + h / 2 * k1),
                          r3 = q_dot(add(q, r2, h / 2), omega + h / 2 * k2),
                          r4 = q_dot(add(q, r3, h), omega + h * k3);
    omega += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    q = add(q, (r1 + 2 * r2 + 2 * r3 + r4) / 6, h).normalized();
  }
  const Eigen::Vector3d a = axis_O.normalized();
  return std::acos(std::clamp((q * a).dot(a), -1.0, 1.0));
}

}  // namespace ihm::strategies::internal
