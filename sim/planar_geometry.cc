#include "sim/planar_geometry.h"

#include <algorithm>
#include <cmath>
#include <optional>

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
  const Eigen::Quaterniond q = X_PA.rotation();
  SplitPose out;
  out.planar.theta = TwistAboutZ(q);
  out.planar.x = X_PA.translation().x();
  out.planar.y = X_PA.translation().y();
  const Eigen::Quaterniond twist(Eigen::AngleAxisd(out.planar.theta, Eigen::Vector3d::UnitZ()));
  out.attitude = Pose({0.0, 0.0, X_PA.translation().z()}, (twist.inverse() * q).normalized());
  return out;
}

std::optional<Pose> PadPlaneFrame(const Pose& X_WH, const Eigen::Vector3d& gravity_W,
                                  double tolerance_rad) {
  const Eigen::Vector3d z = X_WH.rotation() * Eigen::Vector3d::UnitZ();
  const bool weightless = gravity_W.norm() < 1e-9;
  // Without gravity any direction across the closing axis will do for y: the world's z, or x.
  Eigen::Vector3d up =
      weightless ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d(-gravity_W.normalized());
  if (weightless && std::abs(z.dot(up)) > 0.9) up = Eigen::Vector3d::UnitX();
  if (std::abs(z.dot(up)) > std::sin(tolerance_rad) && !weightless) return std::nullopt;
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
  std::sort(points.begin(), points.end(), [](const auto& a, const auto& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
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

Polygon2 SimplifyConvex(Polygon2 polygon, double max_cut_m) {
  while (polygon.size() > 3) {
    std::size_t best = 0;
    double best_cut = 1e300;
    for (std::size_t i = 0; i < polygon.size(); ++i) {
      const Eigen::Vector2d& a = polygon[(i + polygon.size() - 1) % polygon.size()];
      const Eigen::Vector2d& b = polygon[(i + 1) % polygon.size()];
      const double chord = (b - a).norm();
      const double cut = chord > 0.0 ? Cross(a, polygon[i], b) / -chord : 0.0;
      if (std::abs(cut) < best_cut) best_cut = std::abs(cut), best = i;
    }
    if (best_cut >= max_cut_m) break;
    polygon.erase(polygon.begin() + static_cast<long>(best));
  }
  return polygon;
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
    for (int i = 0; i < 8; ++i)
      corners_S.emplace_back(i & 1 ? e.x() : -e.x(), i & 2 ? e.y() : -e.y(),
                             i & 4 ? e.z() : -e.z());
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

DepthField::DepthField(std::vector<TriangleMesh> hulls_P) {
  for (auto& mesh : hulls_P) {
    Hull hull{std::move(mesh), Eigen::Vector2d::Constant(1e300), Eigen::Vector2d::Constant(-1e300)};
    for (const auto& v : hull.mesh.vertices) {
      hull.low = hull.low.cwiseMin(v.head<2>());
      hull.high = hull.high.cwiseMax(v.head<2>());
    }
    hulls_.push_back(std::move(hull));
  }
}

std::optional<DepthRange> DepthField::At(const Eigen::Vector2d& xy) const {
  std::optional<DepthRange> out;
  for (const Hull& hull : hulls_) {
    if ((xy.array() < hull.low.array()).any() || (xy.array() > hull.high.array()).any()) continue;
    for (const auto& f : hull.mesh.faces) {
      const Eigen::Vector3d& a = hull.mesh.vertices[f[0]];
      const Eigen::Vector3d& b = hull.mesh.vertices[f[1]];
      const Eigen::Vector3d& c = hull.mesh.vertices[f[2]];
      // Barycentric coordinates of xy in the face's shadow.
      const double det = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
      if (std::abs(det) < 1e-18) continue;
      const double u =
          ((xy.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (xy.y() - a.y())) / det;
      const double v =
          ((b.x() - a.x()) * (xy.y() - a.y()) - (xy.x() - a.x()) * (b.y() - a.y())) / det;
      if (u < 0.0 || v < 0.0 || u + v > 1.0) continue;
      const double z = a.z() + u * (b.z() - a.z()) + v * (c.z() - a.z());
      if (!out) out = DepthRange{z, z};
      out->low = std::min(out->low, z);
      out->high = std::max(out->high, z);
    }
  }
  return out;
}

double Area(const Polygon2& polygon) {
  double twice = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const auto& a = polygon[i];
    const auto& b = polygon[(i + 1) % polygon.size()];
    twice += a.x() * b.y() - a.y() * b.x();
  }
  return twice / 2;
}

namespace {

// The part of convex `subject` inside convex `clip` (both counter-clockwise): Sutherland–Hodgman.
Polygon2 Intersection(const Polygon2& subject, const Polygon2& clip) {
  Polygon2 out = subject;
  for (std::size_t e = 0; e < clip.size() && !out.empty(); ++e) {
    const Eigen::Vector2d& p = clip[e];
    const Eigen::Vector2d& q = clip[(e + 1) % clip.size()];
    auto inside = [&](const Eigen::Vector2d& x) { return Cross(p, q, x) >= 0.0; };
    Polygon2 in = std::move(out);
    out.clear();
    for (std::size_t i = 0; i < in.size(); ++i) {
      const Eigen::Vector2d& a = in[i];
      const Eigen::Vector2d& b = in[(i + 1) % in.size()];
      if (inside(a)) out.push_back(a);
      if (inside(a) != inside(b)) {
        const double t = Cross(p, q, a) / (Cross(p, q, a) - Cross(p, q, b));
        out.push_back(a + t * (b - a));
      }
    }
  }
  return out;
}

double Diameter(const Polygon2& polygon) {
  double d = 0.0;
  for (const auto& a : polygon) {
    for (const auto& b : polygon) d = std::max(d, (a - b).norm());
  }
  return d;
}

bool BoxesMeet(const PlanarPiece& a, const PlanarPiece& b, double gap) {
  for (int axis = 0; axis < 2; ++axis) {
    double a_low = 1e300, a_high = -1e300, b_low = 1e300, b_high = -1e300;
    for (const auto& p : a.outline)
      a_low = std::min(a_low, p[axis]), a_high = std::max(a_high, p[axis]);
    for (const auto& p : b.outline)
      b_low = std::min(b_low, p[axis]), b_high = std::max(b_high, p[axis]);
    if (a_high + gap < b_low || b_high + gap < a_low) return false;
  }
  return true;
}

}  // namespace

std::vector<PlanarPiece> MergePieces(std::vector<PlanarPiece> pieces, double max_bridge_m) {
  // The pair's merged piece, if it bridges nothing deeper than max_bridge_m.
  auto merge = [&](const PlanarPiece& a, const PlanarPiece& b) -> std::optional<PlanarPiece> {
    if (!BoxesMeet(a, b, max_bridge_m)) return std::nullopt;
    const DepthRange depth{std::min(a.depth.low, b.depth.low),
                           std::max(a.depth.high, b.depth.high)};
    const double shallower = std::min(a.depth.high - a.depth.low, b.depth.high - b.depth.low);
    if (depth.high - depth.low > shallower + 2 * max_bridge_m) return std::nullopt;
    std::vector<Eigen::Vector2d> points = a.outline;
    points.insert(points.end(), b.outline.begin(), b.outline.end());
    Polygon2 hull = ConvexHull2(points);
    if (hull.empty()) return std::nullopt;
    const double union_area =
        Area(a.outline) + Area(b.outline) - std::max(0.0, Area(Intersection(a.outline, b.outline)));
    if (Area(hull) - union_area > max_bridge_m * Diameter(hull)) return std::nullopt;
    return PlanarPiece{std::move(hull), depth};
  };
  bool changed = true;
  while (changed) {
    changed = false;
    for (std::size_t i = 0; i < pieces.size(); ++i) {
      for (std::size_t j = i + 1; j < pieces.size();) {
        if (auto merged = merge(pieces[i], pieces[j])) {
          pieces[i] = std::move(*merged);
          pieces.erase(pieces.begin() + static_cast<long>(j));
          changed = true;
          j = i + 1;  // the grown piece may now take ones it passed over
        } else {
          ++j;
        }
      }
    }
  }
  return pieces;
}

}  // namespace ihm::sim
