#include "core/mesh_query.h"

#include <cmath>
#include <limits>
#include <numbers>

namespace ihm {

Eigen::Vector3d ClosestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + (d1 / (d1 - d3)) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  }
  const double denom = va + vb + vc;
  if (denom == 0.0) return a;  // degenerate triangle: every corner is as close
  const double v = vb / denom, w = vc / denom;
  return a + v * ab + w * ac;
}

SurfacePoint ClosestSurfacePoint(const TriangleMesh& mesh, const Eigen::Vector3d& p_M) {
  SurfacePoint best;
  best.distance = std::numeric_limits<double>::infinity();
  for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
    const auto& face = mesh.faces[f];
    const Eigen::Vector3d q = ClosestPointOnTriangle(
        p_M, mesh.vertices[face[0]], mesh.vertices[face[1]], mesh.vertices[face[2]]);
    const double d = (q - p_M).norm();
    if (d < best.distance) best = {q, f, d};
  }
  return best;
}

double WindingNumber(const TriangleMesh& mesh, const Eigen::Vector3d& p_M) {
  double total = 0.0;
  for (const auto& face : mesh.faces) {
    const Eigen::Vector3d a = mesh.vertices[face[0]] - p_M;
    const Eigen::Vector3d b = mesh.vertices[face[1]] - p_M;
    const Eigen::Vector3d c = mesh.vertices[face[2]] - p_M;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    // Solid angle of the triangle seen from p (Van Oosterom & Strackee 1983).
    const double numerator = a.dot(b.cross(c));
    const double denominator = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
    total += 2.0 * std::atan2(numerator, denominator);
  }
  return total / (4.0 * std::numbers::pi);
}

Eigen::Vector3d MeanNormalNear(const TriangleMesh& mesh, const Eigen::Vector3d& p_M,
                               double radius) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& face : mesh.faces) {
    const Eigen::Vector3d& a = mesh.vertices[face[0]];
    const Eigen::Vector3d& b = mesh.vertices[face[1]];
    const Eigen::Vector3d& c = mesh.vertices[face[2]];
    if ((ClosestPointOnTriangle(p_M, a, b, c) - p_M).norm() > radius) continue;
    sum += (b - a).cross(c - a);  // twice the area times the unit normal
  }
  const double length = sum.norm();
  return length > 0.0 ? Eigen::Vector3d(sum / length) : Eigen::Vector3d::Zero();
}

}  // namespace ihm
