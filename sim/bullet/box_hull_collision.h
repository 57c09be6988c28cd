#pragma once
// Contacts between a box (a pad, a finger, the palm, a fixture) and a convex hull piece of the
// object. Bullet's separating axis test (btPolyhedralContactClipping::findSeparatingAxis) projects
// every vertex of both shapes on every face normal and every pair of edge directions: for a hull
// piece of 128 vertices under a pad that is about 1,200 axes of 136 vertices each, 80-90 % of an
// awake trial. The test here finds the same axis of least penetration from the face normals (one
// support computation each) and from the only edge pairs that can give it, those that form a face
// of the Minkowski difference (their arcs cross on the Gauss map). Its axis then goes to Bullet's
// contact clipping, as in Bullet's convex-convex algorithm, so the contact points are Bullet's.
#include <btBulletCollisionCommon.h>

#include <optional>
#include <unordered_map>
#include <utility>
#include <vector>

#include <BulletCollision/CollisionShapes/btConvexPolyhedron.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkEpaPenetrationDepthSolver.h>
#include <BulletCollision/NarrowPhaseCollision/btPolyhedralContactClipping.h>

#include "sim/bullet/contact_reduction.h"

namespace ihm::sim {

// What the test needs of a convex polyhedron beyond Bullet's btConvexPolyhedron: each face's plane
// and each edge with the two faces it joins, all in the polyhedron's frame.
struct PolyhedronFeatures {
  struct Edge {
    int vertex0, vertex1;
    int face0, face1;      // face0 walks vertex0 -> vertex1, face1 the other way
    btVector3 arc_normal;  // n(face1) x n(face0): the plane of the edge's arc on the Gauss map
  };
  const btConvexPolyhedron* polyhedron = nullptr;
  std::vector<btVector3> face_normals;  // unit, outward
  std::vector<btScalar> face_offsets;   // n.x on the face
  std::vector<Edge> edges;
  // Edges whose arcs lie in one plane of the Gauss map (a box's 12 edges make 3): the plane's unit
  // normal, and each edge with the sign of its arc normal along it.
  struct ArcPlane {
    btVector3 normal;
    std::vector<int> edges;
    std::vector<btScalar> signs;
  };
  std::vector<ArcPlane> arc_planes;
  // The projections on an axis run over every vertex or face normal, so those are also kept as
  // columns of x, y and z, padded with copies of the first to a multiple of kColumnLanes.
  static constexpr int kColumnLanes = 4;
  struct Columns {
    std::vector<btScalar> x, y, z;
  };
  Columns vertex_columns, normal_columns;
  std::vector<btScalar> padded_face_offsets;
  // The faces, each once, in pairs with the face whose normal is exactly its negative (-1 where
  // there is none): one pass over the other shape's vertices gives both their depths.
  std::vector<std::pair<int, int>> opposite_faces;
  // Every face edge has its twin in another face and the polyhedron is not flat; if not, Bullet's
  // SAT decides.
  bool closed = false;
  btScalar max_vertex_norm = 0;  // how far the farthest vertex lies from the frame's origin
};
PolyhedronFeatures FeaturesOf(const btConvexPolyhedron& polyhedron);

// The axis along which A is least deep in B, or nothing when a face normal or an edge pair
// separates them.
struct PenetrationAxis {
  btVector3 normal_W;  // unit, from B towards A: the way A moves to come apart
  btScalar depth_m;    // how far A must move along normal_W, >= 0
  bool edge_pair = false;
  btVector3 point_on_B_W;  // for an edge pair: the point of B's edge line nearest A's
};
// The face normals (or the edge pair) that last separated a pair, tried first: a pair apart one
// step (most pairs the broadphase hands over) is most often apart along the same axis the next.
// They are named in the test's own terms, so a hint only ever repeats a projection the whole test
// would make (an edge pair's only while their arcs still cross, as the whole test requires).
// Before any projection, a pair whose shapes have moved relative to each other by less than the
// gap found along that axis is still apart: no point of P can have crossed it.
struct SeparatingFaces {
  enum Kind : int { kNone, kBlockOfQ, kPairOfP, kEdgePair };
  Kind kind = kNone;
  int index =
      0;  // Q's faces kColumnLanes at a time from this one, P's opposite_faces entry, or P's edge
  int q_edge = 0;      // kEdgePair: Q's edge
  btScalar gap_m = 0;  // the shapes' separation along the axis when it was found
  btTransform X_QP = btTransform::getIdentity();  // and P's pose in Q's frame then
  int kept_by_motion = 0;                         // calls answered by the motion bound alone
  // After a call: how far apart the shapes are at least (0 when they may touch), for callers that
  // keep their own bound on the pair (box_compound_collision.h).
  btScalar certified_gap_m = 0;
};

// With `last`, the faces in it go first and it is updated; the answer is the same either way.
std::optional<PenetrationAxis> FindPenetrationAxis(const PolyhedronFeatures& a,
                                                   const btTransform& X_WA,
                                                   const PolyhedronFeatures& b,
                                                   const btTransform& X_WB,
                                                   SeparatingFaces* last = nullptr);

class BoxHullCollisionCreateFunc;

// Bullet's contact clipping along the test's axis, plus an edge pair's own point, as Bullet's
// convex-convex algorithm adds them after its SAT: the points of A (on body0) and B (on body1)
// within threshold go to their body pair, whose manifold the caller has asked for first.
void AddBoxHullPoints(BoxHullCollisionCreateFunc& create, const PenetrationAxis& axis,
                      const PolyhedronFeatures& a, const btCollisionObjectWrapper* body0,
                      const PolyhedronFeatures& b, const btCollisionObjectWrapper* body1,
                      btScalar threshold);

// Register with dispatcher.registerCollisionCreateFunc for (BOX, CONVEX_HULL) and
// (CONVEX_HULL, BOX); it must outlive the dispatcher's algorithms. It keeps each polyhedron's
// features, built on first contact, for as long as it lives (the world's shapes live as long).
// Its algorithms' points reach the manifolds only when body_pairs() commits them, after each
// collision detection; body_pairs().Release gives the manifolds back before the dispatcher goes.
class BoxHullCollisionCreateFunc : public btCollisionAlgorithmCreateFunc {
 public:
  // The dispatcher's pool holds algorithms of Bullet's sizes; this one is larger than Bullet's
  // convex-convex algorithm, so the pool must be made for it: a configuration built with these.
  static btDefaultCollisionConstructionInfo ConstructionInfo();

