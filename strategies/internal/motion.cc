#include "strategies/internal/motion.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/format.h"
#include "core/input_error.h"
#include "core/mesh_io.h"
#include "fixtures/fixture_shape.h"

namespace ihm::strategies::internal {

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

Eigen::Quaterniond HorizontalAxisWithBelow(const Pose& X_WH, const Eigen::Vector3d& point_H) {
  return HorizontalAxisWithDown(X_WH, Eigen::Vector3d(point_H.x(), point_H.y(), 0.0).normalized());
}

Box SwingBox(const TriangleMesh& mesh_H) {
  double radius = 0.0, z_min = std::numeric_limits<double>::infinity(), z_max = -z_min;
  for (const auto& v : mesh_H.vertices) {
    radius = std::max(radius, std::hypot(v.x(), v.y()));
    z_min = std::min(z_min, v.z());
    z_max = std::max(z_max, v.z());
  }
  Eigen::AlignedBox3d swing_H(Eigen::Vector3d(-radius, -radius, z_min),
                              Eigen::Vector3d(radius, radius, z_max));
  return {Pose::FromTranslation(swing_H.center()), swing_H.sizes()};
}

std::shared_ptr<const TriangleMesh> ObjectMesh_M(const PlanContext& context) {
  return context.meshes.Get(context.task.mesh_path());
}

namespace {

// Why a change of hand poses cannot be read from the task.
std::string MissingPoses(const Task& task) {
  return task.desired.contact_region && !task.desired.X_OH
             ? "it needs the initial and desired hand poses (a Level II task gives the desired "
               "contact region only)"
             : "it needs the initial and desired hand poses";
}

}  // namespace

std::optional<double> TurnAboutGraspAxis(const Task& task, std::string* why) {
  if (!task.initial.X_OH || !task.desired.X_OH) {
    *why = MissingPoses(task);
    return std::nullopt;
  }
  const Pose T_H =
      task.initial.X_OH->inverse() * *task.desired.X_OH;  // the change in the initial hand frame
  const Eigen::AngleAxisd turn(T_H.rotation());
  if (turn.angle() > 1.0 * kDeg && std::abs(turn.axis().z()) < std::cos(5.0 * kDeg)) {
    *why = "the change is not a turn about the grasp axis (its axis is " +
           FormatNumber(std::acos(std::min(1.0, std::abs(turn.axis().z()))) / kDeg) +
           " degrees off it)";
    return std::nullopt;
  }
  if (T_H.translation().norm() > 0.005) {
    *why = "the change moves the grasp by " + FormatNumber(T_H.translation().norm() * 1000) + " mm";
    return std::nullopt;
  }
  return turn.axis().z() >= 0 ? turn.angle() : -turn.angle();
}

std::optional<Eigen::Vector3d> SlideAlongPads(const Task& task, std::string* why) {
  if (!task.initial.X_OH || !task.desired.X_OH) {
    *why = MissingPoses(task);
    return std::nullopt;
  }
  const Pose T_H = task.initial.X_OH->inverse() * *task.desired.X_OH;
  const double turn_deg = Eigen::AngleAxisd(T_H.rotation()).angle() / kDeg;
  if (turn_deg > 2.0) {
    *why = "the change turns the grasp by " + FormatNumber(turn_deg) + " degrees";
    return std::nullopt;
  }
  const Eigen::Vector3d& slide_H = T_H.translation();
  if (slide_H.norm() < 0.001) {
    *why = "the change slides the grasp by less than 1 mm";
    return std::nullopt;
  }
  // Along the pads, never across them (that would open the hand).
  if (std::abs(slide_H.z()) > std::sin(10 * kDeg) * slide_H.norm()) {
    *why = "the change slides the grasp along the closing axis";
    return std::nullopt;
  }
  return slide_H;
}

std::vector<Eigen::Vector3d> BoxCorners(const Box& box) {
  const Eigen::Vector3d half = box.size_m / 2;
  std::vector<Eigen::Vector3d> corners;
  corners.reserve(8);
  for (int i = 0; i < 8; ++i) {
    corners.push_back(box.X_FB * Eigen::Vector3d((i & 1) ? half.x() : -half.x(),
                                                 (i & 2) ? half.y() : -half.y(),
                                                 (i & 4) ? half.z() : -half.z()));
  }
  return corners;
}

std::vector<Box> HandBoxes(const fixtures::GripperModel& m, double width_m) {
  std::vector<Box> boxes = {{fixtures::X_HPalm(m), m.palm_size_m}};
  const Eigen::Vector3d finger = fixtures::FingerBoxSize(m);
  for (double side : {-1.0, 1.0}) {
    boxes.push_back({Pose::FromTranslation(
                         {fixtures::FingerCentreX(m), 0, side * (width_m / 2 + finger.z() / 2)}),
                     finger});
  }
  return boxes;
}

std::vector<Box> FixtureBoxes(const std::vector<FixtureSpec>& fixtures) {
  std::vector<Box> boxes;
  for (const FixtureSpec& f : fixtures) {
    for (const ShapePart& part : fixtures::FixtureShape(f)) {
      const Eigen::Vector3d size =
          part.kind == ShapePart::Kind::kCylinder
              ? Eigen::Vector3d(part.cylinder_diameter_m, part.cylinder_diameter_m,
                                part.cylinder_length_m)
              : part.box_size_m;
      boxes.push_back({f.X_WF * part.X_BS, size});
    }
  }
  return boxes;
}

std::vector<Box> ObstacleBoxes(const sim::WorldView& world) {
  std::vector<Box> boxes = FixtureBoxes(world.fixtures());
  for (int k = 1; k < world.hand_count(); ++k) {
    for (const Box& b : HandBoxes(world.gripper(k), world.finger_width_m(k)))
      boxes.push_back({world.hand_pose(k) * b.X_FB, b.size_m});
  }
  return boxes;
}

double Smooth(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * (3.0 - 2.0 * s);
}

Pose Between(const Pose& a, const Pose& b, double s) {
  const double k = Smooth(s);
  return Pose(a.translation() + k * (b.translation() - a.translation()),
              a.rotation().slerp(k, b.rotation()));
}

Pose AlongWay(const std::vector<Pose>& way, double s) {
  std::vector<double> length(way.size(), 0.0);  // of the way up to each pose
  for (std::size_t k = 1; k < way.size(); ++k) {
    length[k] = length[k - 1] + (way[k].translation() - way[k - 1].translation()).norm() +
                0.1 * way[k - 1].rotation().angularDistance(way[k].rotation());
  }
  const double at = std::clamp(s, 0.0, 1.0) * length.back();
  for (std::size_t k = 1; k < way.size(); ++k) {
    if (at <= length[k] && length[k] > length[k - 1]) {
      return Between(way[k - 1], way[k], (at - length[k - 1]) / (length[k] - length[k - 1]));
    }
  }
  return way.back();
}

}  // namespace ihm::strategies::internal
