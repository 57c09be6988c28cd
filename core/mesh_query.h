#pragma once
#include <Eigen/Core>

#include "core/mesh.h"

namespace ihm {

// The point of triangle (a, b, c) closest to p (Ericson, Real-Time Collision Detection §5.1.5).
Eigen::Vector3d ClosestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c);

struct SurfacePoint {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // on the surface, mesh frame
  int face = -1;
  double distance = 0.0;  // |p − point|
};

// The surface point nearest to p_M, by a scan over all faces (O(F); meant for a handful of
// queries, e.g. registering task contacts, not for per-trial scoring).
SurfacePoint ClosestSurfacePoint(const TriangleMesh& mesh, const Eigen::Vector3d& p_M);

// Generalised winding number of the surface around p_M (Jacobson et al. 2013): ≈1 inside a
// closed outward-wound mesh, ≈0 outside, robust to small holes and duplicated triangles.
double WindingNumber(const TriangleMesh& mesh, const Eigen::Vector3d& p_M);

// Area-weighted mean outward normal of the faces within `radius` of p_M: a normal estimate that
// smooths the scan noise of single triangles.
Eigen::Vector3d MeanNormalNear(const TriangleMesh& mesh, const Eigen::Vector3d& p_M, double radius);

}  // namespace ihm
