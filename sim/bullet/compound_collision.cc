#include "sim/bullet/compound_collision.h"

#include <algorithm>
#include <utility>
#include <vector>

#include <BulletCollision/BroadphaseCollision/btDbvt.h>
#include <BulletCollision/CollisionDispatch/btActivatingCollisionAlgorithm.h>
#include <BulletCollision/CollisionDispatch/btCollisionObjectWrapper.h>
#include <BulletCollision/CollisionDispatch/btManifoldResult.h>
#include <LinearMath/btAabbUtil2.h>

namespace ihm::sim {
namespace {

class CompoundCollisionAlgorithm final : public btActivatingCollisionAlgorithm {
 public:
  CompoundCollisionAlgorithm(const btCollisionAlgorithmConstructionInfo& info,
                             const btCollisionObjectWrapper* body0,
                             const btCollisionObjectWrapper* body1, bool swapped)
      : btActivatingCollisionAlgorithm(info, body0, body1),
        swapped_(swapped),
        shared_manifold_(info.m_manifold) {
    const auto [compound, other] = Sides(body0, body1);
    revision_ = ShapeOf(compound).getUpdateRevision();
    Allocate(compound, other);
  }

  ~CompoundCollisionAlgorithm() override { FreeAll(); }

  void processCollision(const btCollisionObjectWrapper* body0,
                        const btCollisionObjectWrapper* body1,
                        const btDispatcherInfo& dispatch_info, btManifoldResult* result) override {
    const auto [compound_wrap, other_wrap] = Sides(body0, body1);
    const btCompoundShape& compound = ShapeOf(compound_wrap);
    if (compound.getUpdateRevision() !=
        revision_) {  // children added, removed or moved: start over
      FreeAll();
      Allocate(compound_wrap, other_wrap);
      revision_ = compound.getUpdateRevision();
    }
    if (slots_.empty()) return;
    ++step_;

    // The children's own manifolds follow their bodies.
    for (const int i : active_) {
      manifolds_.resize(0);
      slots_[i]->getAllContactManifolds(manifolds_);
      for (int m = 0; m < manifolds_.size(); ++m) {
        if (manifolds_[m]->getNumContacts() == 0) continue;
        result->setPersistentManifold(manifolds_[m]);
        result->refreshContactPoints();
        result->setPersistentManifold(nullptr);
      }
    }

    // Collide the children whose boxes (widened by the closest-point distance) overlap the other
    // body's, found through the compound's tree of child boxes where it has one.
    ChildVisitor visitor{this, compound, compound_wrap, other_wrap, dispatch_info, result};
    other_wrap->getCollisionShape()->getAabb(other_wrap->getWorldTransform(), visitor.other_min_W,
                                             visitor.other_max_W);
    const btScalar widen = result->m_closestPointDistanceThreshold;
    visitor.widen = btVector3(widen, widen, widen);
    if (const btDbvt* tree = compound.getDynamicAabbTree()) {
      btVector3 other_min_C, other_max_C;  // the other body's box in the compound's frame
      other_wrap->getCollisionShape()->getAabb(
          compound_wrap->getWorldTransform().inverse() * other_wrap->getWorldTransform(),
          other_min_C, other_max_C);
      const ATTRIBUTE_ALIGNED16(btDbvtVolume) bounds =
          btDbvtVolume::FromMM(other_min_C - visitor.widen, other_max_C + visitor.widen);
      tree->collideTVNoStackAlloc(tree->m_root, bounds, stack_, visitor);
    } else {
      for (int i = 0; i < compound.getNumChildShapes(); ++i) visitor.Collide(i);
    }

    // A child whose box has left the other body's loses its algorithm (and its points with it).
    std::size_t kept = 0;
    for (const int i : active_) {
      ChildBox& box = child_boxes_[i];
      if (box.step != step_) {  // not visited this step
        compound.getChildShape(i)->getAabb(
            compound_wrap->getWorldTransform() * compound.getChildTransform(i), box.min_W,
            box.max_W);
      }
      if (TestAabbAgainstAabb2(box.min_W, box.max_W, visitor.other_min_W, visitor.other_max_W)) {
        active_[kept++] = i;
      } else {
        Free(i);
      }
    }
    active_.resize(kept);
  }

