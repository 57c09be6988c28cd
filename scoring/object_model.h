#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/mesh.h"
#include "core/pose.h"
#include "scoring/spatial_index.h"

namespace ihm::scoring {

namespace internal {
class HeatGeodesics;
}

enum class GeodesicMethod {
  kExact,  // CGAL Surface_mesh_shortest_path on the whole mesh: exact, ~1 s a trial
  kHeat,   // heat method, then exact distances on a local patch for the reached vertices that
           // could hold the maximum (see docs/scoring.md): the default, exact in practice
  kHeatUnrefined,  // the heat method's estimate alone: for measuring what the refinement buys
};
const char* GeodesicMethodName(GeodesicMethod method);

// A largest-of-smallest geodesic distance, or why there is none.
struct GeodesicResult {
  std::optional<double> value_m;
  std::string reason;  // set when value_m is empty
};

// What the distance to a set of object vertices (a desired region V_c) needs for every trial,
// prepared once: the sources on the geodesic mesh, their components, and per vertex the heat
// estimate of the geodesic distance to them and the Euclidean distance to them.
struct SourceField {
  std::vector<int> sources;  // geodesic-mesh vertex ids
  std::vector<int> source_components;
  std::vector<double> heat_m;
  std::vector<double> euclidean_m;
};

// Everything scoring needs of one object, computed once and reused for every trial: the mesh in
// the task frame O, a k-d tree over its vertices, a BVH over its faces, G_min, and the geodesic
// machinery (a mesh with coincident vertices merged, its components, the heat factorisation).
// Not thread-safe (the heat solver keeps state): one per thread.
class ObjectModel {
 public:
  // mesh_M: the object mesh in its file frame; X_MO: the task frame in that frame.
  ObjectModel(const TriangleMesh& mesh_M, const Pose& X_MO);
  ~ObjectModel();

  const TriangleMesh& mesh() const { return mesh_O_; }
  // The paper's min-vertex(): the object vertex nearest to p_O, among the vertices of the cleaned
  // surface (the first mesh vertex at that position).
  int NearestVertex(const Eigen::Vector3d& p_O) const {
    return vertices_of_geodesic_[vertex_index_.Nearest(p_O)][0];
  }
  // G_min: the distance between the two closest distinct vertex positions of the cleaned surface.
  double g_min_m() const { return g_min_m_; }
  int components() const { return component_count_; }
  // Faces left out of the geodesic mesh beyond the collapsed ones (non-manifold input).
  int geodesic_faces_dropped() const { return geodesic_faces_dropped_; }

  // The paper's intersect(other, O): points of the object surface where `other_O` (a mesh already
  // in O) penetrates it or comes within `tolerance_m` of it.
  std::vector<Eigen::Vector3d> IntersectionPoints(const TriangleMesh& other_O,
                                                  double tolerance_m) const;

  // The distance field of a vertex set (indices of mesh()); one heat solve.
  SourceField PrepareSources(const std::vector<int>& vertices);
  // max over queries of (min over sources of the geodesic distance); vertex indices of mesh().
  GeodesicResult MaxMinGeodesic(const SourceField& field, const std::vector<int>& queries,
                                GeodesicMethod method) const;
  // The same, preparing the sources on the way.
  GeodesicResult MaxMinGeodesic(const std::vector<int>& sources, const std::vector<int>& queries,
                                GeodesicMethod method);
  // Vertices whose exact geodesic distance from the vertex nearest to center_O is <= radius_m.
  std::vector<int> GeodesicDisc(const Eigen::Vector3d& center_O, double radius_m) const;

 private:
  // Exact distances from `sources` to `queries` (geodesic-mesh ids, all within spread_m of
  // `centre`), computed on the patch of faces a geodesic no longer than bound_m can cross and so
  // certified exact; a longer answer is redone once with its own length as the bound.
  // to_sources_m: every vertex's Euclidean distance to the nearest source.
  std::vector<double> LocalExact(const std::vector<int>& sources,
                                 const std::vector<double>& to_sources_m,
                                 const std::vector<int>& queries, const Eigen::Vector3d& centre,
                                 double spread_m, double bound_m) const;
  // Exact distances from one source to queries, +infinity for those farther than radius_m.
  std::vector<double> LocalExactFromSource(int source, const std::vector<int>& queries,
                                           double radius_m) const;
  std::vector<int> GeodesicIds(const std::vector<int>& vertices) const;

  TriangleMesh mesh_O_;
  PointKdTree vertex_index_;  // over geodesic_mesh_ vertices
  TriangleBvh face_index_;
  double g_min_m_ = 0.0;

  // Geodesic mesh: coincident vertices merged, faces collapsed by it dropped (a scan's zero-length
  // edges would otherwise give the heat method zero-area triangles).
  TriangleMesh geodesic_mesh_;
  std::vector<int> geodesic_of_vertex_;                 // mesh_O_ vertex → geodesic vertex
  std::vector<std::vector<int>> vertices_of_geodesic_;  // geodesic vertex → mesh_O_ vertices
  std::vector<std::vector<int>> faces_of_geodesic_vertex_;
  std::vector<int> component_of_;  // per geodesic vertex
  int component_count_ = 0;
  double max_edge_m_ = 0.0;
  int geodesic_faces_dropped_ = 0;
  double heat_slack_m_ = 0.001;  // absolute trust margin of heat estimates (a few edge lengths)
  std::unique_ptr<internal::HeatGeodesics> heat_;
};

}  // namespace ihm::scoring
