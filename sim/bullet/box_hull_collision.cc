#include "sim/bullet/box_hull_collision.h"

#include <algorithm>
#include <cstring>
#include <map>
#include <utility>
#include <vector>

#include <BulletCollision/CollisionDispatch/btCollisionObjectWrapper.h>
#include <BulletCollision/CollisionDispatch/btConvexConvexAlgorithm.h>
#include <BulletCollision/NarrowPhaseCollision/btPolyhedralContactClipping.h>

namespace ihm::sim {
namespace {

// An edge pair becomes the axis only when it is this much shallower than the best face normal. A
// pad lying flat on a hull face makes its edges and the face's nearly coplanar: their pairs give
// the face's own depth give or take rounding, and an edge-edge contact there would be spurious.
constexpr btScalar kEdgeTolerance_m = 1e-6f;
// Edges closer to parallel than this (sin² of their angle) span no axis of their own.
constexpr btScalar kParallelSin2 = 1e-10f;

// n values on the stack when they fit in N, else on the heap: the test runs for every pair in
// contact every step, and a box's few values should cost no allocation.
template <typename T, std::size_t N>
class Scratch {
 public:
  explicit Scratch(std::size_t n) {
    if (n > N) heap_.resize(n);
  }
  T* data() { return heap_.empty() ? stack_ : heap_.data(); }