  btScalar calculateTimeOfImpact(btCollisionObject*, btCollisionObject*, const btDispatcherInfo&,
                                 btManifoldResult*) override {
    return btScalar(1);  // the world steps discretely
  }

  void getAllContactManifolds(btManifoldArray& manifolds) override {
    for (const int i : active_) slots_[i]->getAllContactManifolds(manifolds);
  }

 private:
  // Visits the tree's leaves that overlap the other body's box.
  struct ChildVisitor final : btDbvt::ICollide {
    CompoundCollisionAlgorithm* algorithm;
    const btCompoundShape& compound;
    const btCollisionObjectWrapper* compound_wrap;
    const btCollisionObjectWrapper* other_wrap;
    const btDispatcherInfo& dispatch_info;
    btManifoldResult* result;
    btVector3 other_min_W, other_max_W;
    btVector3 widen;

    ChildVisitor(CompoundCollisionAlgorithm* algorithm, const btCompoundShape& compound,
                 const btCollisionObjectWrapper* compound_wrap,
                 const btCollisionObjectWrapper* other_wrap, const btDispatcherInfo& dispatch_info,
                 btManifoldResult* result)
        : algorithm(algorithm),
          compound(compound),
          compound_wrap(compound_wrap),
          other_wrap(other_wrap),
          dispatch_info(dispatch_info),
          result(result) {}

    void Process(const btDbvtNode* leaf) override { Collide(leaf->dataAsInt); }

    void Collide(int index) {
      const btCollisionShape* child = compound.getChildShape(index);
      const btTransform& X_CS = compound.getChildTransform(index);
      const btTransform X_WS = compound_wrap->getWorldTransform() * X_CS;
      ChildBox& box = algorithm->child_boxes_[index];
      child->getAabb(X_WS, box.min_W, box.max_W);
      box.step = algorithm->step_;
      if (!TestAabbAgainstAabb2(box.min_W - widen, box.max_W + widen, other_min_W, other_max_W))
        return;
      const btCollisionObjectWrapper child_wrap(
          compound_wrap, child, compound_wrap->getCollisionObject(), X_WS, X_CS, -1, index);
      // A closest-point query gets an algorithm for this call only, as Bullet's does.
      const bool closest_points = result->m_closestPointDistanceThreshold > 0;
      btCollisionAlgorithm* child_algorithm =
          closest_points ? algorithm->m_dispatcher->findAlgorithm(&child_wrap, other_wrap, nullptr,
                                                                  BT_CLOSEST_POINT_ALGORITHMS)
                         : algorithm->SlotFor(index, &child_wrap, other_wrap);
      // The points the child adds are the compound's side of the result, named by the child.
      const bool compound_is_0 = result->getBody0Internal() == compound_wrap->getCollisionObject();
      const btCollisionObjectWrapper* replaced =
          compound_is_0 ? result->getBody0Wrap() : result->getBody1Wrap();
      if (compound_is_0) {
        result->setBody0Wrap(&child_wrap);
        result->setShapeIdentifiersA(-1, index);
      } else {
        result->setBody1Wrap(&child_wrap);
        result->setShapeIdentifiersB(-1, index);
      }
      child_algorithm->processCollision(&child_wrap, other_wrap, dispatch_info, result);
      if (compound_is_0) {
        result->setBody0Wrap(replaced);
      } else {
        result->setBody1Wrap(replaced);
      }
      if (closest_points) {
        child_algorithm->~btCollisionAlgorithm();
        algorithm->m_dispatcher->freeCollisionAlgorithm(child_algorithm);
      }
    }
  };

