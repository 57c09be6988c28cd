#include "sim/bullet/box_compound_collision.h"

#include <algorithm>
#include <optional>
#include <utility>
#include <vector>

#include <BulletCollision/BroadphaseCollision/btDbvt.h>
#include <BulletCollision/CollisionDispatch/btActivatingCollisionAlgorithm.h>
#include <BulletCollision/CollisionDispatch/btCollisionObjectWrapper.h>
#include <BulletCollision/CollisionDispatch/btManifoldResult.h>
#include <LinearMath/btAabbUtil2.h>

#include "core/check.h"

namespace ihm::sim {
namespace {

// The motion is how far any point of one side (the box, or the compound's pieces) may have moved
// in the other's frame since a reference pose. A piece is tested while its bound less the motion
// is no more than this: far above the float rounding of the relative pose (about 1e-7 m).
constexpr btScalar kSlack_m = 2e-6f;
// Pieces whose bound is this far or farther are far: they keep their bounds against a reference
// of their own and are not looked at again until the motion since it reaches the least of them.
// The near pieces are looked at every step.
constexpr btScalar kHorizon_m = 0.005f;
// A near piece found apart by g when the motion is m keeps the bound g - m (the motion from the
// reference to then, and from there to a later step, bounds the motion between the two), so the
// near pieces' reference moves along once the motion passes this.
constexpr btScalar kRestartMotion_m = 1e-4f;

const btCompoundShape& CompoundOf(const btCollisionObjectWrapper* wrap) {
  return *static_cast<const btCompoundShape*>(wrap->getCollisionShape());
}

// The features of every piece of the compound, or nothing when a piece is not a hull that has them.
std::optional<std::vector<const PolyhedronFeatures*>> PieceFeatures(
    BoxHullCollisionCreateFunc& box_hull, const btCompoundShape& compound) {
  std::vector<const PolyhedronFeatures*> features;
  for (int i = 0; i < compound.getNumChildShapes(); ++i) {
    const btCollisionShape& piece = *compound.getChildShape(i);
    const PolyhedronFeatures* f =
        piece.getShapeType() == CONVEX_HULL_SHAPE_PROXYTYPE ? box_hull.Features(piece) : nullptr;
    if (f == nullptr) return std::nullopt;
    features.push_back(f);
  }
  return features;
}

const PolyhedronFeatures* BoxFeatures(BoxHullCollisionCreateFunc& box_hull,
                                      const btCollisionShape& box) {
  return box.getShapeType() == BOX_SHAPE_PROXYTYPE ? box_hull.Features(box) : nullptr;
}

class BoxCompoundCollisionAlgorithm final : public btActivatingCollisionAlgorithm {
 public:
  BoxCompoundCollisionAlgorithm(const btCollisionAlgorithmConstructionInfo& info,
                                const btCollisionObjectWrapper* body0,
                                const btCollisionObjectWrapper* body1,
                                BoxHullCollisionCreateFunc* box_hull, bool swapped)
      : btActivatingCollisionAlgorithm(info, body0, body1), box_hull_(box_hull), swapped_(swapped) {
    const auto [compound_wrap, box_wrap] = Sides(body0, body1);
    box_features_ = BoxFeatures(*box_hull_, *box_wrap->getCollisionShape());
    IHM_DEMAND(box_features_ != nullptr);
    btVector3 min_B;
    box_wrap->getCollisionShape()->getAabb(btTransform::getIdentity(), min_B,
                                           box_half_);  // margin included
    Build(CompoundOf(compound_wrap));
  }

