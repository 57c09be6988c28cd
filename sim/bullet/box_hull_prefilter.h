#pragma once
// A cheap first test for Bullet's box-against-convex-hull pairs. Bullet runs its full separating
// axis test (SAT) on every hull piece whose world AABB overlaps a box's, and a tilted finger's AABB
// holds most of a small object's pieces: in a held tuna can's trial, 99 % of those tests find the
// pair apart. Here the box is first tested against the hull on the box's and the hull's face
// axes, with a few operations per face; a pair apart there is apart for Bullet too, and gets what
// Bullet gives a separated pair (no new contact point, its manifold refreshed). Every other pair
// goes to Bullet's own convex-convex algorithm unchanged, so the contacts are Bullet's.
#include <BulletCollision/NarrowPhaseCollision/btGjkEpaPenetrationDepthSolver.h>
#include <btBulletCollisionCommon.h>

namespace ihm::sim {

// Register with dispatcher.registerCollisionCreateFunc for (BOX, CONVEX_HULL) and
// (CONVEX_HULL, BOX); it must outlive the dispatcher's algorithms.
struct BoxHullPrefilterCreateFunc : public btCollisionAlgorithmCreateFunc {
  btCollisionAlgorithm* CreateCollisionAlgorithm(btCollisionAlgorithmConstructionInfo& info, const btCollisionObjectWrapper* body0,
                                                 const btCollisionObjectWrapper* body1) override;

 private:
  btGjkEpaPenetrationDepthSolver depth_solver_;  // Bullet's default; its SAT path never consults it
};

// True when the box lies more than gap_m beyond one of its own faces from every vertex of the
// hull, or more than gap_m in front of one of the hull's face planes: a separating axis Bullet's
// SAT tests too, so Bullet would find the pair apart. Pairs apart only along an edge-edge axis
// answer false, and Bullet decides.
bool BoxApartFromHull(const btBoxShape& box, const btTransform& X_WBox, const btConvexHullShape& hull, const btTransform& X_WHull,
                      double gap_m);

}  // namespace ihm::sim
