#include "sim/bullet/compound_collision.h"

#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <cstring>
#include <memory>
#include <vector>

#include <BulletCollision/CollisionDispatch/btCompoundCollisionAlgorithm.h>
#include <gtest/gtest.h>

#include "sim/bullet/box_compound_collision.h"
#include "sim/bullet/box_hull_collision.h"

namespace ihm::sim {
namespace {

// A rigid body of the shape, which the world's shapes keep.
btRigidBody* AddBody(btDiscreteDynamicsWorld& world,
                     std::vector<std::unique_ptr<btCollisionShape>>& shapes,
                     std::unique_ptr<btCollisionShape> shape, btScalar mass,
                     const btTransform& X_WB) {
  btVector3 inertia(0, 0, 0);
  if (mass > 0) shape->calculateLocalInertia(mass, inertia);
  auto* body = new btRigidBody(btRigidBody::btRigidBodyConstructionInfo(
      mass, new btDefaultMotionState(X_WB), shape.get(), inertia));
  world.addRigidBody(body);
  shapes.push_back(std::move(shape));
  return body;
}

// Takes every body out of the world and deletes it.
void RemoveBodies(btDiscreteDynamicsWorld& world) {
  for (int i = world.getNumCollisionObjects() - 1; i >= 0; --i) {
    btCollisionObject* o = world.getCollisionObjectArray()[i];
    world.removeCollisionObject(o);
    delete btRigidBody::upcast(o)->getMotionState();
    delete o;
  }
}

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
    Add(std::make_unique<btBoxShape>(btVector3(1, 1, 0.05f)), 0,
        btTransform(btQuaternion::getIdentity(), btVector3(0, 0, -0.05f)));
    cylinder_ = Add(std::make_unique<btCylinderShapeZ>(btVector3(0.03f, 0.03f, 0.1f)), 0,
                    btTransform(btQuaternion::getIdentity(), btVector3(0.25f, 0, 0.1f)));
    auto slab = std::make_unique<btCompoundShape>(child_tree);
    for (int i = 0; i < 5; ++i) {
      for (int j = 0; j < 4; ++j) {
        for (int k = 0; k < 3; ++k) {
          auto cube = std::make_unique<btConvexHullShape>();
          for (int c = 0; c < 8; ++c)
            cube->addPoint(
                btVector3(c & 1 ? 0.01f : -0.01f, c & 2 ? 0.01f : -0.01f, c & 4 ? 0.01f : -0.01f));
          cube->setMargin(0.0005f);
          cube->recalcLocalAabb();
          slab->addChildShape(
              btTransform(btQuaternion::getIdentity(), btVector3(0.02f * i, 0.02f * j, 0.02f * k)),
              cube.get());
          shapes_.push_back(std::move(cube));
        }
      }
    }
    slab_ = Add(
        std::move(slab), 0.3f,
        btTransform(btQuaternion(btVector3(1, 1, 0).normalized(), 0.6f), btVector3(0, 0, 0.15f)));
    slab_->setLinearVelocity(btVector3(2.0f, 0.1f, 0));
    slab_->setAngularVelocity(btVector3(0, 3, 1));
    slab_->setActivationState(DISABLE_DEACTIVATION);
  }

  ~World() { RemoveBodies(world_); }

  void Step() { world_.stepSimulation(0.001f, 0, 0.001f); }
  const btTransform& slab_pose() const { return slab_->getWorldTransform(); }
  int contact_points() const {
    int n = 0;
    for (int i = 0; i < dispatcher_.getNumManifolds(); ++i)
      n += dispatcher_.getManifoldByIndexInternal(i)->getNumContacts();
    return n;
  }
  bool touches_cylinder() const {
    for (int i = 0; i < dispatcher_.getNumManifolds(); ++i) {
      const btPersistentManifold* m = dispatcher_.getManifoldByIndexInternal(i);
      if (m->getNumContacts() > 0 && (m->getBody0() == cylinder_ || m->getBody1() == cylinder_))
        return true;
    }
    return false;
  }
  // How many of the slab's pairs Bullet's own compound algorithm handles.
  int bullet_compound_pairs() {
    int n = 0;
    btBroadphasePairArray& pairs = broadphase_.getOverlappingPairCache()->getOverlappingPairArray();
    for (int i = 0; i < pairs.size(); ++i)
      n += dynamic_cast<btCompoundCollisionAlgorithm*>(pairs[i].m_algorithm) != nullptr;
    return n;
  }