  void processCollision(const btCollisionObjectWrapper* body0,
                        const btCollisionObjectWrapper* body1, const btDispatcherInfo&,
                        btManifoldResult* result) override {
    IHM_DEMAND(result->m_closestPointDistanceThreshold == 0);  // registered for contact points only
    const auto [compound_wrap, box_wrap] = Sides(body0, body1);
    const btCompoundShape& compound = CompoundOf(compound_wrap);
    if (compound.getUpdateRevision() != revision_)
      Build(compound);  // pieces added, removed or moved
    const btTransform& X_WO = compound_wrap->getWorldTransform();
    const btTransform& X_WB = box_wrap->getWorldTransform();
    const btTransform X_OB = X_WO.inverseTimes(X_WB);
    const btTransform X_moving = box_moves_ ? X_OB : X_WB.inverseTimes(X_WO);
    btScalar motion = 0;
    if (!has_reference_ || Motion(X_far_reference_, X_moving) >= far_bound_m_ - kSlack_m) {
      Restart(X_OB, X_moving);
    } else {
      motion = Motion(X_reference_, X_moving);
      if (motion > kRestartMotion_m) {
        for (const int i : near_) pieces_[i].bound_m -= motion;
        X_reference_ = X_moving;
        motion = 0;
      }
    }

    // The pieces that may touch, in the compound algorithm's order.
    touching_.clear();
    for (const int i : near_) {
      Piece& piece = pieces_[i];
      if (piece.bound_m - motion > kSlack_m) continue;  // still apart
      ++box_hull_->pair_tests;
      const std::optional<PenetrationAxis> axis = FindPenetrationAxis(
          *piece.features, X_WO * compound.getChildTransform(i), *box_features_, X_WB, &piece.last);
      piece.bound_m = piece.last.certified_gap_m - motion;
      if (axis) touching_.push_back({i, *axis});
    }

    // A piece that touches has its box over the other's, so the compound algorithm visits it.
    if (touching_.empty() && !AnyPieceVisited(compound_wrap, box_wrap)) return;
    const btScalar threshold = box_hull_->body_pairs()
                                   .Manifold(*m_dispatcher, compound_wrap->getCollisionObject(),
                                             box_wrap->getCollisionObject())
                                   .getContactBreakingThreshold();
    for (const auto& [i, axis] : touching_) {
      const btTransform& X_OS = compound.getChildTransform(i);
      const btTransform X_WS = X_WO * X_OS;  // the wrapper keeps a reference
      const btCollisionObjectWrapper piece_wrap(compound_wrap, compound.getChildShape(i),
                                                compound_wrap->getCollisionObject(), X_WS, X_OS, -1,
                                                i);
      AddBoxHullPoints(*box_hull_, axis, *pieces_[i].features, &piece_wrap, *box_features_,
                       box_wrap, threshold);
    }
  }

  btScalar calculateTimeOfImpact(btCollisionObject*, btCollisionObject*, const btDispatcherInfo&,
                                 btManifoldResult*) override {
    return btScalar(1);  // the world steps discretely
  }

  void getAllContactManifolds(btManifoldArray&) override {
  }  // the body pair's manifold is not this algorithm's

 private:
  struct Piece {
    const PolyhedronFeatures* features = nullptr;
    btVector3 centre_O{0, 0, 0}, half_O{0, 0, 0};  // the piece's box in the compound's frame
    SeparatingFaces last;                          // what kept it apart from the box last
    // The piece is at least this far from the box, less the motion since its reference: the near
    // pieces' or the far pieces'.
    btScalar bound_m = 0;
    bool near = false;
  };

  std::pair<const btCollisionObjectWrapper*, const btCollisionObjectWrapper*> Sides(
      const btCollisionObjectWrapper* body0, const btCollisionObjectWrapper* body1) const {
    return swapped_ ? std::pair{body1, body0} : std::pair{body0, body1};
  }

  // The pieces' features and boxes, and the order in which the compound algorithm's walk of the
  // tree of child boxes reaches them (children[1] before children[0], as btDbvt's stack pops).
  void Build(const btCompoundShape& compound) {
    const std::optional<std::vector<const PolyhedronFeatures*>> features =
        PieceFeatures(*box_hull_, compound);
    IHM_DEMAND(features.has_value());  // the pieces stay hulls with features
    revision_ = compound.getUpdateRevision();
    pieces_.assign(features->size(), Piece{});
    for (std::size_t i = 0; i < pieces_.size(); ++i) {
      pieces_[i].features = (*features)[i];
      const int child = static_cast<int>(i);
      btVector3 min_O, max_O;
      compound.getChildShape(child)->getAabb(compound.getChildTransform(child), min_O, max_O);
      pieces_[i].centre_O = (min_O + max_O) / 2;
      pieces_[i].half_O = (max_O - min_O) / 2;
    }
    // The motion is measured for the side whose farthest point from its origin is nearer, the
    // box's in the compound's frame or the pieces' in the box's: a pad beside the object, the
    // object beside a table.
    btScalar compound_reach = 0;
    for (const Piece& piece : pieces_)
      compound_reach = btMax(compound_reach, (piece.centre_O.absolute() + piece.half_O).length());
    const btScalar box_reach = box_half_.length();
    box_moves_ = box_reach <= compound_reach;
    reach_m_ = box_moves_ ? box_reach : compound_reach;
    order_.clear();
    if (const btDbvt* tree = compound.getDynamicAabbTree()) {
      std::vector<const btDbvtNode*> stack;
      if (tree->m_root != nullptr) stack.push_back(tree->m_root);
      while (!stack.empty()) {
        const btDbvtNode* node = stack.back();
        stack.pop_back();
        if (node->isinternal()) {
          stack.push_back(node->childs[0]);
          stack.push_back(node->childs[1]);
        } else {
          order_.push_back(node->dataAsInt);
        }
      }
    } else {
      for (int i = 0; i < compound.getNumChildShapes(); ++i) order_.push_back(i);
    }
    has_reference_ = false;
  }

