#pragma once
// A bounding-volume hierarchy over a mesh's triangles, built once and only read afterwards:
// which faces a box overlaps (candidate face pairs of scoring's intersect()), where a ray first
// crosses the surface (the opposite finger of a pinch, planning/) and the nearest surface point
// (the rule checker's distances, core/mesh_distance.h).
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/mesh.h"
#include "core/mesh_query.h"

namespace ihm {

struct RayHit {
  double t = 0.0;  // origin + t · direction, in the direction's units
  int face = -1;
};

// Where the ray origin + t·direction (t > 1e-7) crosses face f, by Möller–Trumbore; none when
// it misses or runs parallel to the face.
std::optional<double> RayCrossesFace(const TriangleMesh& mesh, int f, const Eigen::Vector3d& origin,
                                     const Eigen::Vector3d& direction);

// The first face the ray crosses, by a scan over all faces (O(F)); the lowest face index wins a
// tie.
std::optional<RayHit> FirstRayHit(const TriangleMesh& mesh, const Eigen::Vector3d& origin,
                                  const Eigen::Vector3d& direction);

class TriangleBvh {
 public:
  explicit TriangleBvh(const TriangleMesh& mesh);

  // Faces whose bounding box overlaps `box` (appended to *faces).
  void Overlapping(const Eigen::AlignedBox3d& box, std::vector<int>* faces) const;
  // FirstRayHit's answer (the same face, ties included) in O(log F) for a typical ray; `mesh`
  // is the one the hierarchy was built from.
  std::optional<RayHit> FirstHit(const TriangleMesh& mesh, const Eigen::Vector3d& origin,
                                 const Eigen::Vector3d& direction) const;
  // The surface point nearest p within max_distance (branch and bound), or none; `mesh` is the
  // one the hierarchy was built from.
  std::optional<SurfacePoint> Closest(const TriangleMesh& mesh, const Eigen::Vector3d& p,
                                      double max_distance) const;

 private:
  struct Node {
    Eigen::AlignedBox3d box;
    int first = 0;  // leaf: range in order_
    int count = 0;  // 0 for inner nodes
    int left = -1, right = -1;
  };
  int Build(int begin, int end);

  std::vector<Eigen::AlignedBox3d> face_boxes_;
  std::vector<Eigen::Vector3d> centroids_;
  std::vector<int> order_;
  std::vector<Node> nodes_;
  int root_ = -1;
};

}  // namespace ihm
