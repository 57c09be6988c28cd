#include "planning/primitive_tasks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace ihm::planning {
namespace {

constexpr double kMinPivotLever_m = 0.03;

Pose Rotation(const Eigen::Vector3d& axis, double degrees) {
  return Pose(Eigen::Vector3d::Zero(),
              Eigen::Quaterniond(Eigen::AngleAxisd(degrees * M_PI / 180.0, axis)));
}

Eigen::Vector3d AxisOf(const Pose& X, int k) { return X.rotation() * Eigen::Vector3d::Unit(k); }

// The desired grasp for `initial`, or none; with `pushable_only`, only a slide a push can make.
std::optional<AntipodalGrasp> Desired(const TriangleMesh& mesh_O, const Eigen::Vector3d& com_O,
                                      const fixtures::GripperModel& gripper,
                                      const std::vector<AntipodalGrasp>& grasps,
                                      const AntipodalGrasp& initial, const Primitive& primitive,
                                      const GraspSamplingOptions& options, bool pushable_only) {
  switch (primitive.kind) {
    case PrimitiveKind::kPivot: {
      // Gravity can only turn an object held away from its centre of mass.
      if (initial.com_distance_m < kMinPivotLever_m) return std::nullopt;
      // The pads stay where they are: the pinch must find the same contacts.
      auto g =
          PinchAt(mesh_O, com_O, gripper,
                  initial.X_OH * Rotation(Eigen::Vector3d::UnitZ(), primitive.amount), options);
      if (g && (g->contact_O[0] - initial.contact_O[0]).norm() < 0.001 &&
          (g->contact_O[1] - initial.contact_O[1]).norm() < 0.001) {
        return g;
      }
      return std::nullopt;
    }
    case PrimitiveKind::kSlide: {
      // Along the hand's x (towards the fingertips, then back), then its y.
      const Eigen::Vector3d directions[] = {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(-1, 0, 0),
                                            Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, -1, 0)};
      for (const Eigen::Vector3d& direction : directions) {
        if (pushable_only &&
            !LeavesRoomToPush(mesh_O, gripper, initial, direction, primitive.amount))
          continue;
        const auto g =
            PinchAt(mesh_O, com_O, gripper,
                    initial.X_OH * Pose::FromTranslation(primitive.amount * direction), options);
        if (g) return g;
      }
      return std::nullopt;
    }
    case PrimitiveKind::kFlip: {
      if (std::abs(primitive.amount - 180.0) < 1e-9) {
        return PinchAt(mesh_O, com_O, gripper,
                       initial.X_OH * Rotation(Eigen::Vector3d::UnitX(), 180.0), options);
      }
      // Another face pair: the best-ranked grasp whose closing axis is within 20° of the angle.
      const double wanted = std::cos(primitive.amount * M_PI / 180.0);
      for (const auto& g : grasps) {
        const double c = std::abs(AxisOf(g.X_OH, 2).dot(AxisOf(initial.X_OH, 2)));
        if (std::abs(std::acos(std::min(1.0, c)) - std::acos(std::abs(wanted))) <
            20.0 * M_PI / 180.0)
          return g;
      }
      return std::nullopt;
    }
  }
  return std::nullopt;
}

}  // namespace

const char* PrimitiveKindName(PrimitiveKind kind) {
  switch (kind) {
    case PrimitiveKind::kPivot:
      return "pivot";
    case PrimitiveKind::kSlide:
      return "slide";
    case PrimitiveKind::kFlip:
      return "flip";
  }
  return "?";
}

std::string Primitive::name() const {
  char text[32];
  if (kind == PrimitiveKind::kSlide) {
    std::snprintf(text, sizeof text, "slide-%.2f", amount);
  } else {
    std::snprintf(text, sizeof text, "%s-%.0f", PrimitiveKindName(kind), amount);
  }
  return text;
}

std::vector<Primitive> DefaultPrimitives() {
  std::vector<Primitive> out;
  for (double deg : {30.0, 60.0, 90.0}) out.push_back({PrimitiveKind::kPivot, deg});
  for (double m : {0.01, 0.02, 0.03, 0.04, 0.05}) out.push_back({PrimitiveKind::kSlide, m});
  for (double deg : {90.0, 180.0}) out.push_back({PrimitiveKind::kFlip, deg});
  return out;
}

std::optional<PrimitiveGrasps> MakePrimitive(
    const TriangleMesh& mesh_O, const Eigen::Vector3d& com_O, const fixtures::GripperModel& gripper,
    const std::vector<AntipodalGrasp>& grasps, const Primitive& primitive,
    const GraspSamplingOptions& options, bool pushable_slides) {
  const bool pushable_only = pushable_slides && primitive.kind == PrimitiveKind::kSlide;
  for (const auto& initial : grasps) {
    if (auto desired =
            Desired(mesh_O, com_O, gripper, grasps, initial, primitive, options, pushable_only)) {
      return PrimitiveGrasps{initial, *desired};
    }
  }
  return std::nullopt;
}

bool LeavesRoomToPush(const TriangleMesh& mesh_O, const fixtures::GripperModel& gripper,
                      const AntipodalGrasp& grasp, const Eigen::Vector3d& direction_H,
                      double slide_m) {
  constexpr double kPushSlack_m = 0.005;
  const Pose X_HO = grasp.X_OH.inverse();
  double object_reach = -std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& v_O : mesh_O.vertices)
    object_reach = std::max(object_reach, (X_HO * v_O).dot(direction_H));
  return object_reach - fixtures::HandReachAlong(gripper, grasp.width_m, direction_H) >=
         slide_m + kPushSlack_m;
}

}  // namespace ihm::planning
