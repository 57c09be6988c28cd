#pragma once
// One contact manifold per body pair. An object is a compound of convex hull pieces, and Bullet
// gives each pad-piece pair its own manifold of up to four points, so a pad along the Lego brick's
// side (a wall of many thin pieces) held 30-40 points where four carry the same patch. Each point
// costs the solver four rows (normal, two friction directions, spinning; the world drops the two
// rolling rows Bullet would add), 30 times a step. Here the pieces' collision algorithms hand
// their points to the pair during collision detection, and after it the pair's manifold keeps at
// most four that span the patch. A point where the manifold already holds one replaces it in
// place, keeping its warm start and friction anchor, and the choice favours such points, so a
// resting grasp keeps the same four.
#include <btBulletCollisionCommon.h>

#include <functional>
#include <vector>

#include <BulletDynamics/Dynamics/btDiscreteDynamicsWorld.h>

namespace ihm::sim {

// A contact point as btManifoldResult::addContactPoint takes it, in the order of the pair's
// manifold (body 0 is A): on B, with B's normal pointing towards A, and the signed distance
// (negative when the bodies overlap).
struct ContactCandidate {
  btVector3 normal_on_B_W;
  btVector3 point_on_B_W;
  btScalar distance;
  int index_a = -1, index_b = -1;  // the compound children the point lies on (-1: not a child)
  bool held = false;               // at a point the manifold holds from the step before
};

inline constexpr int kContactsPerBodyPair = 4;  // as many as one Bullet manifold holds

// At most four of the candidates, as indices into them. Of the points in contact (distance <= 0),
// which carry the load, those that span them: the farthest from their centroid across the mean
// normal, the farthest from that one, and the farthest on either side of the line through both
// (as Bullet's manifold and Jolt's PruneContactPoints keep the largest area). Where that leaves
// room, the points about to touch that lie farthest from those chosen, which a turn of the object
// would meet. A point held from the step before wins a near tie, so the choice does not flicker
// between two corners. With four candidates or fewer, all of them; with none in contact, the
// span of all.
std::vector<int> SpanningContacts(const std::vector<ContactCandidate>& candidates);

// The body pairs' manifolds: fed by the collision algorithms during collision detection, then
// committed. Deterministic: pairs are kept in the order first met.
class BodyPairContacts {
 public:
  // The pair's manifold, created when the pair is first met (as Bullet's algorithms create theirs);
  // marks the pair as met this step. Its breaking threshold bounds the points worth adding.
  const btPersistentManifold& Manifold(btDispatcher& dispatcher, const btCollisionObject* a,
                                       const btCollisionObject* b);
  // A point between the bodies of a and b (body or child wrappers), as for btManifoldResult.
  void Add(const btCollisionObjectWrapper* a, const btCollisionObjectWrapper* b,
           const btVector3& normal_on_B_W, const btVector3& point_on_B_W, btScalar distance);
  // After collision detection: each pair's manifold takes its spanning points and drops the ones it
  // held that none of them replaces; a pair with no points this step only has its manifold
  // refreshed, and a pair not met and left with no points gives its manifold back.
  void Commit(btDispatcher& dispatcher);
  // Gives every manifold back; before the dispatcher goes.
  void Release(btDispatcher& dispatcher);

 private:
  struct Pair {
    const btCollisionObject* body0;
    const btCollisionObject* body1;
    btPersistentManifold* manifold;
    std::vector<ContactCandidate> candidates;
    std::vector<int>
        entry;  // scratch: the manifold point each candidate is, or finds again (-1: none)
    bool met = false;
  };
  Pair* Find(const btCollisionObject* a, const btCollisionObject* b);  // null when never met
  void CommitPair(Pair& pair);

  std::vector<Pair> pairs_;
};

// Bullet's world, whose body pairs' manifolds take their points after each collision detection,
// and whose owner may cap the velocities the solver found before they move the bodies.
class BodyPairDynamicsWorld final : public btDiscreteDynamicsWorld {
 public:
  BodyPairDynamicsWorld(btCollisionDispatcher* dispatcher, btBroadphaseInterface* broadphase,
                        btConstraintSolver* solver, btCollisionConfiguration* configuration,
                        BodyPairContacts* body_pairs)
      : btDiscreteDynamicsWorld(dispatcher, broadphase, solver, configuration),
        body_pairs_(body_pairs) {}

  void performDiscreteCollisionDetection() override {
    btDiscreteDynamicsWorld::performDiscreteCollisionDetection();
    body_pairs_->Commit(*getDispatcher());
  }

  void set_velocity_cap(std::function<void()> cap) { velocity_cap_ = std::move(cap); }

 protected:
  void integrateTransforms(btScalar time_step) override {
    if (velocity_cap_) velocity_cap_();
    btDiscreteDynamicsWorld::integrateTransforms(time_step);
  }

 private:
  BodyPairContacts* body_pairs_;
  std::function<void()> velocity_cap_;
};

}  // namespace ihm::sim
