#pragma once
// Signed distance to a triangle mesh's surface: the closest point, found in a bounding-volume
// hierarchy, and its side, from the angle-weighted pseudonormal of the closest feature (face,
// edge or vertex; Bærentzen and Aanæs 2005), exact for a closed, outward-wound mesh. The rule
// checker's geometric cross-check measures body against body with it.
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/mesh.h"
#include "core/triangle_bvh.h"

namespace ihm {

struct SignedSurfacePoint {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();    // on the surface, mesh frame
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // outward, the closest feature's pseudonormal
  double distance = 0.0;                              // negative inside the mesh
};

class MeshDistance {
 public:
  explicit MeshDistance(TriangleMesh mesh);

  const TriangleMesh& mesh() const { return mesh_; }
  const TriangleBvh& bvh() const { return bvh_; }
  const Eigen::AlignedBox3d& bounds() const { return bounds_; }
  // Outward unit normal at each vertex (its pseudonormal).
  const std::vector<Eigen::Vector3d>& vertex_normals() const { return vertex_normals_; }

  // The surface point nearest p_M with its signed distance, or none when p_M lies outside and
  // farther than max_distance. A point inside deeper than that is answered with -max_distance
  // and the surface point straight above it (+z): a body wholly inside another overlaps it at
  // least that much, it is not "far".
  std::optional<SignedSurfacePoint> Closest(const Eigen::Vector3d& p_M, double max_distance) const;

 private:
  Eigen::Vector3d PseudoNormal(int face, const Eigen::Vector3d& q) const;

  TriangleMesh mesh_;
  TriangleBvh bvh_;
  Eigen::AlignedBox3d bounds_;
  std::vector<Eigen::Vector3d> face_normals_;
  std::vector<Eigen::Vector3d> vertex_normals_;
  std::vector<std::array<Eigen::Vector3d, 3>> edge_normals_;  // per face: edges 01, 12, 20
};

}  // namespace ihm