 private:
  T stack_[N];
  std::vector<T> heap_;
};

// kLanes values at a time, in the compiler's vector extension: each lane does in the same order
// what the scalar btVector3::dot does, so the results are the same bits (no fused multiply-add
// is enabled), only computed side by side.
constexpr int kLanes = PolyhedronFeatures::kColumnLanes;
using Lanes = btScalar __attribute__((vector_size(kLanes * sizeof(btScalar))));

Lanes Load(const btScalar* values) {
  Lanes lanes;
  std::memcpy(&lanes, values, sizeof lanes);
  return lanes;
}

static_assert(kLanes == 4);
Lanes Broadcast(btScalar value) { return Lanes{value, value, value, value}; }

// v.x * u.x + v.y * u.y + v.z * u.z for the columns' entries i .. i + kLanes - 1.
Lanes Dots(const PolyhedronFeatures::Columns& columns, std::size_t i, const Lanes& ux,
           const Lanes& uy, const Lanes& uz) {
  return Load(&columns.x[i]) * ux + Load(&columns.y[i]) * uy + Load(&columns.z[i]) * uz;
}

// The lowest and highest u . v over the columns' points v.
std::pair<btScalar, btScalar> Extent(const PolyhedronFeatures::Columns& columns,
                                     const btVector3& u) {
  const Lanes ux = Broadcast(u.x()), uy = Broadcast(u.y()), uz = Broadcast(u.z());
  Lanes lowest = Broadcast(BT_LARGE_FLOAT), highest = Broadcast(-BT_LARGE_FLOAT);
  for (std::size_t i = 0; i < columns.x.size(); i += kLanes) {
    const Lanes d = Dots(columns, i, ux, uy, uz);
    lowest = lowest < d ? lowest : d;
    highest = highest > d ? highest : d;
  }
  std::pair<btScalar, btScalar> extent(lowest[0], highest[0]);
  for (int k = 1; k < kLanes; ++k) {
    extent.first = btMin(extent.first, lowest[k]);
    extent.second = btMax(extent.second, highest[k]);
  }
  return extent;
}

bool AnyNegative(const Lanes& values) {
  bool negative = false;
  for (int k = 0; k < kLanes; ++k) negative |= values[k] < 0;
  return negative;
}

// The widest separation among the lanes' depths (the most negative, negated).
btScalar Gap(const Lanes& depths) {
  btScalar gap = 0;
  for (int k = 0; k < kLanes; ++k) gap = btMax(gap, -depths[k]);
  return gap;
}

// The motion bound keeps a pair apart only with this much of its gap to spare, far above the
// float rounding of a depth in a hull's frame (about 1e-8 m).
constexpr btScalar kMotionSlack_m = 1e-6f;

// The depths of P in Q along Q's face normals f .. f + kLanes - 1 (P's vertices in Q's frame).
Lanes DepthsOfQ(const PolyhedronFeatures& q, std::size_t f, const btVector3* vertices_p,
                int num_p) {
  const Lanes nx = Load(&q.normal_columns.x[f]), ny = Load(&q.normal_columns.y[f]),
              nz = Load(&q.normal_columns.z[f]);
  Lanes lowest_p = Broadcast(BT_LARGE_FLOAT);
  for (int i = 0; i < num_p; ++i) {
    const Lanes d = nx * Broadcast(vertices_p[i].x()) + ny * Broadcast(vertices_p[i].y()) +
                    nz * Broadcast(vertices_p[i].z());
    lowest_p = lowest_p < d ? lowest_p : d;
  }
  return Load(&q.padded_face_offsets[f]) - lowest_p;
}

// The depths of P in Q along P's face normals of opposite_faces[k]: the face's, and its opposite's
// (BT_LARGE_FLOAT where it has none).
std::pair<btScalar, btScalar> DepthsOfP(const PolyhedronFeatures& p, const PolyhedronFeatures& q,
                                        const btTransform& X_QP, std::size_t k) {
  const auto [f, opposite] = p.opposite_faces[k];
  const btMatrix3x3& R_QP = X_QP.getBasis();
  const btVector3 u = R_QP * p.face_normals[f];
  const auto [lowest_q, highest_q] = Extent(q.vertex_columns, u);
  const btScalar depth = p.face_offsets[f] + u.dot(X_QP.getOrigin()) - lowest_q;
  if (opposite < 0) return {depth, BT_LARGE_FLOAT};
  // The opposite face's normal is exactly -u, and its lowest vertex of Q along it -highest_q.
  return {depth, p.face_offsets[opposite] +
                     (R_QP * p.face_normals[opposite]).dot(X_QP.getOrigin()) + highest_q};
}

// The unit axis across two edges (directions along_p and along_q), turned out of P (towards
// out_of_p, the sum of P's edge's face normals); nothing for edges too close to parallel.
std::optional<btVector3> AxisAcrossEdges(const btVector3& along_p, const btVector3& along_q,
                                         const btVector3& out_of_p) {
  btVector3 u = along_p.cross(along_q);
  const btScalar length2 = u.length2();
  if (length2 <= kParallelSin2 * along_p.length2() * along_q.length2()) return std::nullopt;
  u /= btSqrt(length2);
  if (u.dot(out_of_p) < 0) u = -u;
  return u;
}

// The depth along the axis across P's edge i and Q's edge j, when their arcs cross on the Gauss
// maps (the test below, for one pair): then P's support along it is on its edge and Q's on its.
std::optional<btScalar> EdgePairDepth(const PolyhedronFeatures& p, const PolyhedronFeatures& q,
                                      const btMatrix3x3& R_QP, const btVector3* vertices_p, int i,
                                      int j) {
  const PolyhedronFeatures::Edge& e = p.edges[i];
  const PolyhedronFeatures::Edge& g = q.edges[j];
  const btVector3 arc_p = R_QP * e.arc_normal;
  const btScalar side0 = arc_p.dot(q.face_normals[g.face0]),
                 side1 = arc_p.dot(q.face_normals[g.face1]);
  const btVector3 a0 = R_QP * p.face_normals[e.face0], a1 = R_QP * p.face_normals[e.face1];
  const btScalar a0_g = a0.dot(g.arc_normal), a1_g = a1.dot(g.arc_normal);
  if (side0 * side1 >= 0 || a0_g * a1_g >= 0 || -side0 * a1_g <= 0) return std::nullopt;
  const btVector3& p0 = vertices_p[e.vertex0];
  const btVector3& q0 = q.polyhedron->m_vertices[g.vertex0];
  const std::optional<btVector3> u = AxisAcrossEdges(
      vertices_p[e.vertex1] - p0, q.polyhedron->m_vertices[g.vertex1] - q0, a0 + a1);
  if (!u) return std::nullopt;
  return u->dot(p0 - q0);
}

template <typename Point>
PolyhedronFeatures::Columns ColumnsOf(int count, const Point& point) {
  PolyhedronFeatures::Columns columns;
  const int padded = (count + kLanes - 1) / kLanes * kLanes;
  for (int i = 0; i < padded; ++i) {
    const btVector3& v = point(i < count ? i : 0);
    columns.x.push_back(v.x());
    columns.y.push_back(v.y());
    columns.z.push_back(v.z());
  }
  return columns;
}

// The best axis found so far, in the frame of Q (the polyhedron with more vertices; P, the other,
// is moved into Q's frame): depth of P in Q along it, and the way P moves to come apart.
struct Candidate {
  btScalar depth = BT_LARGE_FLOAT;
  btVector3 normal_QP_Q{0, 0, 0};
  int p_edge = -1, q_edge = -1;
};

}  // namespace

PolyhedronFeatures FeaturesOf(const btConvexPolyhedron& polyhedron) {
  PolyhedronFeatures features;
  features.polyhedron = &polyhedron;
  const int num_faces = polyhedron.m_faces.size();
  for (int f = 0; f < num_faces; ++f) {
    const btScalar* plane = polyhedron.m_faces[f].m_plane;  // n.x + d = 0, n outward
    features.face_normals.emplace_back(plane[0], plane[1], plane[2]);
    features.face_offsets.push_back(-plane[3]);
  }
  // Each face walks its loop one way; the face across an edge walks it the other way.
  std::map<std::pair<int, int>, int> face_walking;
  for (int f = 0; f < num_faces; ++f) {
    const auto& loop = polyhedron.m_faces[f].m_indices;
    for (int k = 0; k < loop.size(); ++k) {
      if (!face_walking.emplace(std::pair(loop[k], loop[(k + 1) % loop.size()]), f).second)
        return features;  // not closed
    }
  }
  for (const auto& [walk, face0] : face_walking) {
    const auto twin = face_walking.find({walk.second, walk.first});
    if (twin == face_walking.end()) return features;
    if (walk.first > walk.second) continue;  // each edge once
    const int face1 = twin->second;
    const btVector3& n0 = features.face_normals[face0];
    const btVector3& n1 = features.face_normals[face1];
    const btVector3 arc_normal = n1.cross(n0);
    if (arc_normal.length2() < kParallelSin2) {
      // Faces turned back on each other: a flat piece, whose edges' arcs are half circles with no
      // plane of their own. Bullet's SAT decides it.
      if (n0.dot(n1) < 0) return features;
      continue;  // two faces in one plane: their edge is no feature
    }
    features.edges.push_back({walk.first, walk.second, face0, face1, arc_normal});
  }
  for (int i = 0; i < static_cast<int>(features.edges.size()); ++i) {
    const btVector3 n = features.edges[i].arc_normal.normalized();
    auto plane = std::find_if(
        features.arc_planes.begin(), features.arc_planes.end(),
        [&](const PolyhedronFeatures::ArcPlane& a) { return btFabs(a.normal.dot(n)) > 1 - 1e-6f; });
    if (plane == features.arc_planes.end()) plane = features.arc_planes.insert(plane, {n, {}, {}});
    plane->edges.push_back(i);
    plane->signs.push_back(plane->normal.dot(n) > 0 ? 1 : -1);
  }
  features.closed = !features.edges.empty();
  if (!features.closed) return features;  // no faces to pad with: Bullet's SAT decides
  for (int i = 0; i < polyhedron.m_vertices.size(); ++i) {
    features.max_vertex_norm = btMax(features.max_vertex_norm, polyhedron.m_vertices[i].length());
  }
  features.vertex_columns =
      ColumnsOf(polyhedron.m_vertices.size(), [&](int i) { return polyhedron.m_vertices[i]; });
  features.normal_columns = ColumnsOf(num_faces, [&](int f) { return features.face_normals[f]; });
  features.padded_face_offsets = features.face_offsets;
  features.padded_face_offsets.resize(features.normal_columns.x.size(),
                                      features.face_offsets.front());
  std::vector<bool> paired(num_faces, false);
  for (int f = 0; f < num_faces; ++f) {
    if (paired[f]) continue;
    int opposite = -1;
    for (int g = f + 1; g < num_faces && opposite < 0; ++g) {
      if (!paired[g] && features.face_normals[g] == -features.face_normals[f]) opposite = g;
    }
    paired[f] = true;
    if (opposite >= 0) paired[opposite] = true;
    features.opposite_faces.emplace_back(f, opposite);
  }
  return features;
}

std::optional<PenetrationAxis> FindPenetrationAxis(const PolyhedronFeatures& a,
                                                   const btTransform& X_WA,
                                                   const PolyhedronFeatures& b,
                                                   const btTransform& X_WB, SeparatingFaces* last) {
  const bool a_is_p = a.polyhedron->m_vertices.size() <= b.polyhedron->m_vertices.size();
  const PolyhedronFeatures& p = a_is_p ? a : b;
  const PolyhedronFeatures& q = a_is_p ? b : a;
  const btTransform& X_WQ = a_is_p ? X_WB : X_WA;
  const btTransform X_QP = X_WQ.inverseTimes(a_is_p ? X_WA : X_WB);
  const btMatrix3x3& R_QP = X_QP.getBasis();
  const btAlignedObjectArray<btVector3>& vertices_q = q.polyhedron->m_vertices;
  const int num_p = p.polyhedron->m_vertices.size();

  SeparatingFaces unused;
  SeparatingFaces& separating = last != nullptr ? *last : unused;
  separating.certified_gap_m = 0;
  if (separating.kind != SeparatingFaces::kNone && separating.gap_m > kMotionSlack_m) {
    // A point v of P moved by (R - R0) v + (t - t0): at most |t - t0| + |R - R0|_F |v|.
    const btMatrix3x3& R0 = separating.X_QP.getBasis();
    btScalar rotated2 = 0;
    for (int i = 0; i < 3; ++i) rotated2 += (R_QP[i] - R0[i]).length2();
    const btScalar moved = (X_QP.getOrigin() - separating.X_QP.getOrigin()).length() +
                           btSqrt(rotated2) * p.max_vertex_norm;
    if (moved < separating.gap_m - kMotionSlack_m) {
      ++separating.kept_by_motion;
      separating.certified_gap_m = separating.gap_m - moved - kMotionSlack_m;
      return std::nullopt;
    }
  }
  // Apart along the hint's axis by gap: kept, with where P is now, for the motion bound above.
  const auto apart = [&](SeparatingFaces::Kind kind, int index, int q_edge, btScalar gap) {
    separating.kind = kind;
    separating.index = index;
    separating.q_edge = q_edge;
    separating.gap_m = gap;
    separating.X_QP = X_QP;
    separating.certified_gap_m = gap;
    return std::nullopt;
  };

  // P's vertices in Q's frame.
  Scratch<btVector3, 32> scratch_p(static_cast<std::size_t>(num_p));
  btVector3* vertices_p = scratch_p.data();
  for (int i = 0; i < num_p; ++i) vertices_p[i] = X_QP * p.polyhedron->m_vertices[i];

  // Along P's outward face normal u, P reaches its face and Q from its lowest vertex: P is that
  // deep and comes apart moving along -u. Along Q's face normal n, P comes apart moving along n.
  // Any negative depth separates the shapes; of the rest the least deep wins (below).
  if (separating.kind == SeparatingFaces::kBlockOfQ &&
      separating.index < static_cast<int>(q.padded_face_offsets.size())) {
    const Lanes depth = DepthsOfQ(q, static_cast<std::size_t>(separating.index), vertices_p, num_p);
    if (AnyNegative(depth))
      return apart(SeparatingFaces::kBlockOfQ, separating.index, 0, Gap(depth));
  }
  if (separating.kind == SeparatingFaces::kPairOfP &&
      separating.index < static_cast<int>(p.opposite_faces.size())) {
    const auto [depth, opposite_depth] =
        DepthsOfP(p, q, X_QP, static_cast<std::size_t>(separating.index));
    if (depth < 0 || opposite_depth < 0)
      return apart(SeparatingFaces::kPairOfP, separating.index, 0, -btMin(depth, opposite_depth));
  }
  if (separating.kind == SeparatingFaces::kEdgePair &&
      separating.index < static_cast<int>(p.edges.size()) &&
      separating.q_edge < static_cast<int>(q.edges.size())) {
    const std::optional<btScalar> depth =
        EdgePairDepth(p, q, R_QP, vertices_p, separating.index, separating.q_edge);
    if (depth && *depth < 0)
      return apart(SeparatingFaces::kEdgePair, separating.index, separating.q_edge, -*depth);
  }
  separating.kind = SeparatingFaces::kNone;
  const std::size_t num_p_faces = p.face_normals.size(), num_q_faces = q.face_normals.size();
  Scratch<btScalar, 256> scratch_q_depth(q.padded_face_offsets.size());
  btScalar* depth_q = scratch_q_depth.data();
  for (std::size_t f = 0; f < q.padded_face_offsets.size(); f += kLanes) {
    const Lanes depth = DepthsOfQ(q, f, vertices_p, num_p);
    if (AnyNegative(depth))
      return apart(SeparatingFaces::kBlockOfQ, static_cast<int>(f), 0, Gap(depth));
    std::memcpy(&depth_q[f], &depth, sizeof depth);
  }
  Scratch<btScalar, 32> scratch_p_depth(num_p_faces);
  btScalar* depth_p = scratch_p_depth.data();
  for (std::size_t k = 0; k < p.opposite_faces.size(); ++k) {
    const auto [f, opposite] = p.opposite_faces[k];
    const auto [depth, opposite_depth] = DepthsOfP(p, q, X_QP, k);
    if (depth < 0 || opposite_depth < 0)
      return apart(SeparatingFaces::kPairOfP, static_cast<int>(k), 0,
                   -btMin(depth, opposite_depth));
    depth_p[f] = depth;
    if (opposite >= 0) depth_p[opposite] = opposite_depth;
  }
  Candidate face;
  const auto take_p_faces = [&] {
    for (std::size_t f = 0; f < num_p_faces; ++f) {
      if (depth_p[f] < face.depth) face = {depth_p[f], -(R_QP * p.face_normals[f])};
    }
  };
  const auto take_q_faces = [&] {
    for (std::size_t f = 0; f < num_q_faces; ++f) {
      if (depth_q[f] < face.depth) face = {depth_q[f], q.face_normals[f]};
    }
  };
  // A's faces first, as Bullet's SAT takes them, so that a tie between parallel faces goes the same
  // way.
  if (a_is_p) {
    take_p_faces();
    take_q_faces();
  } else {
    take_q_faces();
    take_p_faces();
  }

  // Edge pairs whose arcs cross on the Gauss map of P and of Q turned inside out (-Q): the axis u
  // across both edges, pointing out of P, meets P's support on P's edge and Q's on Q's. The arcs
  // a0-a1 (P's) and c-d = -n0..-n1 (-Q's) cross when c and d lie on either side of a0-a1's plane,
  // a0 and a1 on either side of c-d's, and the arcs share a hemisphere (Gregorius, "The Separating
  // Axis Test between Convex Polyhedra", GDC 2013). The first test is the same for all of P's arcs
  // in one plane (a box's four parallel edges), and passes only Q's edges on its silhouette there.
  const std::size_t num_q_edges = q.edges.size();
  Scratch<btScalar, 256> scratch_side(q.padded_face_offsets.size());
  Scratch<int, 384> scratch_silhouette(num_q_edges);
  btScalar* side_q = scratch_side.data();
  int* silhouette = scratch_silhouette.data();
  Candidate edge;
  for (const PolyhedronFeatures::ArcPlane& plane : p.arc_planes) {
    const btVector3 plane_normal = R_QP * plane.normal;
    const Lanes px = Broadcast(plane_normal.x()), py = Broadcast(plane_normal.y()),
                pz = Broadcast(plane_normal.z());
    for (std::size_t f = 0; f < q.padded_face_offsets.size(); f += kLanes) {
      const Lanes side = Dots(q.normal_columns, f, px, py, pz);
      std::memcpy(&side_q[f], &side, sizeof side);
    }
    int num_silhouette = 0;
    for (std::size_t j = 0; j < num_q_edges;
         ++j) {  // without a branch: about one edge in ten is on it
      silhouette[num_silhouette] = static_cast<int>(j);
      num_silhouette += side_q[q.edges[j].face0] * side_q[q.edges[j].face1] < 0;
    }
    for (std::size_t k = 0; k < plane.edges.size(); ++k) {
      const int i = plane.edges[k];
      const PolyhedronFeatures::Edge& e = p.edges[i];
      const btVector3 a0 = R_QP * p.face_normals[e.face0], a1 = R_QP * p.face_normals[e.face1];
      const btVector3& p0 = vertices_p[e.vertex0];
      const btVector3 along_p = vertices_p[e.vertex1] - p0;
      for (int s = 0; s < num_silhouette; ++s) {
        const int j = silhouette[s];
        const PolyhedronFeatures::Edge& g = q.edges[j];
        const btScalar c_a =
            -plane.signs[k] * side_q[g.face0];  // c . (a1 x a0), up to a positive factor
        // (-n1) x (-n0) = n1 x n0 is Q's edge's own arc normal.
        const btScalar a0_g = a0.dot(g.arc_normal), a1_g = a1.dot(g.arc_normal);
        if (a0_g * a1_g >= 0 || c_a * a1_g <= 0) continue;
        const btVector3& q0 = vertices_q[g.vertex0];
        const std::optional<btVector3> u =
            AxisAcrossEdges(along_p, vertices_q[g.vertex1] - q0, a0 + a1);  // on P's arc: out of P
        if (!u) continue;
        const btScalar depth = u->dot(p0 - q0);
        if (depth < 0) return apart(SeparatingFaces::kEdgePair, i, j, -depth);
        if (depth < edge.depth) edge = {depth, -*u, i, j};
      }
    }
  }

  const bool edge_wins = edge.depth < face.depth - kEdgeTolerance_m;
  const Candidate& best = edge_wins ? edge : face;
  PenetrationAxis axis;
  axis.depth_m = best.depth;
  axis.normal_W = X_WQ.getBasis() * best.normal_QP_Q;
  if (!a_is_p) axis.normal_W = -axis.normal_W;  // P is B: A moves the other way
  if (edge_wins) {
    // The nearest points of the two edges' lines (Ericson, Real-Time Collision Detection, 5.1.8).
    const PolyhedronFeatures::Edge& e = p.edges[best.p_edge];
    const PolyhedronFeatures::Edge& g = q.edges[best.q_edge];
    const btVector3 &p0 = vertices_p[e.vertex0], &q0 = vertices_q[g.vertex0];
    const btVector3 d_p = vertices_p[e.vertex1] - p0, d_q = vertices_q[g.vertex1] - q0, r = p0 - q0;
    const btScalar pp = d_p.dot(d_p), qq = d_q.dot(d_q), pq = d_p.dot(d_q), pr = d_p.dot(r),
                   qr = d_q.dot(r);
    const btScalar denominator = pp * qq - pq * pq;  // > 0: the edges are not parallel
    const btVector3 on_p = p0 + d_p * ((pq * qr - pr * qq) / denominator);
    const btVector3 on_q = q0 + d_q * ((pp * qr - pq * pr) / denominator);
    axis.edge_pair = true;
    axis.point_on_B_W = X_WQ * (a_is_p ? on_q : on_p);
  }
  return axis;
}

namespace {

// Hands the clipped points to the body pair.
struct ToBodyPair final : btDiscreteCollisionDetectorInterface::Result {
  BodyPairContacts* pairs;
  const btCollisionObjectWrapper *body0, *body1;
  void setShapeIdentifiersA(int, int) override {}
  void setShapeIdentifiersB(int, int) override {}
  void addContactPoint(const btVector3& normal_on_B_W, const btVector3& point_on_B_W,
                       btScalar distance) override {
    pairs->Add(body0, body1, normal_on_B_W, point_on_B_W, distance);
  }
};

}  // namespace

void AddBoxHullPoints(BoxHullCollisionCreateFunc& create, const PenetrationAxis& axis,
                      const PolyhedronFeatures& a, const btCollisionObjectWrapper* body0,
                      const PolyhedronFeatures& b, const btCollisionObjectWrapper* body1,
                      btScalar threshold) {
  ToBodyPair out;
  out.pairs = &create.body_pairs(), out.body0 = body0, out.body1 = body1;
  // Bullet's SAT adds the edge pair's own point when the lines are more than √ε apart (0.35 mm).
  if (axis.edge_pair && axis.depth_m * axis.depth_m > SIMD_EPSILON)
    out.addContactPoint(axis.normal_W, axis.point_on_B_W, -axis.depth_m);
  btPolyhedralContactClipping::clipHullAgainstHull(
      axis.normal_W, *a.polyhedron, *b.polyhedron, body0->getWorldTransform(),
      body1->getWorldTransform(), btScalar(-1e30f) - threshold, threshold, create.clip_in,
      create.clip_out, out);
}

namespace {

// The box-hull pair's algorithm: the test above, then Bullet's clipping, as Bullet's convex-convex
// algorithm does after its own SAT; the points go to the body pair's manifold
// (contact_reduction.h), which the world commits after collision detection. Shapes without features
// go to Bullet's algorithm, on a manifold of their own created on the first call as Bullet's
// algorithm creates it.
class BoxHullCollisionAlgorithm final : public btActivatingCollisionAlgorithm {
 public:
  BoxHullCollisionAlgorithm(const btCollisionAlgorithmConstructionInfo& info,
                            const btCollisionObjectWrapper* body0,
                            const btCollisionObjectWrapper* body1,
                            BoxHullCollisionCreateFunc* create)
      : btActivatingCollisionAlgorithm(info, body0, body1),
        manifold_(info.m_manifold),
        create_(create) {}

