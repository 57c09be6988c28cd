#include "sim/bullet/compound_collision.h"

#include <cstring>
#include <memory>
#include <vector>

#include <BulletCollision/CollisionDispatch/btCompoundCollisionAlgorithm.h>
#include <btBulletDynamicsCommon.h>
#include <gtest/gtest.h>

namespace ihm::sim {
namespace {

// A slab of 60 convex pieces (each a 2 cm cube, as hull points) thrown tumbling onto a floor and
// against a cylinder, in a Bullet world with Bullet's compound algorithm or with ours.
class World {
 public:
  World(bool ours, bool child_tree) {
    if (ours) {
      for (int type = 0; type < MAX_BROADPHASE_COLLISION_TYPES; ++type) {
        if (type == COMPOUND_SHAPE_PROXYTYPE) continue;
        dispatcher_.registerCollisionCreateFunc(COMPOUND_SHAPE_PROXYTYPE, type, &compound_);
        dispatcher_.registerCollisionCreateFunc(type, COMPOUND_SHAPE_PROXYTYPE, &swapped_compound_);
      }
    }
    world_.setGravity(btVector3(0, 0, -9.81f));
    Add(std::make_unique<btBoxShape>(btVector3(1, 1, 0.05f)), 0, btTransform(btQuaternion::getIdentity(), btVector3(0, 0, -0.05f)));
    cylinder_ = Add(std::make_unique<btCylinderShapeZ>(btVector3(0.03f, 0.03f, 0.1f)), 0,
        btTransform(btQuaternion::getIdentity(), btVector3(0.25f, 0, 0.1f)));
    auto slab = std::make_unique<btCompoundShape>(child_tree);
    for (int i = 0; i < 5; ++i) {
      for (int j = 0; j < 4; ++j) {
        for (int k = 0; k < 3; ++k) {
          auto cube = std::make_unique<btConvexHullShape>();
          for (int c = 0; c < 8; ++c) cube->addPoint(btVector3(c & 1 ? 0.01f : -0.01f, c & 2 ? 0.01f : -0.01f, c & 4 ? 0.01f : -0.01f));
          cube->setMargin(0.0005f);
          cube->recalcLocalAabb();
          slab->addChildShape(btTransform(btQuaternion::getIdentity(), btVector3(0.02f * i, 0.02f * j, 0.02f * k)), cube.get());
          shapes_.push_back(std::move(cube));
        }
      }
    }
    slab_ = Add(std::move(slab), 0.3f, btTransform(btQuaternion(btVector3(1, 1, 0).normalized(), 0.6f), btVector3(0, 0, 0.15f)));
    slab_->setLinearVelocity(btVector3(2.0f, 0.1f, 0));
    slab_->setAngularVelocity(btVector3(0, 3, 1));
    slab_->setActivationState(DISABLE_DEACTIVATION);
  }

  ~World() {
    for (int i = world_.getNumCollisionObjects() - 1; i >= 0; --i) {
      btCollisionObject* o = world_.getCollisionObjectArray()[i];
      world_.removeCollisionObject(o);
      delete btRigidBody::upcast(o)->getMotionState();
      delete o;
    }
  }

  void Step() { world_.stepSimulation(0.001f, 0, 0.001f); }
  const btTransform& slab_pose() const { return slab_->getWorldTransform(); }
  int contact_points() const {
    int n = 0;
    for (int i = 0; i < dispatcher_.getNumManifolds(); ++i) n += dispatcher_.getManifoldByIndexInternal(i)->getNumContacts();
    return n;
  }
  bool touches_cylinder() const {
    for (int i = 0; i < dispatcher_.getNumManifolds(); ++i) {
      const btPersistentManifold* m = dispatcher_.getManifoldByIndexInternal(i);
      if (m->getNumContacts() > 0 && (m->getBody0() == cylinder_ || m->getBody1() == cylinder_)) return true;
    }
    return false;
  }
  // How many of the slab's pairs Bullet's own compound algorithm handles.
  int bullet_compound_pairs() {
    int n = 0;
    btBroadphasePairArray& pairs = broadphase_.getOverlappingPairCache()->getOverlappingPairArray();
    for (int i = 0; i < pairs.size(); ++i) n += dynamic_cast<btCompoundCollisionAlgorithm*>(pairs[i].m_algorithm) != nullptr;
    return n;
  }

 private:
  btRigidBody* Add(std::unique_ptr<btCollisionShape> shape, btScalar mass, const btTransform& X_WB) {
    btVector3 inertia(0, 0, 0);
    if (mass > 0) shape->calculateLocalInertia(mass, inertia);
    auto* body = new btRigidBody(btRigidBody::btRigidBodyConstructionInfo(mass, new btDefaultMotionState(X_WB), shape.get(), inertia));
    world_.addRigidBody(body);
    shapes_.push_back(std::move(shape));
    return body;
  }

  btDefaultCollisionConfiguration configuration_{[] {
    btDefaultCollisionConstructionInfo info;
    info.m_customCollisionAlgorithmMaxElementSize = CompoundCollisionCreateFunc::AlgorithmSize();
    return info;
  }()};
  CompoundCollisionCreateFunc compound_{false}, swapped_compound_{true};
  btCollisionDispatcher dispatcher_{&configuration_};
  btDbvtBroadphase broadphase_;
  btSequentialImpulseConstraintSolver solver_;
  btDiscreteDynamicsWorld world_{&dispatcher_, &broadphase_, &solver_, &configuration_};
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  btRigidBody* slab_ = nullptr;
  btRigidBody* cylinder_ = nullptr;
};

bool SameBits(const btTransform& a, const btTransform& b) {
  const btQuaternion qa = a.getRotation(), qb = b.getRotation();
  return std::memcmp(&a.getOrigin(), &b.getOrigin(), 3 * sizeof(btScalar)) == 0 && std::memcmp(&qa, &qb, 4 * sizeof(btScalar)) == 0;
}

void ExpectTheSameTrajectory(bool child_tree) {
  World bullet(false, child_tree), ours(true, child_tree);
  int steps_in_contact = 0, steps_on_cylinder = 0;
  for (int step = 0; step < 1500; ++step) {
    bullet.Step();
    ours.Step();
    ASSERT_TRUE(SameBits(bullet.slab_pose(), ours.slab_pose())) << "step " << step;
    ASSERT_EQ(bullet.contact_points(), ours.contact_points()) << "step " << step;
    steps_in_contact += ours.contact_points() > 0;
    steps_on_cylinder += ours.touches_cylinder();
  }
  EXPECT_GT(steps_in_contact, 1000);  // it lands, tumbles and slides into the cylinder
  EXPECT_GT(steps_on_cylinder, 0);
  EXPECT_GT(bullet.bullet_compound_pairs(), 0);
  EXPECT_EQ(ours.bullet_compound_pairs(), 0);
}

TEST(CompoundCollision, GivesBulletsContactsWithATreeOfChildBoxes) { ExpectTheSameTrajectory(true); }

TEST(CompoundCollision, GivesBulletsContactsWithoutATree) { ExpectTheSameTrajectory(false); }

}  // namespace
}  // namespace ihm::sim