  std::pair<const btCollisionObjectWrapper*, const btCollisionObjectWrapper*> Sides(
      const btCollisionObjectWrapper* body0, const btCollisionObjectWrapper* body1) const {
    return swapped_ ? std::pair{body1, body0} : std::pair{body0, body1};
  }

  static const btCompoundShape& ShapeOf(const btCollisionObjectWrapper* wrap) {
    return *static_cast<const btCompoundShape*>(wrap->getCollisionShape());
  }

  // A compound with a tree of child boxes gets its children's algorithms when their boxes first
  // overlap; one without gets them all now, as Bullet's algorithm does.
  void Allocate(const btCollisionObjectWrapper* compound_wrap,
                const btCollisionObjectWrapper* other_wrap) {
    const btCompoundShape& compound = ShapeOf(compound_wrap);
    slots_.assign(static_cast<std::size_t>(compound.getNumChildShapes()), nullptr);
    child_boxes_.assign(slots_.size(), ChildBox{});
    active_.clear();
    if (compound.getDynamicAabbTree() != nullptr) return;
    for (int i = 0; i < compound.getNumChildShapes(); ++i) {
      // The child's pose is not known yet and not used to choose an algorithm.
      const btCollisionObjectWrapper child_wrap(compound_wrap, compound.getChildShape(i),
                                                compound_wrap->getCollisionObject(),
                                                compound_wrap->getWorldTransform(), -1, i);
      slots_[i] = m_dispatcher->findAlgorithm(&child_wrap, other_wrap, shared_manifold_,
                                              BT_CONTACT_POINT_ALGORITHMS);
      active_.push_back(i);
    }
  }

  btCollisionAlgorithm* SlotFor(int index, const btCollisionObjectWrapper* child_wrap,
                                const btCollisionObjectWrapper* other_wrap) {
    if (slots_[index] == nullptr) {
      slots_[index] = m_dispatcher->findAlgorithm(child_wrap, other_wrap, shared_manifold_,
                                                  BT_CONTACT_POINT_ALGORITHMS);
      active_.insert(std::upper_bound(active_.begin(), active_.end(), index), index);
    }
    return slots_[index];
  }

  void Free(int index) {
    slots_[index]->~btCollisionAlgorithm();
    m_dispatcher->freeCollisionAlgorithm(slots_[index]);
    slots_[index] = nullptr;
  }

  void FreeAll() {
    for (const int i : active_) Free(i);
    active_.clear();
  }

  bool swapped_;  // body1 is the compound
  btPersistentManifold* shared_manifold_;
  int revision_ = 0;
  std::vector<btCollisionAlgorithm*> slots_;  // by child index; null where the child has none
  std::vector<int> active_;                   // the children with an algorithm, in increasing order
  // Each child's box in the world as last found, and in which call: the visit's box serves the
  // check for overlap after it.
  struct ChildBox {
    btVector3 min_W, max_W;
    long long step = -1;
  };
  std::vector<ChildBox> child_boxes_;
  long long step_ = 0;                             // calls of processCollision
  btManifoldArray manifolds_;                      // scratch
  btAlignedObjectArray<const btDbvtNode*> stack_;  // the tree walk's
};

}  // namespace

btCollisionAlgorithm* CompoundCollisionCreateFunc::CreateCollisionAlgorithm(
    btCollisionAlgorithmConstructionInfo& info, const btCollisionObjectWrapper* body0,
    const btCollisionObjectWrapper* body1) {
  void* memory = info.m_dispatcher1->allocateCollisionAlgorithm(sizeof(CompoundCollisionAlgorithm));
  return new (memory) CompoundCollisionAlgorithm(info, body0, body1, m_swapped);
}

int CompoundCollisionCreateFunc::AlgorithmSize() {
  return static_cast<int>(sizeof(CompoundCollisionAlgorithm));
}

}  // namespace ihm::sim