  ~BoxHullCollisionAlgorithm() override {
    delete bullet_;
    if (own_manifold_ && manifold_ != nullptr) m_dispatcher->releaseManifold(manifold_);
  }

  void processCollision(const btCollisionObjectWrapper* body0,
                        const btCollisionObjectWrapper* body1,
                        const btDispatcherInfo& dispatch_info, btManifoldResult* result) override {
    if (!looked_up_) {  // a pair's shapes stay the same
      a_ = create_->Features(*body0->getCollisionShape());
      b_ = create_->Features(*body1->getCollisionShape());
      looked_up_ = true;
    }
    if (a_ != nullptr && b_ != nullptr) {
      Collide(body0, body1, result->m_closestPointDistanceThreshold);
      return;
    }
    if (manifold_ == nullptr) {
      manifold_ =
          m_dispatcher->getNewManifold(body0->getCollisionObject(), body1->getCollisionObject());
      own_manifold_ = true;
    }
    result->setPersistentManifold(manifold_);
    Bullet(body0, body1).processCollision(body0, body1, dispatch_info, result);
    if (own_manifold_) result->refreshContactPoints();
  }

  btScalar calculateTimeOfImpact(btCollisionObject* body0, btCollisionObject* body1,
                                 const btDispatcherInfo& dispatch_info,
                                 btManifoldResult* result) override {
    return bullet_ != nullptr ? bullet_->calculateTimeOfImpact(body0, body1, dispatch_info, result)
                              : btScalar(1);
  }

