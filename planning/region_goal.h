#pragma once
// A Level II goal as the manipulation graph tests it: the desired contact region C_d on the
// object's surface, in the task frame O (paper Sec. II-A: the contacts matter, the hand pose is
// free).
#include <vector>

#include <Eigen/Core>

#include "core/mesh.h"
#include "core/task.h"

namespace ihm::planning {

struct RegionGoal {
  TriangleMesh surface_O;                  // a region given as faces or as a mesh
  std::vector<Eigen::Vector3d> centres_O;  // a region given as discs round the listed contacts
  double radius_m = 0.0;                   // the discs' (Euclidean here: the planner's test)

  // How far p_O lies outside the region: 0 on it or within a disc.
  double Outside(const Eigen::Vector3d& p_O) const;
};

// C_d of `grasp` (which must have a contact_region) on `mesh_O`, the object mesh in O with the
// file's faces: a region mesh is read from the task's folder and carried into O by X_MO. Throws
// InputError naming the task file for a face index the mesh lacks.
RegionGoal RegionGoalOf(const Task& task, const GraspSpec& grasp, const TriangleMesh& mesh_O);

}  // namespace ihm::planning
