#pragma once
// Small pieces the strategies share: hand orientations, smooth ramps (parameters: param_reader.h).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "core/mesh.h"
#include "core/pose.h"
#include "core/scene.h"
#include "core/task.h"
#include "fixtures/gripper_model.h"
#include "sim/world.h"
#include "strategies/motion_planner.h"
#include "strategies/strategy.h"

namespace ihm::strategies::internal {

// How long a strategy lets a grip change or a finished hand move settle before its next stage.
inline constexpr double kSettle_s = 0.3;

// A hand orientation with its closing axis horizontal (keeping the heading of `X_WH`'s z axis
// where it can) and the hand-frame direction `down_H` (perpendicular to z) pointing down.
Eigen::Quaterniond HorizontalAxisWithDown(const Pose& X_WH, const Eigen::Vector3d& down_H);

// The same with the closing axis horizontal and `point_H` (say, the centre of mass; off the axis)
// straight below the axis: how the hand holds an object whose weight should put no torque on it.
Eigen::Quaterniond HorizontalAxisWithBelow(const Pose& X_WH, const Eigen::Vector3d& point_H);

// The box in H round the hand's z axis (the grasp axis) that holds `mesh_H` in every turn about it.
Box SwingBox(const TriangleMesh& mesh_H);

// The angle θ (radians, signed about the hand's z) of a task whose change H_i⁻¹·H_d is a turn
// about the grasp axis that keeps the contacts; otherwise nullopt and *why says what it is instead
// ("... not a turn about the grasp axis ..." or "the change moves the grasp by ... mm").
std::optional<double> TurnAboutGraspAxis(const Task& task, std::string* why);

// The displacement (metres, in the initial hand frame H) of a task whose change H_i⁻¹·H_d is a
// slide of the grasp along the pads (turning it by at most 2°, at most 10° off the pad plane);
// otherwise nullopt and *why says what it is instead.
std::optional<Eigen::Vector3d> SlideAlongPads(const Task& task, std::string* why);

// The hand as boxes in its frame H: the palm and the two fingers closed to width_m.
std::vector<Box> HandBoxes(const fixtures::GripperModel& m, double width_m);

// A box's eight corners, in the frame its pose X_FB is given in.
std::vector<Eigen::Vector3d> BoxCorners(const Box& box);

// The scene's fixtures as boxes in the world frame (a cylinder as its bounding box).
std::vector<Box> FixtureBoxes(const std::vector<FixtureSpec>& fixtures);

// What hand 0 must keep clear of: the world's fixtures and its other hands where they are now.
std::vector<Box> ObstacleBoxes(const sim::WorldView& world);

// The task's object mesh in its mesh frame M, from the trial's cache (from its file without one).
std::shared_ptr<const TriangleMesh> ObjectMesh_M(const PlanContext& context);

// A 0 → 1 ramp with zero speed at both ends (smoothstep), for s in [0, 1] and clamped outside.
double Smooth(double s);

// The pose a fraction `s` (smoothed) of the way from `a` to `b`: position lerped, rotation slerped.
Pose Between(const Pose& a, const Pose& b, double s);

// The pose a fraction `s` of the way along `way` (at least one pose), each leg given time in
// proportion to its length (translation, and 10 cm per radian of turn) and smoothed at both ends.
Pose AlongWay(const std::vector<Pose>& way, double s);

}  // namespace ihm::strategies::internal