  void getAllContactManifolds(
      btManifoldArray& manifolds) override {  // the body pair's is not this algorithm's
    if (manifold_ != nullptr && own_manifold_) manifolds.push_back(manifold_);
  }

 private:
  void Collide(const btCollisionObjectWrapper* body0, const btCollisionObjectWrapper* body1,
               btScalar closest_point_threshold) {
    const btTransform& X_WA = body0->getWorldTransform();
    const btTransform& X_WB = body1->getWorldTransform();
    BodyPairContacts& pairs = create_->body_pairs();
    const btScalar threshold =
        pairs.Manifold(*m_dispatcher, body0->getCollisionObject(), body1->getCollisionObject())
            .getContactBreakingThreshold() +
        closest_point_threshold;
    ++create_->pair_tests;
    const std::optional<PenetrationAxis> axis =
        FindPenetrationAxis(*a_, X_WA, *b_, X_WB, &separating_);
    if (axis)
      AddBoxHullPoints(*create_, *axis, *a_, body0, *b_, body1,
                       threshold);  // else apart: no new point
  }

  btConvexConvexAlgorithm& Bullet(const btCollisionObjectWrapper* body0,
                                  const btCollisionObjectWrapper* body1) {
    if (bullet_ == nullptr) {
      btCollisionAlgorithmConstructionInfo info(m_dispatcher, 0);
      info.m_manifold = manifold_;
      bullet_ = new btConvexConvexAlgorithm(manifold_, info, body0, body1, create_->depth_solver(),
                                            0, 3);  // Bullet's defaults
    }
    return *bullet_;
  }