  // How far any point of the moving side may have moved since a reference, X_moving its pose in the
  // other side's frame now and X_reference then: |t - t0| + |R - R0|_F times its reach.
  btScalar Motion(const btTransform& X_reference, const btTransform& X_moving) const {
    const btMatrix3x3& R = X_moving.getBasis();
    const btMatrix3x3& R0 = X_reference.getBasis();
    btScalar rotated2 = 0;
    for (int i = 0; i < 3; ++i) rotated2 += (R[i] - R0[i]).length2();
    return (X_moving.getOrigin() - X_reference.getOrigin()).length() + btSqrt(rotated2) * reach_m_;
  }

  // How far apart the box and a piece's box in the compound's frame are at least: their widest
  // separation along the three axes of either (zero where none separates them).
  btScalar BoxGap(const Piece& piece, const btTransform& X_OB) const {
    const btMatrix3x3& R = X_OB.getBasis();  // columns: the box's axes in the compound's frame
    const btVector3 offset_O = piece.centre_O - X_OB.getOrigin();
    btScalar gap = 0;
    for (int k = 0; k < 3; ++k) {
      const btScalar box_extent = btFabs(R[k][0]) * box_half_.x() +
                                  btFabs(R[k][1]) * box_half_.y() + btFabs(R[k][2]) * box_half_.z();
      gap = btMax(gap, btFabs(offset_O[k]) - piece.half_O[k] - box_extent);
      const btVector3 axis(R[0][k], R[1][k], R[2][k]);
      const btScalar piece_extent = btFabs(axis.x()) * piece.half_O.x() +
                                    btFabs(axis.y()) * piece.half_O.y() +
                                    btFabs(axis.z()) * piece.half_O.z();
      gap = btMax(gap, btFabs(axis.dot(offset_O)) - box_half_[k] - piece_extent);
    }
    return gap;
  }

  // The pose now becomes both references: each piece keeps its bound less the motion since its
  // reference, or where that falls within the horizon the gap between the box and the piece's box,
  // if wider; then the pieces are sorted into near and far anew.
  void Restart(const btTransform& X_OB, const btTransform& X_moving) {
    const btScalar near_motion = has_reference_ ? Motion(X_reference_, X_moving) : 0;
    const btScalar far_motion = has_reference_ ? Motion(X_far_reference_, X_moving) : 0;
    for (Piece& piece : pieces_) {
      piece.bound_m =
          has_reference_ ? piece.bound_m - (piece.near ? near_motion : far_motion) : btScalar(0);
      if (piece.bound_m < kHorizon_m) piece.bound_m = btMax(piece.bound_m, BoxGap(piece, X_OB));
    }
    near_.clear();
    far_bound_m_ = BT_LARGE_FLOAT;
    for (const int i : order_) {
      Piece& piece = pieces_[i];
      piece.near = piece.bound_m < kHorizon_m;
      if (piece.near) {
        near_.push_back(i);
      } else {
        far_bound_m_ = btMin(far_bound_m_, piece.bound_m);
      }
    }
    X_reference_ = X_far_reference_ = X_moving;
    has_reference_ = true;
  }

