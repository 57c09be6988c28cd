#pragma once
// Contacts between the object, a compound of convex hull pieces, and a body that is not a
// compound (a pad, a finger, the palm, a fixture). Bullet's compound algorithm keeps a slot for
// every child shape and walks all the slots twice a step, to refresh the children's manifolds and
// to drop the algorithms of children whose boxes no longer overlap the other body's: for the toy
// airplane's 1,184 pieces that was 16 % of a trial, while two to twenty of them are near a pad.
// This algorithm does the same work in the same order (so the contacts are the same bits) over a
// sorted list of the children that have an algorithm.
#include <btBulletCollisionCommon.h>

namespace ihm::sim {

// Register with dispatcher.registerCollisionCreateFunc for (COMPOUND, t) with swapped = false and
// (t, COMPOUND) with swapped = true, for every shape type t but a compound (Bullet's default
// configuration gives all of those its compound algorithm); it must outlive the dispatcher's
// algorithms. The dispatcher's pool must hold AlgorithmSize() bytes an algorithm.
class CompoundCollisionCreateFunc : public btCollisionAlgorithmCreateFunc {
 public:
  explicit CompoundCollisionCreateFunc(bool swapped) { m_swapped = swapped; }

  btCollisionAlgorithm* CreateCollisionAlgorithm(btCollisionAlgorithmConstructionInfo& info,
                                                 const btCollisionObjectWrapper* body0,
                                                 const btCollisionObjectWrapper* body1) override;
  static int AlgorithmSize();
};

}  // namespace ihm::sim
