#include "planning/task_adaptation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

namespace ihm::planning {
namespace {

// The pinch PinchAt finds at X_OH, when it is centred there (within the options' recentring).
std::optional<AntipodalGrasp> CentredPinchAt(const TriangleMesh& mesh_O,
                                             const Eigen::Vector3d& com_O,
                                             const fixtures::GripperModel& gripper,
                                             const Pose& X_OH, const AdaptationOptions& options) {
  std::optional<AntipodalGrasp> pinch = PinchAt(mesh_O, com_O, gripper, X_OH, options.sampling);
  if (!pinch || (pinch->X_OH.translation() - X_OH.translation()).norm() > options.max_recentring_m)
    return std::nullopt;
  return pinch;
}

}  // namespace

PinchCandidates CandidatePinches(const TriangleMesh& mesh_O, const Eigen::Vector3d& com_O,
                                 const fixtures::GripperModel& gripper,
                                 const AdaptationOptions& options) {
  PinchCandidates out;
  const std::vector<AntipodalGrasp> sampled =
      SampleAntipodalGrasps(mesh_O, com_O, gripper, options.sampling);
  out.sampled = static_cast<int>(sampled.size());
  for (const AntipodalGrasp& grasp : sampled) {
    for (int k = 0; k < options.approach_angles; ++k) {
      const double angle = 2.0 * M_PI * k / options.approach_angles;
      const Pose X_OH(grasp.X_OH.translation(),
                      grasp.X_OH.rotation() *
                          Eigen::Quaterniond(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ())));
      if (auto pinch = CentredPinchAt(mesh_O, com_O, gripper, X_OH, options))
        out.pinches.push_back(*pinch);
    }
  }
  return out;
}

AdaptationResult AdaptChange(const Pose& X_OH_i, const Pose& X_OH_d,
                             const PinchCandidates& candidates, const TriangleMesh& mesh_O,
                             const Eigen::Vector3d& com_O, const fixtures::GripperModel& gripper,
                             const AdaptationOptions& options) {
  AdaptationResult result;
  if (candidates.pinches.empty()) {
    result.why_not = "the " + gripper.preset + " has no pinch of this object that holds it (" +
                     std::to_string(candidates.sampled) + " antipodal grasps sampled)";
    return result;
  }
  const Pose T = X_OH_d * X_OH_i.inverse();
  auto distance = [&](const AntipodalGrasp& g) {
    return (g.X_OH.translation() - X_OH_i.translation()).norm() +
           options.rotation_weight_m_per_rad * g.X_OH.rotation().angularDistance(X_OH_i.rotation());
  };
  std::vector<std::size_t> order(candidates.pinches.size());
  std::iota(order.begin(), order.end(), 0);
  std::vector<double> d(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) d[k] = distance(candidates.pinches[k]);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return d[a] < d[b]; });
  int not_pinches = 0, off_centre = 0;
  double least_recentring_m = 1e9;
  for (const std::size_t k : order) {
    const Pose& X_OH_rob = candidates.pinches[k].X_OH;
    const Pose X_OH_d_rob = T * X_OH_rob;
    const std::optional<AntipodalGrasp> goal =
        PinchAt(mesh_O, com_O, gripper, X_OH_d_rob, options.sampling);
    if (!goal) {
      ++not_pinches;
      continue;
    }
    const double recentring_m = (goal->X_OH.translation() - X_OH_d_rob.translation()).norm();
    if (recentring_m > options.max_recentring_m) {
      ++off_centre;
      least_recentring_m = std::min(least_recentring_m, recentring_m);
      continue;
    }
    Adaptation a;
    a.T = T;
    a.X_OH_initial = X_OH_rob;
    a.X_OH_desired = X_OH_d_rob;
    a.position_m = (X_OH_rob.translation() - X_OH_i.translation()).norm();
    a.rotation_rad = X_OH_rob.rotation().angularDistance(X_OH_i.rotation());
    for (int f = 0; f < 2; ++f) {
      a.contacts_initial_O[f] = candidates.pinches[k].contact_O[f];
      a.contacts_desired_O[f] = goal->contact_O[f];
    }
    result.adaptation = a;
    return result;
  }
  char text[400];
  std::snprintf(text, sizeof text,
                "none of the %zu pinches the %s can make on the object is one after the change "
                "T = H_d * inverse(H_i): %d would leave no pinch there (no facing surfaces for "
                "both pads within the stroke, or the hand in the object), %d a pinch off the "
                "pads' midpoint by more than %.1f mm (the least %.1f mm)",
                candidates.pinches.size(), gripper.preset.c_str(), not_pinches, off_centre,
                options.max_recentring_m * 1000, off_centre ? least_recentring_m * 1000 : 0.0);
  result.why_not = text;
  return result;
}

}  // namespace ihm::planning
