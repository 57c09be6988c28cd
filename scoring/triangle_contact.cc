#include "scoring/triangle_contact.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/mesh_query.h"

namespace ihm::scoring {
namespace {

// Möller–Trumbore: does segment [p, q] cross triangle (a, b, c)? Parallel segments never do.
bool SegmentPiercesTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& q, const Triangle& t,
                            Eigen::Vector3d* hit) {
  const Eigen::Vector3d dir = q - p;
  const Eigen::Vector3d e1 = t.b - t.a, e2 = t.c - t.a;
  const Eigen::Vector3d h = dir.cross(e2);
  const double det = e1.dot(h);
  const double scale = e1.norm() * e2.norm() * dir.norm();
  if (std::abs(det) <= 1e-12 * scale) return false;
  const double inv = 1.0 / det;
  const Eigen::Vector3d s = p - t.a;
  const double u = inv * s.dot(h);
  if (u < 0.0 || u > 1.0) return false;
  const Eigen::Vector3d qv = s.cross(e1);
  const double v = inv * dir.dot(qv);
  if (v < 0.0 || u + v > 1.0) return false;
  const double along = inv * e2.dot(qv);
  if (along < 0.0 || along > 1.0) return false;
  *hit = p + along * dir;
  return true;
}

Eigen::Vector3d Closest(const Eigen::Vector3d& p, const Triangle& t) {
  return ClosestPointOnTriangle(p, t.a, t.b, t.c);
}

}  // namespace

double SegmentSegmentClosest(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                             const Eigen::Vector3d& q0, const Eigen::Vector3d& q1,
                             Eigen::Vector3d* on_p, Eigen::Vector3d* on_q) {
  // Ericson, Real-Time Collision Detection §5.1.9.
  const Eigen::Vector3d d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0.0, t = 0.0;
  if (a <= 1e-300 && e <= 1e-300) {
    s = t = 0.0;
  } else if (a <= 1e-300) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= 1e-300) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2);
      const double denom = a * e - b * b;
      s = denom > 0.0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  *on_p = p0 + s * d1;
  *on_q = q0 + t * d2;
  return (*on_p - *on_q).squaredNorm();
}

bool TriangleContactPoints(const Triangle& t, const Triangle& u, double tolerance,
                           std::vector<Eigen::Vector3d>* points_on_u) {
  const std::size_t before = points_on_u->size();
  const Eigen::Vector3d t_corners[3] = {t.a, t.b, t.c};
  const Eigen::Vector3d u_corners[3] = {u.a, u.b, u.c};

  // Penetration: edges of either triangle piercing the other lie on both surfaces.
  Eigen::Vector3d hit;
  for (int k = 0; k < 3; ++k) {
    if (SegmentPiercesTriangle(t_corners[k], t_corners[(k + 1) % 3], u, &hit))
      points_on_u->push_back(hit);
    if (SegmentPiercesTriangle(u_corners[k], u_corners[(k + 1) % 3], t, &hit))
      points_on_u->push_back(hit);
  }

  // Touching within tolerance (also coplanar overlap, where no edge pierces).
  for (const auto& p : t_corners) {
    const Eigen::Vector3d q = Closest(p, u);
    if ((q - p).norm() <= tolerance) points_on_u->push_back(q);
  }
  for (const auto& p : u_corners) {
    if ((Closest(p, t) - p).norm() <= tolerance) points_on_u->push_back(p);
  }
  if (points_on_u->size() > before) return true;

  // Edge against edge: the one case the corners miss (e.g. crossed edges of two close triangles).
  double best = std::numeric_limits<double>::infinity();
  Eigen::Vector3d best_on_u;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      Eigen::Vector3d on_t, on_u;
      const double d2 = SegmentSegmentClosest(t_corners[i], t_corners[(i + 1) % 3], u_corners[j],
                                              u_corners[(j + 1) % 3], &on_t, &on_u);
      if (d2 < best) {
        best = d2;
        best_on_u = on_u;
      }
    }
  }
  if (std::sqrt(best) <= tolerance) {
    points_on_u->push_back(best_on_u);
    return true;
  }
  return false;
}

}  // namespace ihm::scoring
