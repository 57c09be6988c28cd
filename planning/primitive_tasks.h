#pragma once
// The strategy task suite's grasp pairs (issue 6): for one object and gripper, an initial
// antipodal grasp and a desired one that differs from it by one primitive change a parallel
// gripper can make in hand.
//   pivot θ  — the hand turns by θ about its closing axis z (the object turns about the line
//              through the pads): H_d = H_i · Rz(θ); the contacts stay. The initial grasp holds
//              the object at least 3 cm from its centre of mass, so that gravity can turn it.
//   slide d  — the hand moves by d in the pad plane (its x or y axis): the contacts move by d.
//   flip 180 — the hand turns half a turn about its approach axis x: the fingers swap faces.
//   flip 90  — the grasp moves to a face pair whose closing axis is at 90° (±20°) to the first.
// Every desired grasp is antipodal, inside the stroke and clear of the hand like the initial one.
#include <optional>
#include <string>
#include <vector>

#include "core/mesh.h"
#include "core/pose.h"
#include "fixtures/gripper_model.h"
#include "planning/antipodal_grasps.h"

namespace ihm::planning {

enum class PrimitiveKind { kPivot, kSlide, kFlip };
const char* PrimitiveKindName(PrimitiveKind kind);

struct Primitive {
  PrimitiveKind kind = PrimitiveKind::kPivot;
  double amount = 0.0;       // degrees for pivot and flip, metres for slide
  std::string name() const;  // "pivot-30", "slide-0.02", "flip-180"
};

// The suite's changes: pivot 30, 60, 90°; slide 1–5 cm; flip 90 and 180°.
std::vector<Primitive> DefaultPrimitives();

struct PrimitiveGrasps {
  AntipodalGrasp initial;
  AntipodalGrasp desired;
};

// The best-ranked initial grasp for which the change gives a valid desired grasp; none when no
// sampled grasp allows it. `grasps` is SampleAntipodalGrasps' list for this mesh and gripper.
// With `pushable_slides`, a slide only where a push can make it: the object reaches past the
// hand that way by more than d and 5 mm (LeavesRoomToPush), over every initial grasp in turn.
std::optional<PrimitiveGrasps> MakePrimitive(
    const TriangleMesh& mesh_O, const Eigen::Vector3d& com_O, const fixtures::GripperModel& gripper,
    const std::vector<AntipodalGrasp>& grasps, const Primitive& primitive,
    const GraspSamplingOptions& options = {}, bool pushable_slides = false);

// Whether a support on the object's end along `direction_H` (in the pad plane) leaves room to
// push the hand at `grasp` by `slide_m` that way: the object reaches past the palm and fingers
// by more than the slide and 5 mm (the 3 mm the push leaves short of the support, and setup noise).
bool LeavesRoomToPush(const TriangleMesh& mesh_O, const fixtures::GripperModel& gripper,
                      const AntipodalGrasp& grasp, const Eigen::Vector3d& direction_H,
                      double slide_m);

}  // namespace ihm::planning
