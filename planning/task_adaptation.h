#pragma once
// A task adapted to a parallel gripper as the paper says for any robot (Sec. II-C): keep the
// relative change T = H_d · H_i⁻¹ and choose an initial grasp H_i^rob the robot can make; then
// H_d^rob = T · H_i^rob. The candidates are the object's antipodal pinches (SampleAntipodalGrasps),
// each also turned about its closing axis in `approach_angles` steps. The adapted grasp is the
// candidate nearest the task's H_i by
//     d = ‖s^rob − s_i‖ + ρ · ∠(R^rob, R_i),   ρ = rotation_weight_m_per_rad (0.01 m a radian),
// such that both it and T · it are pinches the gripper holds (PinchAt: the pads close on surfaces
// that face them, within the stroke, the fingers and palm clear of the object, the grip holds
// the weight), T · it centred on its pads within max_recentring_m (a parallel gripper centres
// what it grips, so a goal off its pads' midpoint cannot be reached). Where on the object the
// source hand was weighs most; its orientation only breaks near ties, as another hand's frame has
// other axes. Level I tasks carry no contact regions, so none enter the distance.
#include <optional>
#include <string>
#include <vector>

#include "core/mesh.h"
#include "core/pose.h"
#include "fixtures/gripper_model.h"
#include "planning/antipodal_grasps.h"

namespace ihm::planning {

struct AdaptationOptions {
  double rotation_weight_m_per_rad = 0.01;
  double max_recentring_m = 0.001;
  int approach_angles = 12;       // turns of each sampled pinch about its closing axis
  GraspSamplingOptions sampling;  // friction, clearance and mass for PinchAt
};

// The pinches a gripper can make on an object, the candidates for every task on it.
struct PinchCandidates {
  std::vector<AntipodalGrasp> pinches;  // each valid (PinchAt) and centred on its pads
  int sampled = 0;                      // antipodal grasps sampled, before the turns
};
PinchCandidates CandidatePinches(const TriangleMesh& mesh_O, const Eigen::Vector3d& com_O,
                                 const fixtures::GripperModel& gripper,
                                 const AdaptationOptions& options);

struct Adaptation {
  Pose T;                     // H_d · H_i⁻¹ of the source task
  Pose X_OH_initial;          // H_i^rob
  Pose X_OH_desired;          // T · H_i^rob
  double position_m = 0.0;    // ‖s^rob − s_i‖
  double rotation_rad = 0.0;  // ∠(R^rob, R_i)
  // Where the pads touch at H_i^rob and at T · H_i^rob: finger 0 (−z side), then finger 1.
  Eigen::Vector3d contacts_initial_O[2];
  Eigen::Vector3d contacts_desired_O[2];
};

// The adaptation of the change H_i → H_d, or why there is none.
struct AdaptationResult {
  std::optional<Adaptation> adaptation;
  std::string why_not;
};
AdaptationResult AdaptChange(const Pose& X_OH_i, const Pose& X_OH_d,
                             const PinchCandidates& candidates, const TriangleMesh& mesh_O,
                             const Eigen::Vector3d& com_O, const fixtures::GripperModel& gripper,
                             const AdaptationOptions& options);

}  // namespace ihm::planning
