#include "scoring/internal/cgal_geodesics.h"

#include <limits>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Heat_method_3/Surface_mesh_geodesic_distances_3.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_shortest_path.h>

namespace ihm::scoring::internal {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
using VertexIndex = Mesh::Vertex_index;
using HeatMethod =
    CGAL::Heat_method_3::Surface_mesh_geodesic_distances_3<Mesh,
                                                           CGAL::Heat_method_3::Intrinsic_Delaunay>;
using ShortestPathTraits = CGAL::Surface_mesh_shortest_path_traits<Kernel, Mesh>;
using ShortestPath = CGAL::Surface_mesh_shortest_path<ShortestPathTraits>;

Mesh ToCgal(const TriangleMesh& mesh) {
  Mesh out;
  out.reserve(mesh.vertices.size(), mesh.faces.size() * 3 / 2, mesh.faces.size());
  for (const auto& v : mesh.vertices) out.add_vertex(Kernel::Point_3(v.x(), v.y(), v.z()));
  // add_face refuses a face that would make a vertex non-manifold (a bow-tie); the caller hands
  // over oriented edge-manifold meshes, so such faces can only sit where two patches touch at a
  // corner, and leaving them out changes no distance inside a patch.
  for (const auto& f : mesh.faces)
    out.add_face(VertexIndex(f[0]), VertexIndex(f[1]), VertexIndex(f[2]));
  return out;
}

}  // namespace

struct HeatGeodesics::Impl {
  Mesh mesh;
  std::unique_ptr<HeatMethod> heat;
  Mesh::Property_map<VertexIndex, double> distance;
};

HeatGeodesics::HeatGeodesics(const TriangleMesh& mesh) : impl_(std::make_unique<Impl>()) {
  impl_->mesh = ToCgal(mesh);
  impl_->distance = impl_->mesh.add_property_map<VertexIndex, double>("v:ihm_distance", 0.0).first;
  impl_->heat = std::make_unique<HeatMethod>(impl_->mesh);
}

HeatGeodesics::~HeatGeodesics() = default;

std::vector<double> HeatGeodesics::DistancesFrom(const std::vector<int>& sources) {
  impl_->heat->clear_sources();
  for (int s : sources) impl_->heat->add_source(VertexIndex(s));
  impl_->heat->estimate_geodesic_distances(impl_->distance);
  std::vector<double> out(impl_->mesh.number_of_vertices());
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = impl_->distance[VertexIndex(static_cast<int>(i))];
  return out;
}

std::vector<double> ExactGeodesics(const TriangleMesh& mesh, const std::vector<int>& sources,
                                   const std::vector<int>& queries) {
  const Mesh cgal_mesh = ToCgal(mesh);
  ShortestPath paths(cgal_mesh);
  for (int s : sources) paths.add_source_point(VertexIndex(s));
  paths.build_sequence_tree();
  std::vector<double> out;
  out.reserve(queries.size());
  for (int q : queries) {
    const auto [distance, source] = paths.shortest_distance_to_source_points(VertexIndex(q));
    const bool reached = source != paths.source_points_end() && distance >= 0.0;
    out.push_back(reached ? distance : std::numeric_limits<double>::infinity());
  }
  return out;
}

}  // namespace ihm::scoring::internal
