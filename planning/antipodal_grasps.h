#pragma once
// Antipodal grasps of a parallel-jaw gripper on an object mesh: pairs of surface points whose
// normals both lie inside the friction cone of the line joining them, closer than the gripper's
// stroke, with a hand pose whose fingers and palm clear the rest of the object.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/mesh.h"
#include "core/pose.h"
#include "core/triangle_bvh.h"
#include "fixtures/gripper_model.h"

namespace ihm::planning {

struct GraspSamplingOptions {
  int surface_samples = 3000;  // candidate first contacts, drawn area-weighted (rims are narrow)
  int approach_angles = 12;    // hand orientations tried about each contact line
  double friction = 0.5;       // cone half-angle atan(friction) at both contacts
  double clearance_m = 0.004;  // the stroke must exceed the width by this much
  // ... and the opening over the scan, its sweep widened by this, by twice this: the collision
  // hulls stand up to 3 mm off the scan (ihmbench objects), and the setup opens the hand over them.
  double hull_standoff_m = 0.003;
  double min_width_m = 0.002;
  std::uint64_t seed = 1;
  // The object's mass; when set, grasps whose grip could not hold its weight are left out
  // (GripHoldsWeight). 0: unknown, every grasp kept.
  double mass_kg = 0.0;
  // The mesh's bounding-volume hierarchy, when the caller keeps one: the same ray hits (ties
  // included) in O(log F) instead of a scan of every face.
  const TriangleBvh* bvh = nullptr;
};

struct AntipodalGrasp {
  Pose X_OH;                     // hand frame H in the object frame O (formats/README.md)
  Eigen::Vector3d contact_O[2];  // where finger 0 (−z side) and finger 1 (+z side) touch
  double width_m = 0.0;
  double alignment = 0.0;       // the smaller cos(normal, contact line) of the two contacts
  double com_distance_m = 0.0;  // from the centre of mass to the contact line
  // The smaller side of the smaller contact patch: how far the surface within 0.5 mm of a pad
  // plane spreads across that pad. A patch resists twisting and tilting; a point does not.
  double contact_patch_m = 0.0;
  // Half the diagonal of that patch: the lever of the pads' friction against a twist about the
  // contact line.
  double twist_radius_m = 0.0;
  double cost_m() const;  // the ranking below
};

// Whether the gripper's full grip holds an object of options.mass_kg at `grasp` in any orientation
// of the hand: its weight within the pads' friction (2 μ F) by a factor 1.5, and the weight's
// largest torque about the contact line, W · com_distance_m, within that friction at the patch's
// corners, 2 μ F · twist_radius_m. In the YuMi's 20 N a 0.51 kg sugar box needing 1.5 times that
// slipped 29 mm in the initial hold, a 0.60 kg mustard bottle needing 4.8 times 2 mm; the shipped
// suite's grasps need at most 0.63 (the tuna can's rim).
bool GripHoldsWeight(const AntipodalGrasp& grasp, const fixtures::GripperModel& gripper,
                     const GraspSamplingOptions& options);

// Collision-free antipodal grasps, best first: by cost_m() = the contact line's distance from the
// centre of mass, plus twice the shortfall of the contact patch below 6 mm (a grasp on a
// rounded edge tilts under gravity however central it is). `mesh_O` is the object's surface in its
// task frame O, closed and outward wound; `com_O` its centre of mass. Deterministic for a given
// seed. With a mass, only those whose grip holds it (GripHoldsWeight).
std::vector<AntipodalGrasp> SampleAntipodalGrasps(const TriangleMesh& mesh_O,
                                                  const Eigen::Vector3d& com_O,
                                                  const fixtures::GripperModel& gripper,
                                                  const GraspSamplingOptions& options = {});

// The first of `presets` (give them smallest stroke first) with an antipodal grasp of the object,
// and its grasps; `grasps` is empty when none has one.
struct GripperGrasps {
  fixtures::GripperModel gripper;
  std::vector<AntipodalGrasp> grasps;
};
GripperGrasps GraspsForSmallestGripper(const TriangleMesh& mesh_O, const Eigen::Vector3d& com_O,
                                       const std::vector<std::string>& presets,
                                       const GraspSamplingOptions& options = {});

// The grasp of a hand at X_OH_guess closing its pads along its z axis from fully open: the first
// surface each pad meets must face it (inside the friction cone of z), the width fit the stroke
// less the clearance, and the hand at the pads' midpoint (X_OH_guess's orientation) clear the
// object, and, with a mass, its grip hold it (GripHoldsWeight). None otherwise.
std::optional<AntipodalGrasp> PinchAt(const TriangleMesh& mesh_O, const Eigen::Vector3d& com_O,
                                      const fixtures::GripperModel& gripper, const Pose& X_OH_guess,
                                      const GraspSamplingOptions& options = {});

// See AntipodalGrasp::contact_patch_m.
double ContactPatch(const TriangleMesh& mesh_O, const fixtures::GripperModel& gripper,
                    const Pose& X_OH, double width_m);
// Both sides of that patch, the smaller first.
Eigen::Vector2d ContactPatchSides(const TriangleMesh& mesh_O, const fixtures::GripperModel& gripper,
                                  const Pose& X_OH, double width_m);

// How wide a hand at X_OH must open for its fingers to pass over `points_O`: the pads are centred
// on the hand origin, so twice the farthest of the points within the fingers' sweep along the
// closing axis (those the open fingers can reach), the sweep widened by `margin_m` on each side.
// The trial's setup opens the hand this wide over the scan and the hulls (margin 0).
double OpeningWidth(const std::vector<Eigen::Vector3d>& points_O,
                    const fixtures::GripperModel& gripper, const Pose& X_OH, double margin_m = 0.0);

// True when no object vertex lies inside the closed fingers (beyond their pads) or the palm of a
// hand at X_OH closed to width_m; `tolerance_m` lets curved surfaces brush the pads.
bool HandClearsObject(const TriangleMesh& mesh_O, const fixtures::GripperModel& gripper,
                      const Pose& X_OH, double width_m, double tolerance_m = 0.001);

}  // namespace ihm::planning
