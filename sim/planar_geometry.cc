#include "sim/planar_geometry.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace ihm::sim {
namespace {

double Cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

}  // namespace

Pose PlanarPose::ToPose() const {
  return Pose({x, y, 0.0}, Eigen::Quaterniond(Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ())));
}

SplitPose SplitInPlane(const Pose& X_PA) {
  // Swing-twist: the twist is the rotation's part about z.
  const Eigen::Quaterniond q = X_PA.rotation();
  SplitPose out;
  const double twist_norm = std::hypot(q.w(), q.z());
  out.planar.theta = twist_norm < 1e-12 ? 0.0 : 2.0 * std::atan2(q.z(), q.w());
  out.planar.theta = std::remainder(out.planar.theta, 2.0 * M_PI);
  out.planar.x = X_PA.translation().x();
  out.planar.y = X_PA.translation().y();
  const Eigen::Quaterniond twist(Eigen::AngleAxisd(out.planar.theta, Eigen::Vector3d::UnitZ()));
  out.attitude = Pose({0.0, 0.0, X_PA.translation().z()}, (twist.inverse() * q).normalized());
  return out;
}

std::optional<Pose> PadPlaneFrame(const Pose& X_WH, const Eigen::Vector3d& gravity_W, double tolerance_rad) {
  if (gravity_W.norm() < 1e-9) return std::nullopt;
  const Eigen::Vector3d z = X_WH.rotation() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d up = -gravity_W.normalized();
  if (std::abs(z.dot(up)) > std::sin(tolerance_rad)) return std::nullopt;
  const Eigen::Vector3d y = (up - z * z.dot(up)).normalized();
  Eigen::Matrix3d R;
  R.col(0) = y.cross(z);
  R.col(1) = y;
  R.col(2) = z;
  return Pose(X_WH.translation(), Eigen::Quaterniond(R));
}

Polygon2 ConvexHull2(std::vector<Eigen::Vector2d> points) {
  // Andrew's monotone chain, on points snapped to a nanometre: rounding noise (a rotated box's
  // edge a few 1e-18 m off vertical) must not decide the order along x.
  for (auto& p : points) p = (p * 1e9).array().round().matrix() / 1e9;
  std::sort(points.begin(), points.end(), [](const auto& a, const auto& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  points.erase(std::unique(points.begin(), points.end()), points.end());
  if (points.size() < 3) return {};
  Polygon2 hull(2 * points.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    while (k >= 2 && Cross(hull[k - 2], hull[k - 1], points[i]) <= 1e-15) --k;
    hull[k++] = points[i];
  }
  for (std::size_t i = points.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && Cross(hull[k - 2], hull[k - 1], points[i]) <= 1e-15) --k;
    hull[k++] = points[i];
  }
  hull.resize(k - 1);
  if (hull.size() < 3) return {};
  return hull;
}

Polygon2 SectionAtZ0(const TriangleMesh& hull_P) {
  std::vector<Eigen::Vector2d> points;
  for (const auto& f : hull_P.faces) {
    for (int e = 0; e < 3; ++e) {
      const Eigen::Vector3d& a = hull_P.vertices[f[e]];
      const Eigen::Vector3d& b = hull_P.vertices[f[(e + 1) % 3]];
      if (a.z() == 0.0) points.push_back(a.head<2>());
      if ((a.z() < 0.0) != (b.z() < 0.0) && a.z() != b.z()) {
        const double t = a.z() / (a.z() - b.z());
        points.push_back((a + t * (b - a)).head<2>());
      }
    }
  }
  return ConvexHull2(points);
}

Polygon2 ShadowOfHull(const TriangleMesh& hull_P) {
  std::vector<Eigen::Vector2d> points;
  points.reserve(hull_P.vertices.size());
  for (const auto& v : hull_P.vertices) points.push_back(v.head<2>());
  return ConvexHull2(points);
}

std::vector<Polygon2> SplitConvex(const Polygon2& polygon, int max_vertices) {
  std::vector<Polygon2> pieces;
  const int n = static_cast<int>(polygon.size());
  if (n <= max_vertices) return {polygon};
  // Fans from vertex 0: vertices 0, i .. i + max - 2, each piece sharing an edge with the next.
  for (int i = 1; i < n - 1; i += max_vertices - 2) {
    Polygon2 piece = {polygon[0]};
    for (int j = i; j <= std::min(n - 1, i + max_vertices - 2); ++j) piece.push_back(polygon[j]);
    if (piece.size() >= 3) pieces.push_back(piece);
  }
  return pieces;
}

PartShadow ShadowOf(const ShapePart& part, const Pose& X_PS) {
  std::vector<Eigen::Vector3d> corners_S;
  if (part.kind == ShapePart::Kind::kCylinder) {
    const double r = part.cylinder_diameter_m / 2, h = part.cylinder_length_m / 2;
    for (int i = 0; i < 16; ++i) {
      const double a = 2.0 * M_PI * i / 16;
      for (double z : {-h, h}) corners_S.emplace_back(r * std::cos(a), r * std::sin(a), z);
    }
  } else {
    const Eigen::Vector3d e = part.box_size_m / 2;
    for (int i = 0; i < 8; ++i) corners_S.emplace_back(i & 1 ? e.x() : -e.x(), i & 2 ? e.y() : -e.y(), i & 4 ? e.z() : -e.z());
  }
  PartShadow out;
  out.depth = {1e300, -1e300};
  std::vector<Eigen::Vector2d> points;
  for (const auto& c : corners_S) {
    const Eigen::Vector3d p = X_PS * c;
    points.push_back(p.head<2>());
    out.depth.low = std::min(out.depth.low, p.z());
    out.depth.high = std::max(out.depth.high, p.z());
  }
  out.outline = ConvexHull2(points);
  return out;
}

std::optional<DepthRange> DepthAlongZ(const std::vector<TriangleMesh>& hulls_P, const Eigen::Vector2d& xy) {
  std::optional<DepthRange> out;
  for (const auto& hull : hulls_P) {
    for (const auto& f : hull.faces) {
      const Eigen::Vector3d& a = hull.vertices[f[0]];
      const Eigen::Vector3d& b = hull.vertices[f[1]];
      const Eigen::Vector3d& c = hull.vertices[f[2]];
      // Barycentric coordinates of xy in the face's shadow.
      const double det = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
      if (std::abs(det) < 1e-18) continue;
      const double u = ((xy.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (xy.y() - a.y())) / det;
      const double v = ((b.x() - a.x()) * (xy.y() - a.y()) - (xy.x() - a.x()) * (b.y() - a.y())) / det;
      if (u < 0.0 || v < 0.0 || u + v > 1.0) continue;
      const double z = a.z() + u * (b.z() - a.z()) + v * (c.z() - a.z());
      if (!out) out = DepthRange{z, z};
      out->low = std::min(out->low, z);
      out->high = std::max(out->high, z);
    }
  }
  return out;
}

}  // namespace ihm::sim
