#pragma once
// The paper's intersect() at the level of one triangle pair: where a link (or region) triangle T
// touches an object triangle U.
#include <vector>

#include <Eigen/Core>

namespace ihm::scoring {

struct Triangle {
  Eigen::Vector3d a, b, c;
};

// Appends to *points_on_u the points where T meets U: the points where an edge of one pierces
// the other, and — for touching without penetration — the points of U within `tolerance` of T:
// the corners of U near T, the projections onto U of the corners of T near U, and, when no
// corner is that close, the nearest point of U to T. Returns true when T and U are within
// tolerance (or intersect).
bool TriangleContactPoints(const Triangle& t, const Triangle& u, double tolerance,
                           std::vector<Eigen::Vector3d>* points_on_u);

// Closest points of segments [p0, p1] and [q0, q1]; returns the squared distance.
double SegmentSegmentClosest(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                             const Eigen::Vector3d& q0, const Eigen::Vector3d& q1,
                             Eigen::Vector3d* on_p, Eigen::Vector3d* on_q);

}  // namespace ihm::scoring