  // Whether the compound algorithm would visit a piece this step: one whose box in the world
  // overlaps the box's, reached by its walk of the tree (the arithmetic is that algorithm's).
  bool AnyPieceVisited(const btCollisionObjectWrapper* compound_wrap,
                       const btCollisionObjectWrapper* box_wrap) {
    const btCompoundShape& compound = CompoundOf(compound_wrap);
    struct Visitor final : btDbvt::ICollide {
      const btCompoundShape* compound;
      const btTransform* X_WO;
      btVector3 box_min_W, box_max_W;
      bool visited = false;
      void Process(const btDbvtNode* leaf) override { Visit(leaf->dataAsInt); }
      void Visit(int i) {
        if (visited) return;
        btVector3 min_W, max_W;
        compound->getChildShape(i)->getAabb(*X_WO * compound->getChildTransform(i), min_W, max_W);
        visited = TestAabbAgainstAabb2(min_W, max_W, box_min_W, box_max_W);
      }
    } visitor;
    visitor.compound = &compound;
    visitor.X_WO = &compound_wrap->getWorldTransform();
    const btCollisionShape& box = *box_wrap->getCollisionShape();
    box.getAabb(box_wrap->getWorldTransform(), visitor.box_min_W, visitor.box_max_W);
    if (const btDbvt* tree = compound.getDynamicAabbTree()) {
      btVector3 box_min_O, box_max_O;
      box.getAabb(compound_wrap->getWorldTransform().inverse() * box_wrap->getWorldTransform(),
                  box_min_O, box_max_O);
      const ATTRIBUTE_ALIGNED16(btDbvtVolume) bounds = btDbvtVolume::FromMM(box_min_O, box_max_O);
      tree->collideTVNoStackAlloc(tree->m_root, bounds, stack_, visitor);
    } else {
      for (int i = 0; i < compound.getNumChildShapes(); ++i) visitor.Visit(i);
    }
    return visitor.visited;
  }

  BoxHullCollisionCreateFunc* box_hull_;
  bool swapped_;  // body1 is the compound
  const PolyhedronFeatures* box_features_ = nullptr;
  btVector3 box_half_{0, 0, 0};  // the box's half extents, margin included
  bool box_moves_ =
      true;  // the motion is the box's in the compound's frame, else the pieces' in the box's
  btScalar reach_m_ = 0;  // how far the moving side's points lie from its origin at most
  int revision_ = 0;
  std::vector<Piece> pieces_;  // by child index
  std::vector<int> order_;     // child indices in the compound algorithm's order
  std::vector<int>
      near_;  // those whose bound was within kHorizon_m at the last restart, in that order
  btScalar far_bound_m_ = BT_LARGE_FLOAT;  // the least bound of the others
  // The moving side's pose at the near pieces' reference and at the far pieces'.
  btTransform X_reference_ = btTransform::getIdentity(),
              X_far_reference_ = btTransform::getIdentity();
  bool has_reference_ = false;
  struct Touching {
    int child;
    PenetrationAxis axis;
  };
  std::vector<Touching> touching_;                 // scratch
  btAlignedObjectArray<const btDbvtNode*> stack_;  // the tree walk's
};

}  // namespace

btCollisionAlgorithm* BoxCompoundCollisionCreateFunc::CreateCollisionAlgorithm(
    btCollisionAlgorithmConstructionInfo& info, const btCollisionObjectWrapper* body0,
    const btCollisionObjectWrapper* body1) {
  const btCollisionObjectWrapper* compound_wrap = m_swapped ? body1 : body0;
  const btCollisionObjectWrapper* box_wrap = m_swapped ? body0 : body1;
  if (BoxFeatures(*box_hull_, *box_wrap->getCollisionShape()) == nullptr ||
      !PieceFeatures(*box_hull_, CompoundOf(compound_wrap))) {
    return fallback_->CreateCollisionAlgorithm(info, body0, body1);
  }
  void* memory =
      info.m_dispatcher1->allocateCollisionAlgorithm(sizeof(BoxCompoundCollisionAlgorithm));
  return new (memory) BoxCompoundCollisionAlgorithm(info, body0, body1, box_hull_, m_swapped);
}

int BoxCompoundCollisionCreateFunc::AlgorithmSize() {
  return static_cast<int>(sizeof(BoxCompoundCollisionAlgorithm));
}

}  // namespace ihm::sim
