#include "scoring/contact_error.h"

#include <algorithm>
#include <limits>
#include <set>
#include <sstream>

#include "core/input_error.h"

namespace ihm::scoring {
namespace {

void AddNearestVertices(const ObjectModel& object, const std::vector<Eigen::Vector3d>& points,
                        std::set<int>* out) {
  for (const auto& p : points) out->insert(object.NearestVertex(p));
}

}  // namespace

std::vector<int> RegionVertices(ObjectModel& object, const Task& task, const GraspSpec& grasp,
                                MeshCache& meshes, double tolerance_m) {
  if (!grasp.contact_region) return {};
  const ContactRegion& region = *grasp.contact_region;
  std::set<int> vertices;
  switch (region.kind) {
    case ContactRegion::Kind::kFaces:
      // The region's own faces are the intersection; their corners are their nearest vertices.
      for (int f : region.faces) {
        if (f >= static_cast<int>(object.mesh().faces.size())) {
          throw InputError(task.file.string(), "contact_region.faces",
                           "face " + std::to_string(f) + " does not exist");
        }
        for (int v : object.mesh().faces[f]) vertices.insert(v);
      }
      break;
    case ContactRegion::Kind::kMesh: {
      const auto region_M = meshes.Get(task.ResolvePath(region.mesh));
      const TriangleMesh region_O = Transformed(*region_M, task.object.X_MO.inverse());
      AddNearestVertices(object, object.IntersectionPoints(region_O, tolerance_m), &vertices);
      break;
    }
    case ContactRegion::Kind::kAroundContacts:
      for (const auto& c : grasp.contacts_O) {
        for (int v : object.GeodesicDisc(c, region.radius_m)) vertices.insert(v);
      }
      break;
  }
  return {vertices.begin(), vertices.end()};
}

std::vector<int> ReachedVertices(ObjectModel& object, const std::vector<LinkContact>& contacts,
                                 const std::filesystem::path& base_dir, MeshCache& meshes,
                                 std::vector<std::string>* remarks, double tolerance_m) {
  std::set<int> vertices;
  for (const auto& contact : contacts) {
    const std::size_t before = vertices.size();
    if (contact.mesh) {
      const std::filesystem::path file = contact.mesh->is_absolute()
                                             ? *contact.mesh
                                             : (base_dir / *contact.mesh).lexically_normal();
      const TriangleMesh link_O = Transformed(*meshes.Get(file), *contact.X_OL);
      AddNearestVertices(object, object.IntersectionPoints(link_O, tolerance_m), &vertices);
    }
    AddNearestVertices(object, contact.points_O, &vertices);
    if (remarks == nullptr) continue;
    if (vertices.size() == before && contact.points_O.empty()) {
      remarks->push_back(contact.link + " does not touch the object within the touch tolerance");
    }
    for (const auto& p : contact.points_O) {
      const double d = (object.mesh().vertices[object.NearestVertex(p)] - p).stableNorm();
      if (d > kFarContact_m) {
        std::ostringstream remark;
        remark.precision(3);
        remark << contact.link << ": a contact point lies " << d * 1000
               << " mm from the object (wrong frame?)";
        remarks->push_back(remark.str());
      }
    }
  }
  return {vertices.begin(), vertices.end()};
}

PreparedRegion PrepareRegion(ObjectModel& object, std::vector<int> region_vertices) {
  PreparedRegion region;
  region.vertices = std::move(region_vertices);
  region.field = object.PrepareSources(region.vertices);
  for (int v : region.vertices) region.points.push_back(object.mesh().vertices[v]);
  return region;
}

ContactError ContactRegionError(const ObjectModel& object, const PreparedRegion& region,
                                const std::vector<int>& reached_vertices, GeodesicMethod method) {
  ContactError e;
  if (region.vertices.empty() || reached_vertices.empty()) {
    const std::string reason = region.vertices.empty()
                                   ? "undefined: the desired contact region holds no object vertex"
                                   : "undefined: no reached contact touches the object";
    e.g_euc_reason = e.g_geo_reason = reason;
    return e;
  }
  const PointKdTree region_index(region.points);
  double g_euc = 0.0;
  for (int v : reached_vertices) {
    const Eigen::Vector3d& p = object.mesh().vertices[v];
    g_euc = std::max(g_euc, (region.points[region_index.Nearest(p)] - p).norm());
  }
  e.g_euc_m = g_euc;

  const GeodesicResult geo = object.MaxMinGeodesic(region.field, reached_vertices, method);
  e.g_geo_m = geo.value_m;
  if (!geo.value_m) e.g_geo_reason = "undefined: " + geo.reason;
  return e;
}

ContactError ContactRegionError(ObjectModel& object, const std::vector<int>& region_vertices,
                                const std::vector<int>& reached_vertices, GeodesicMethod method) {
  return ContactRegionError(object, PrepareRegion(object, region_vertices), reached_vertices,
                            method);
}

}  // namespace ihm::scoring
