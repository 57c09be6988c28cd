#include "planning/region_goal.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/check.h"
#include "core/input_error.h"
#include "core/mesh_io.h"
#include "core/mesh_query.h"

namespace ihm::planning {

double RegionGoal::Outside(const Eigen::Vector3d& p_O) const {
  double outside = INFINITY;
  for (const Eigen::Vector3d& c : centres_O)
    outside = std::min(outside, std::max(0.0, (p_O - c).norm() - radius_m));
  for (const auto& f : surface_O.faces) {
    const Eigen::Vector3d q = ClosestPointOnTriangle(
        p_O, surface_O.vertices[f[0]], surface_O.vertices[f[1]], surface_O.vertices[f[2]]);
    outside = std::min(outside, (p_O - q).norm());
  }
  return outside;
}

RegionGoal RegionGoalOf(const Task& task, const GraspSpec& grasp, const TriangleMesh& mesh_O) {
  IHM_DEMAND(grasp.contact_region.has_value());
  const ContactRegion& region = *grasp.contact_region;
  RegionGoal goal;
  switch (region.kind) {
    case ContactRegion::Kind::kAroundContacts:
      goal.centres_O = grasp.contacts_O;
      goal.radius_m = region.radius_m;
      break;
    case ContactRegion::Kind::kFaces:
      goal.surface_O.vertices = mesh_O.vertices;
      for (int f : region.faces) {
        if (f < 0 || f >= static_cast<int>(mesh_O.faces.size())) {
          throw InputError(task.file.string(), "contact_region.faces",
                           "face " + std::to_string(f) + " does not exist");
        }
        goal.surface_O.faces.push_back(mesh_O.faces[f]);
      }
      break;
    case ContactRegion::Kind::kMesh:
      goal.surface_O =
          Transformed(LoadMesh(task.ResolvePath(region.mesh)), task.object.X_MO.inverse());
      break;
  }
  return goal;
}

}  // namespace ihm::planning
