#pragma once
// Contacts between a box (a pad, a finger, the palm, a fixture) and the object's compound of
// convex hull pieces. The compound algorithm (compound_collision.h) tests every piece whose box
// overlaps the other body's, every step: beside the Lego brick's pads that is about 76 pieces a
// step, of which 3 touch. Each of those tests ends at its own pair's motion bound
// (box_hull_collision.h), but the walk to it, the piece's box and the bound cost a fifth of the
// brick's trial. Here each piece keeps a lower bound on its distance to the box, and a step tests
// only the pieces whose bound the box's motion relative to the compound may have used up.
//
// The pieces that touch are the compound algorithm's, in its order (that of its tree walk), with
// the same points, and the pair counts as met (contact_reduction.h) exactly when that algorithm
// would have visited a piece, so the world's contacts are the same bits either way.
#include <btBulletCollisionCommon.h>

#include "sim/bullet/box_hull_collision.h"

namespace ihm::sim {

// Register with dispatcher.registerCollisionCreateFunc for (COMPOUND, BOX) with swapped = false
// and (BOX, COMPOUND) with swapped = true, for contact points only. A compound with a piece that
// is not a hull with polyhedral features (box_hull.Features), or a box without them, goes to
// `fallback`, the compound algorithm. Both must outlive the dispatcher's algorithms, and the
// dispatcher's pool must hold AlgorithmSize() bytes an algorithm.
class BoxCompoundCollisionCreateFunc : public btCollisionAlgorithmCreateFunc {
 public:
  BoxCompoundCollisionCreateFunc(BoxHullCollisionCreateFunc* box_hull,
                                 btCollisionAlgorithmCreateFunc* fallback, bool swapped)
      : box_hull_(box_hull), fallback_(fallback) {
    m_swapped = swapped;
  }

  btCollisionAlgorithm* CreateCollisionAlgorithm(btCollisionAlgorithmConstructionInfo& info,
                                                 const btCollisionObjectWrapper* body0,
                                                 const btCollisionObjectWrapper* body1) override;
  static int AlgorithmSize();

 private:
  BoxHullCollisionCreateFunc* box_hull_;
  btCollisionAlgorithmCreateFunc* fallback_;
};

}  // namespace ihm::sim
