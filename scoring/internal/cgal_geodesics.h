#pragma once
// The one translation unit that includes CGAL (it costs ~15 s and ~1 GB to compile): geodesic
// distances on a triangle mesh, exact (Surface_mesh_shortest_path, Xin–Wang / Chen–Han window
// propagation) and approximate (Heat_method_3 on the intrinsic Delaunay triangulation). The
// interface uses plain index arrays; no CGAL type leaves cgal_geodesics.cc.
#include <memory>
#include <vector>

#include "core/mesh.h"

namespace ihm::scoring::internal {

// Heat-method distances with the factorisation done once per mesh. The mesh must be a manifold
// triangle mesh without degenerate faces. Not thread-safe: one instance per thread.
class HeatGeodesics {
 public:
  explicit HeatGeodesics(const TriangleMesh& mesh);
  ~HeatGeodesics();
  HeatGeodesics(const HeatGeodesics&) = delete;
  HeatGeodesics& operator=(const HeatGeodesics&) = delete;

  // Distance from the nearest source vertex, one per mesh vertex (a multi-source field: one solve).
  std::vector<double> DistancesFrom(const std::vector<int>& sources);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Exact polyhedral geodesic distance from the nearest source vertex to each query vertex.
// Builds the shortest-path sequence tree from all sources at once. Queries unreachable from
// every source come back as +infinity.
std::vector<double> ExactGeodesics(const TriangleMesh& mesh, const std::vector<int>& sources,
                                   const std::vector<int>& queries);

}  // namespace ihm::scoring::internal
