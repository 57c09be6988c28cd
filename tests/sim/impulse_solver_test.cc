#include "sim/bullet/impulse_solver.h"

#include <btBulletDynamicsCommon.h>

#include <cstring>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

namespace ihm::sim {
namespace {

// Boxes tumbling onto a floor and onto each other, with friction, spinning and rolling friction
// (the object's contacts in the world have friction and spinning rows), a heavy block spinning on
// the floor, and a box on a slider that runs into its limits, in a Bullet world with Bullet's
// solver or with ours.
class World {
 public:
  explicit World(bool ours) {
    solver_ = ours ? std::make_unique<ImpulseSolver>()
                   : std::make_unique<btSequentialImpulseConstraintSolver>();
    world_ = std::make_unique<btDiscreteDynamicsWorld>(&dispatcher_, &broadphase_, solver_.get(),
                                                       &configuration_);
    world_->setGravity(btVector3(0, 0, -9.81f));
    world_->getSolverInfo().m_numIterations = 30;
    world_->getSolverInfo().m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS;
    btRigidBody* floor = Add(btVector3(1, 1, 0.05f), 0, btVector3(0, 0, -0.05f));
    floor->setSpinningFriction(1);  // contacts combine the two bodies' by their product
    floor->setRollingFriction(1);
    for (int i = 0; i < 6; ++i) {
      btRigidBody* box = Add(btVector3(0.02f, 0.03f, 0.01f), 0.1f,
                             btVector3(0.01f * i, 0.005f * i, 0.03f + 0.025f * i));
      box->setAngularVelocity(btVector3(1.0f * i, 2, -1));
      box->setSpinningFriction(0.001f);
      box->setRollingFriction(i % 2 == 0 ? 0.001f : 0.0f);
      box->setActivationState(DISABLE_DEACTIVATION);
      boxes_.push_back(box);
    }
    // A heavy block, spun on the floor: its spinning and rolling rows reach their cap, the friction
    // coefficient itself (an impulse above 1 N s a step).
    btRigidBody* block = Add(btVector3(0.1f, 0.1f, 0.05f), 2000.0f, btVector3(-0.5f, 0, 0.06f));
    block->setAngularVelocity(btVector3(0.5f, 0, 3));
    block->setSpinningFriction(0.01f);
    block->setRollingFriction(0.01f);
    block->setActivationState(DISABLE_DEACTIVATION);
    boxes_.push_back(block);
    btRigidBody* base = Add(btVector3(0.05f, 0.05f, 0.05f), 1.0f, btVector3(0.5f, 0, 0.05f));
    btRigidBody* carriage = Add(btVector3(0.02f, 0.02f, 0.02f), 0.2f, btVector3(0.5f, 0, 0.2f));
    carriage->setLinearVelocity(btVector3(0.5f, 0, 0.3f));
    carriage->setActivationState(DISABLE_DEACTIVATION);
    auto* slider = new btSliderConstraint(
        *base, *carriage, btTransform(btQuaternion::getIdentity(), btVector3(0, 0, 0.15f)),
        btTransform::getIdentity(), true);
    slider->setLowerLinLimit(-0.02f);
    slider->setUpperLinLimit(0.03f);
    slider->setLowerAngLimit(0);
    slider->setUpperAngLimit(0);
    world_->addConstraint(slider, true);
    slider_ = slider;
    boxes_.push_back(base);
    boxes_.push_back(carriage);
  }

  ~World() {
    world_->removeConstraint(slider_);
    delete slider_;
    for (int i = world_->getNumCollisionObjects() - 1; i >= 0; --i) {
      btCollisionObject* o = world_->getCollisionObjectArray()[i];
      world_->removeCollisionObject(o);
      delete btRigidBody::upcast(o)->getMotionState();
      delete o;
    }
  }

  void Step() { world_->stepSimulation(0.001f, 0, 0.001f); }
  const std::vector<btRigidBody*>& bodies() const { return boxes_; }
  int contact_points() const {
    int n = 0;
    for (int i = 0; i < dispatcher_.getNumManifolds(); ++i)
      n += dispatcher_.getManifoldByIndexInternal(i)->getNumContacts();
    return n;
  }
  bool slider_at_limit() const { return slider_->getSolveLinLimit(); }

 private:
  btRigidBody* Add(const btVector3& half, btScalar mass, const btVector3& p_W) {
    auto shape = std::make_unique<btBoxShape>(half);
    btVector3 inertia(0, 0, 0);
    if (mass > 0) shape->calculateLocalInertia(mass, inertia);
    auto* body = new btRigidBody(btRigidBody::btRigidBodyConstructionInfo(
        mass,
        new btDefaultMotionState(
            btTransform(btQuaternion(btVector3(1, 2, 3).normalized(), 0.3f * mass), p_W)),
        shape.get(), inertia));
    body->setFriction(0.6f);
    world_->addRigidBody(body);
    shapes_.push_back(std::move(shape));
    return body;
  }

  btDefaultCollisionConfiguration configuration_;
  btCollisionDispatcher dispatcher_{&configuration_};
  btDbvtBroadphase broadphase_;
  std::unique_ptr<btSequentialImpulseConstraintSolver> solver_;
  std::unique_ptr<btDiscreteDynamicsWorld> world_;
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<btRigidBody*> boxes_;
  btSliderConstraint* slider_ = nullptr;
};

bool SameBits(const btRigidBody& a, const btRigidBody& b) {
  const btTransform &X_a = a.getWorldTransform(), &X_b = b.getWorldTransform();
  return std::memcmp(&X_a.getBasis(), &X_b.getBasis(), sizeof(btMatrix3x3)) == 0 &&
         std::memcmp(&X_a.getOrigin(), &X_b.getOrigin(), 3 * sizeof(btScalar)) == 0 &&
         std::memcmp(&a.getLinearVelocity(), &b.getLinearVelocity(), 3 * sizeof(btScalar)) == 0 &&
         std::memcmp(&a.getAngularVelocity(), &b.getAngularVelocity(), 3 * sizeof(btScalar)) == 0;
}

TEST(ImpulseSolver, StepsAsBulletsSolverDoes) {
  World bullet(false), ours(true);
  int steps_in_contact = 0, steps_at_limit = 0;
  for (int step = 0; step < 1500; ++step) {
    bullet.Step();
    ours.Step();
    for (std::size_t b = 0; b < bullet.bodies().size(); ++b) {
      ASSERT_TRUE(SameBits(*bullet.bodies()[b], *ours.bodies()[b]))
          << "step " << step << ", body " << b;
    }
    steps_in_contact += ours.contact_points() > 4;
    steps_at_limit += ours.slider_at_limit();
  }
  EXPECT_GT(steps_in_contact, 1000);  // the boxes land on the floor and on each other
  EXPECT_GT(steps_at_limit, 0);       // the carriage runs into a limit of its slider
}

}  // namespace
}  // namespace ihm::sim
