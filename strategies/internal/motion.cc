#include "strategies/internal/motion.h"

#include <algorithm>
#include <cmath>

#include "core/input_error.h"

namespace ihm::strategies::internal {

double PositiveParam(const nlohmann::ordered_json& params, const char* key, double fallback, const std::string& where) {
  if (!params.is_object() || !params.contains(key)) return fallback;
  const auto& v = params.at(key);
  if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() <= 0.0) {
    throw InputError(where, std::string("params.") + key, "must be a positive number (" + v.dump() + ")");
  }
  return v.get<double>();
}

Eigen::Quaterniond HorizontalAxisWithDown(const Pose& X_WH, const Eigen::Vector3d& down_H) {
  Eigen::Vector3d heading = X_WH.rotation() * Eigen::Vector3d::UnitZ();
  heading.z() = 0.0;
  if (heading.norm() < 0.1) heading = X_WH.rotation() * Eigen::Vector3d::UnitX(), heading.z() = 0.0;
  if (heading.norm() < 1e-6) heading = Eigen::Vector3d::UnitX();
  heading.normalize();
  const Eigen::Vector3d down_W(0, 0, -1);
  Eigen::Matrix3d in_hand, in_world;
  in_hand << Eigen::Vector3d::UnitZ(), down_H, Eigen::Vector3d::UnitZ().cross(down_H);
  in_world << heading, down_W, heading.cross(down_W);
  return Eigen::Quaterniond(in_world * in_hand.transpose()).normalized();
}

double Smooth(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * (3.0 - 2.0 * s);
}

Pose Between(const Pose& a, const Pose& b, double s) {
  const double k = Smooth(s);
  return Pose(a.translation() + k * (b.translation() - a.translation()), a.rotation().slerp(k, b.rotation()));
}

}  // namespace ihm::strategies::internal
