#pragma once
// The geometry toss plans with: the object as boxes, what the opening or spinning hand would
// strike, where the open hand backs off to, how a free spin's axis strays.
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "core/mesh.h"
#include "core/pose.h"
#include "fixtures/gripper_model.h"
#include "strategies/internal/motion.h"

namespace ihm::strategies::internal {

// The object as boxes in its frame O: slabs of its vertices across its longest extent, so a long
// or curved object (spatula, banana) is not one box that the open hand could never clear.
std::vector<Box> ObjectBoxes(const TriangleMesh& mesh_O, int slabs);

// How far from the grasp axis the nearest part of the object lies that the fingers of a hand at
// X_OH, closed to width_m, would strike as they open to the full stroke: a part behind a finger
// (a wing beside the grasped fin) within the stroke beyond its outer face, and within its length
// and width widened by 2 mm (the collision pieces reach a little past the scan).
// Nothing when the opening is clear.
std::optional<double> StruckByOpening(const TriangleMesh& mesh_O,
                                      const fixtures::GripperModel& gripper, const Pose& X_OH,
                                      double width_m);

// The first turn about the hand's z axis, of those in 16 steps up to turn_rad, at which a vertex
// of the object (held at X_HO) would be over 2 mm inside the open hand's palm or
// fingers; nothing if none is, or if one is before it turns. A spin turns the object that way
// in the open hand; a vertex that only grazes them is the scan's, not the hulls' that collide.
std::optional<double> SpinStrikesHand(const TriangleMesh& mesh_O,
                                      const fixtures::GripperModel& gripper, const Pose& X_HO,
                                      double turn_rad);

// The hand backed off along its approach axis (−x) from X_OH until it can turn freely about
// that axis: its fingertips `clearance_m` behind every vertex of the object within reach of its
// turning boxes, and its boxes clear of the object's; nothing if not within 30 cm.
std::optional<Pose> BackedOff(const Pose& X_OH, const std::vector<Box>& hand_H,
                              const TriangleMesh& mesh_O, const std::vector<Box>& object_O,
                              double clearance_m);

// How far the axis a free object is spun about (axis_O, its own frame) strays from where it
// started in duration_s (radians): torque-free, by Euler's equations (RK4, 1 ms steps) about
// the centre of mass with inertia I_O. Zero about a principal axis; a banana spun about its
// grasp axis tumbles.
double SpinAxisStray(const Eigen::Matrix3d& I_O, const Eigen::Vector3d& axis_O, double spin_rad_s,
                     double duration_s);

}  // namespace ihm::strategies::internal