  btPersistentManifold* manifold_;
  bool own_manifold_ = false;
  bool looked_up_ = false;
  BoxHullCollisionCreateFunc* create_;
  const PolyhedronFeatures* a_ = nullptr;  // body0's, or null when Bullet decides
  const PolyhedronFeatures* b_ = nullptr;
  SeparatingFaces separating_;  // the faces that last kept the pair apart
  btConvexConvexAlgorithm* bullet_ = nullptr;
};

}  // namespace

const PolyhedronFeatures* BoxHullCollisionCreateFunc::Features(const btCollisionShape& shape) {
  const btConvexPolyhedron* polyhedron =
      static_cast<const btPolyhedralConvexShape&>(shape).getConvexPolyhedron();
  if (polyhedron == nullptr || shape.getLocalScaling() != btVector3(1, 1, 1)) return nullptr;
  if (const auto* lent = static_cast<const PolyhedronFeatures*>(shape.getUserPointer());
      lent != nullptr && lent->polyhedron == polyhedron) {
    return lent->closed ? lent : nullptr;
  }
  auto [it, inserted] = features_.try_emplace(polyhedron);
  if (inserted) it->second = FeaturesOf(*polyhedron);
  return it->second.closed ? &it->second : nullptr;
}

btDefaultCollisionConstructionInfo BoxHullCollisionCreateFunc::ConstructionInfo() {
  btDefaultCollisionConstructionInfo info;
  info.m_customCollisionAlgorithmMaxElementSize =
      static_cast<int>(sizeof(BoxHullCollisionAlgorithm));
  return info;
}

btCollisionAlgorithm* BoxHullCollisionCreateFunc::CreateCollisionAlgorithm(
    btCollisionAlgorithmConstructionInfo& info, const btCollisionObjectWrapper* body0,
    const btCollisionObjectWrapper* body1) {
  void* memory = info.m_dispatcher1->allocateCollisionAlgorithm(sizeof(BoxHullCollisionAlgorithm));
  return new (memory) BoxHullCollisionAlgorithm(info, body0, body1, this);
}

}  // namespace ihm::sim