 private:
  btRigidBody* Add(std::unique_ptr<btCollisionShape> shape, btScalar mass,
                   const btTransform& X_WB) {
    return AddBody(world_, shapes_, std::move(shape), mass, X_WB);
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
  return std::memcmp(&a.getOrigin(), &b.getOrigin(), 3 * sizeof(btScalar)) == 0 &&
         std::memcmp(&qa, &qb, 4 * sizeof(btScalar)) == 0;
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

TEST(CompoundCollision, GivesBulletsContactsWithATreeOfChildBoxes) {
  ExpectTheSameTrajectory(true);
}

TEST(CompoundCollision, GivesBulletsContactsWithoutATree) { ExpectTheSameTrajectory(false); }

// The world's own collision set-up: box-hull pairs (box_hull_collision.h) whose points reach one
// manifold per body pair, committed after collision detection, and the compound algorithm, with
// or without the box-compound algorithm for a compound of hulls against a box. In the tumble, a
// slab of 60 hull cubes is thrown onto a floor where a compound with a box piece (which the
// box-compound algorithm leaves to the compound algorithm) lies still. In the pinch, with no
// gravity, two pads turned askew hold a plate of 48 thin slices across its faces, every third
// reaching them and the others 0.3 or 0.6 mm short, as a gripper's pads hold the Lego brick's side.
enum class Scene { kTumble, kPinch };

class BodyPairWorld {
 public:
  BodyPairWorld(Scene scene, bool box_compound) {
    dispatcher_.registerCollisionCreateFunc(BOX_SHAPE_PROXYTYPE, CONVEX_HULL_SHAPE_PROXYTYPE,
                                            &box_hull_);
    dispatcher_.registerCollisionCreateFunc(CONVEX_HULL_SHAPE_PROXYTYPE, BOX_SHAPE_PROXYTYPE,
                                            &box_hull_);
    for (int type = 0; type < MAX_BROADPHASE_COLLISION_TYPES; ++type) {
      if (type == COMPOUND_SHAPE_PROXYTYPE) continue;
      dispatcher_.registerCollisionCreateFunc(COMPOUND_SHAPE_PROXYTYPE, type, &compound_);
      dispatcher_.registerCollisionCreateFunc(type, COMPOUND_SHAPE_PROXYTYPE, &swapped_compound_);
    }
    if (box_compound) {
      dispatcher_.registerCollisionCreateFunc(COMPOUND_SHAPE_PROXYTYPE, BOX_SHAPE_PROXYTYPE,
                                              &box_compound_);
      dispatcher_.registerCollisionCreateFunc(BOX_SHAPE_PROXYTYPE, COMPOUND_SHAPE_PROXYTYPE,
                                              &swapped_box_compound_);
    }
    if (scene == Scene::kTumble) {
      Tumble();
    } else {
      Pinch();
    }
    for (int i = 0; i < world_.getNumCollisionObjects(); ++i)
      world_.getCollisionObjectArray()[i]->setActivationState(DISABLE_DEACTIVATION);
  }

  ~BodyPairWorld() {
    RemoveBodies(world_);
    box_hull_.body_pairs().Release(dispatcher_);
  }

  // The pads, if any, are each pushed towards the plate with 5 N.
  void Step() {
    if (pad_[0] != nullptr) {
      pad_[0]->applyCentralForce(closing_W_ * 5.0f);
      pad_[1]->applyCentralForce(closing_W_ * -5.0f);
    }
    world_.stepSimulation(0.001f, 0, 0.001f);
  }
  // The scene's moving bodies: the slab and the compound with a box piece, or the pads and the
  // plate.
  const std::vector<const btRigidBody*>& bodies() const { return bodies_; }
  int contact_points() const {
    int n = 0;
    for (int i = 0; i < dispatcher_.getNumManifolds(); ++i)
      n += dispatcher_.getManifoldByIndexInternal(i)->getNumContacts();
    return n;
  }
  bool touches(const btRigidBody* body) const {
    for (int i = 0; i < dispatcher_.getNumManifolds(); ++i) {
      const btPersistentManifold* m = dispatcher_.getManifoldByIndexInternal(i);
      if (m->getNumContacts() > 0 && (m->getBody0() == body || m->getBody1() == body)) return true;
    }
    return false;
  }
  long long pair_tests() const { return box_hull_.pair_tests; }

 private:
  void Tumble() {
    world_.setGravity(btVector3(0, 0, -9.81f));
    Add(Box(btVector3(1, 1, 0.05f)), 0,
        btTransform(btQuaternion::getIdentity(), btVector3(0, 0, -0.05f)));
    auto slab_shape = std::make_unique<btCompoundShape>();
    for (int i = 0; i < 5; ++i) {
      for (int j = 0; j < 4; ++j) {
        for (int k = 0; k < 3; ++k)
          slab_shape->addChildShape(Offset(0.02f * i, 0.02f * j, 0.02f * k),
                                    Piece(btVector3(0.01f, 0.01f, 0.01f)));
      }
    }
    btRigidBody* slab = Add(
        std::move(slab_shape), 0.3f,
        btTransform(btQuaternion(btVector3(1, 1, 0).normalized(), 0.6f), btVector3(0, 0, 0.15f)));
    slab->setLinearVelocity(btVector3(0.5f, 0.1f, 0));
    slab->setAngularVelocity(btVector3(0, 3, 1));
    auto mixed_shape = std::make_unique<btCompoundShape>();
    mixed_shape->addChildShape(btTransform::getIdentity(), Piece(btVector3(0.01f, 0.01f, 0.01f)));
    auto box_piece = Box(btVector3(0.01f, 0.01f, 0.01f));
    mixed_shape->addChildShape(Offset(0.02f, 0, 0), box_piece.get());
    shapes_.push_back(std::move(box_piece));
    btRigidBody* mixed = Add(std::move(mixed_shape), 0.05f,
                             btTransform(btQuaternion::getIdentity(), btVector3(-0.3f, 0, 0.012f)));
    bodies_ = {slab, mixed};
  }

  void Pinch() {
    world_.setGravity(btVector3(0, 0, 0));
    const btQuaternion askew(btVector3(0.3f, 0.5f, 1).normalized(), 0.7f);
    const btVector3 plate_W(0, 0, 0.5f);
    closing_W_ = quatRotate(askew, btVector3(1, 0, 0));
    // The slices stand turned in the plate's frame, so the pads' box in it is wide, as in the
    // world.
    const btTransform tilt(btQuaternion(btVector3(0, 0, 1), 0.4f), btVector3(0, 0, 0));
    auto plate_shape = std::make_unique<btCompoundShape>();
    for (int j = 0; j < 24; ++j) {
      for (int k = 0; k < 2; ++k) {
        plate_shape->addChildShape(tilt * Offset(0, 0.001f * (j - 11.5f), 0.02f * (k - 0.5f)),
                                   Piece(btVector3(0.006f - 0.0003f * (j % 3), 0.0005f, 0.01f)));
      }
    }
    btRigidBody* plate =
        Add(std::move(plate_shape), 0.05f, btTransform(askew, plate_W) * tilt.inverse());
    plate->setLinearVelocity(btVector3(0, 0.01f, 0.01f));
    for (int side = 0; side < 2; ++side) {
      const btScalar sign = side == 0 ? -1 : 1;
      pad_[side] = Add(Box(btVector3(0.003f, 0.015f, 0.015f)), 0.05f,
                       btTransform(askew, plate_W + closing_W_ * (sign * 0.0096f)));
      pad_[side]->setAngularFactor(btVector3(0, 0, 0));
    }
    bodies_ = {pad_[0], pad_[1], plate};
  }

  static btTransform Offset(btScalar x, btScalar y, btScalar z) {
    return btTransform(btQuaternion::getIdentity(), btVector3(x, y, z));
  }

  std::unique_ptr<btBoxShape> Box(const btVector3& half_extents) {
    auto box = std::make_unique<btBoxShape>(half_extents);
    box->setMargin(0.0005f);
    box->initializePolyhedralFeatures();
    return box;
  }

  // A box as a hull of its eight corners, with polyhedral features; the shape stays with the world.
  btConvexHullShape* Piece(const btVector3& half) {
    auto piece = std::make_unique<btConvexHullShape>();
    for (int c = 0; c < 8; ++c)
      piece->addPoint(btVector3(c & 1 ? half.x() : -half.x(), c & 2 ? half.y() : -half.y(),
                                c & 4 ? half.z() : -half.z()));
    piece->setMargin(0.0001f);
    piece->recalcLocalAabb();
    piece->initializePolyhedralFeatures();
    btConvexHullShape* raw = piece.get();
    shapes_.push_back(std::move(piece));
    return raw;
  }

  btRigidBody* Add(std::unique_ptr<btCollisionShape> shape, btScalar mass,
                   const btTransform& X_WB) {
    return AddBody(world_, shapes_, std::move(shape), mass, X_WB);
  }

  btDefaultCollisionConfiguration configuration_{[] {
    btDefaultCollisionConstructionInfo info = BoxHullCollisionCreateFunc::ConstructionInfo();
    info.m_customCollisionAlgorithmMaxElementSize =
        std::max({info.m_customCollisionAlgorithmMaxElementSize,
                  CompoundCollisionCreateFunc::AlgorithmSize(),
                  BoxCompoundCollisionCreateFunc::AlgorithmSize()});
    return info;
  }()};
  BoxHullCollisionCreateFunc box_hull_;
  CompoundCollisionCreateFunc compound_{false}, swapped_compound_{true};
  BoxCompoundCollisionCreateFunc box_compound_{&box_hull_, &compound_, false},
      swapped_box_compound_{&box_hull_, &swapped_compound_, true};
  btCollisionDispatcher dispatcher_{&configuration_};
  btDbvtBroadphase broadphase_;
  btSequentialImpulseConstraintSolver solver_;
  BodyPairDynamicsWorld world_{&dispatcher_, &broadphase_, &solver_, &configuration_,
                               &box_hull_.body_pairs()};
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<const btRigidBody*> bodies_;
  btRigidBody* pad_[2] = {nullptr, nullptr};
  btVector3 closing_W_{1, 0, 0};  // pad 0 closes along it, pad 1 against it
};

// Steps the scene in two worlds, one with each algorithm: every pose the same bits and the same
// number of contact points, each step. Counts the steps each body touches something, and the
// box-hull tests each world ran in the second second.
struct SameSteps {
  std::vector<int> steps_touching;
  long long tests_compound = 0, tests_box_compound = 0;
};

SameSteps ExpectTheSameSteps(Scene scene) {
  BodyPairWorld compound(scene, false), box_compound(scene, true);
  SameSteps out;
  out.steps_touching.assign(box_compound.bodies().size(), 0);
  for (int step = 0; step < 2000; ++step) {
    if (step == 1000)
      out.tests_compound = -compound.pair_tests(),
      out.tests_box_compound = -box_compound.pair_tests();
    compound.Step();
    box_compound.Step();
    for (std::size_t b = 0; b < compound.bodies().size(); ++b) {
      EXPECT_TRUE(SameBits(compound.bodies()[b]->getWorldTransform(),
                           box_compound.bodies()[b]->getWorldTransform()))
          << "step " << step << ", body " << b;
      out.steps_touching[b] += box_compound.touches(box_compound.bodies()[b]);
    }
    EXPECT_EQ(compound.contact_points(), box_compound.contact_points()) << "step " << step;
    if (::testing::Test::HasFailure()) break;
  }
  out.tests_compound += compound.pair_tests(), out.tests_box_compound += box_compound.pair_tests();
  return out;
}

TEST(BoxCompoundCollision, GivesTheCompoundAlgorithmsContactsToATumblingCompound) {
  const SameSteps steps = ExpectTheSameSteps(Scene::kTumble);
  EXPECT_GT(steps.steps_touching[0], 1500);  // the slab lands, tumbles and comes to rest
  EXPECT_GT(steps.steps_touching[1], 1950);  // the compound with a box piece settles on the floor
}

TEST(BoxCompoundCollision, TestsOnlyThePiecesAPinchMayReach) {
  const SameSteps steps = ExpectTheSameSteps(Scene::kPinch);
  EXPECT_GT(steps.steps_touching[0], 1900);  // the pads close on the plate at once and hold it
  EXPECT_GT(steps.steps_touching[1], 1900);
  // The compound algorithm tests every slice whose box overlaps a pad's, this one the 16 a pad
  // that touch it and those that may have come to: fewer than half as many.
  EXPECT_LT(steps.tests_box_compound, steps.tests_compound / 2)
      << steps.tests_box_compound << " of " << steps.tests_compound;
}

}  // namespace
}  // namespace ihm::sim