  btCollisionAlgorithm* CreateCollisionAlgorithm(btCollisionAlgorithmConstructionInfo& info,
                                                 const btCollisionObjectWrapper* body0,
                                                 const btCollisionObjectWrapper* body1) override;
  // The features of a shape's polyhedron; null for a scaled shape or one without polyhedral
  // features (whose polyhedron may not be where the shape is), which go to Bullet's algorithm. A
  // shape whose user pointer holds its polyhedron's features (FeaturesOf) lends them: the world's
  // object pieces, shared by the worlds of a shape store, have theirs built once.
  const PolyhedronFeatures* Features(const btCollisionShape& shape);
  btConvexPenetrationDepthSolver* depth_solver() { return &depth_solver_; }
  BodyPairContacts& body_pairs() { return body_pairs_; }
  // The contact clipping's scratch, one for the world's pairs (a world collides one pair at a
  // time), kept out of the algorithms, which each pad-piece pair has.
  btVertexArray clip_in, clip_out;
  long long pair_tests = 0;  // box-hull tests run by the world's algorithms, counted for the tests

 private:
  std::unordered_map<const btConvexPolyhedron*, PolyhedronFeatures> features_;
  btGjkEpaPenetrationDepthSolver depth_solver_;  // Bullet's default, for the shapes it decides
  BodyPairContacts body_pairs_;
};

}  // namespace ihm::sim
