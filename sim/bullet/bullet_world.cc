#include "sim/bullet/bullet_world.h"

#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <list>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include "core/check.h"
#include "fixtures/fixture_shape.h"
#include "sim/bullet/box_compound_collision.h"
#include "sim/bullet/box_hull_collision.h"
#include "sim/bullet/compound_collision.h"
#include "sim/bullet/impulse_solver.h"
#include "sim/hand_limiter.h"
#include "sim/rest_judge.h"

namespace ihm::sim {
namespace {

// Torsional friction acts only with a non-zero rolling friction (Bullet quirk). The object's
// contacts then drop their two rolling rows (zero anisotropic rolling friction): limits of 1e-6 m
// times the normal force resist nothing, but were a quarter of the solver's rows.
constexpr btScalar kRollingFriction = btScalar(1e-6);
// Finger coupling (see ApplyFingerForces): N/m and N·s/m on the pads' mean position, and the force
// that opens a released grip.
constexpr double kCentringStiffness = 5000.0;
constexpr double kCentringDamping = 15.0;
constexpr double kOpeningForce_n = 5.0;
// At rest (PhysicsSettings::sleep_at_rest_s, sim/rest_judge.h): how far a body's mean pose may
// move in a rest window and still count as resting; its jitter may reach three times as far. In a
// firm grasp the contact solver's jitter moves a body by up to 60 µm and 0.0003 rad, and a palm on
// a wrist holding the potted meat can rocks by 0.0005 rad.
constexpr double kRestDrift_m = 3e-5;
constexpr double kRestDrift_rad = 2e-4;
constexpr double kWristWobble_rad = 1e-3;

btVector3 ToBt(const Eigen::Vector3d& v) {
  return btVector3(btScalar(v.x()), btScalar(v.y()), btScalar(v.z()));
}
Eigen::Vector3d FromBt(const btVector3& v) { return {v.x(), v.y(), v.z()}; }

btTransform ToBt(const Pose& X) {
  const auto q = X.quat_wxyz();
  return btTransform(btQuaternion(btScalar(q[1]), btScalar(q[2]), btScalar(q[3]), btScalar(q[0])),
                     ToBt(X.translation()));
}

Pose FromBt(const btTransform& X) {
  const btQuaternion q = X.getRotation();
  return Pose::FromPositionQuatWxyz(FromBt(X.getOrigin()), {q.w(), q.x(), q.y(), q.z()});
}

// The wrist's rotation error: the rotation vector taking `from` to `to` (rad, world frame).
btVector3 RotationVector(const btQuaternion& to, const btQuaternion& from) {
  btQuaternion dq = to * from.inverse();
  if (dq.w() < 0) dq = -dq;  // the short way round
  const btScalar angle = dq.getAngle();
  if (angle < btScalar(1e-9)) return btVector3(0, 0, 0);
  return dq.getAxis() * angle;
}

btVector3 ClampNorm(const btVector3& v, double limit) {
  const btScalar n = v.length();
  return n > btScalar(limit) ? v * btScalar(limit / n) : v;
}

double KineticEnergy(const btRigidBody& body) {
  const btVector3 w = body.getAngularVelocity();
  const btMatrix3x3 inverse_inertia = body.getInvInertiaTensorWorld();
  const btVector3 Iw =
      inverse_inertia.determinant() > 0 ? inverse_inertia.inverse() * w : btVector3(0, 0, 0);
  return 0.5 * (1.0 / body.getInvMass()) * body.getLinearVelocity().length2() + 0.5 * w.dot(Iw);
}

// The dispatcher's pool holds algorithms of Bullet's sizes; the world's own are larger.
btDefaultCollisionConstructionInfo CollisionConstructionInfo() {
  btDefaultCollisionConstructionInfo info = BoxHullCollisionCreateFunc::ConstructionInfo();
  info.m_customCollisionAlgorithmMaxElementSize = std::max(
      {info.m_customCollisionAlgorithmMaxElementSize, CompoundCollisionCreateFunc::AlgorithmSize(),
       BoxCompoundCollisionCreateFunc::AlgorithmSize()});
  return info;
}

// The object's collision shapes: its hull pieces, and a compound of them about the centre of mass
// on the principal axes.
struct ObjectShapes {
  std::vector<std::unique_ptr<btConvexHullShape>> pieces;
  std::vector<PolyhedronFeatures>
      features;  // of each piece that has a polyhedron, lent by the piece's user pointer
  std::unique_ptr<btCompoundShape> compound;
  btTransform X_OB;   // the body frame in the task frame O
  btVector3 inertia;  // principal moments, kg m^2
};

std::shared_ptr<ObjectShapes> BuildObjectShapes(const ObjectBodySpec& o, btScalar margin) {
  IHM_DEMAND(!o.hulls_O.empty());
  auto shapes = std::make_shared<ObjectShapes>();
  btCompoundShape pieces_O;
  std::vector<btScalar> masses;
  double total_volume = 0.0;
  for (const auto& hull : o.hulls_O) total_volume += std::max(EnclosedVolume(hull), 1e-12);
  for (const auto& hull : o.hulls_O) {
    auto convex = std::make_unique<btConvexHullShape>();
    for (const auto& v : hull.vertices) convex->addPoint(ToBt(v), false);
    convex->setMargin(margin);
    convex->recalcLocalAabb();  // after the margin, which it takes in (Bullet's default is 4 cm)
    convex->initializePolyhedralFeatures();  // for SAT contact features
    pieces_O.addChildShape(btTransform::getIdentity(), convex.get());
    masses.push_back(btScalar(o.mass_kg * std::max(EnclosedVolume(hull), 1e-12) / total_volume));
    shapes->pieces.push_back(std::move(convex));
  }
  // The body frame sits at the centre of mass on the principal axes.
  if (o.com_O && o.inertia_O) {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(*o.inertia_O);
    Eigen::Matrix3d R_OB = eigen.eigenvectors();
    if (R_OB.determinant() < 0) R_OB.col(2) = -R_OB.col(2);
    shapes->X_OB = ToBt(Pose(*o.com_O, Eigen::Quaterniond(R_OB)));
    shapes->inertia = ToBt(Eigen::Vector3d(eigen.eigenvalues()));
  } else {
    pieces_O.calculatePrincipalAxisTransform(masses.data(), shapes->X_OB, shapes->inertia);
  }
  shapes->features.reserve(shapes->pieces.size());  // no reallocation: the pieces point into it
  for (const auto& piece : shapes->pieces) {
    const btConvexPolyhedron* polyhedron = piece->getConvexPolyhedron();
    if (polyhedron == nullptr)
      continue;  // Bullet built no polyhedron (a degenerate piece): its own algorithm collides it
    shapes->features.push_back(FeaturesOf(*polyhedron));
    piece->setUserPointer(&shapes->features.back());
  }
  shapes->compound = std::make_unique<btCompoundShape>();
  for (int i = 0; i < pieces_O.getNumChildShapes(); ++i) {
    shapes->compound->addChildShape(shapes->X_OB.inverse() * pieces_O.getChildTransform(i),
                                    pieces_O.getChildShape(i));
  }
  shapes->compound->setMargin(margin);
  return shapes;
}

template <class T>
bool SameBits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

template <class T>
bool SameBits(const std::optional<T>& a, const std::optional<T>& b) {
  return a.has_value() == b.has_value() &&
         (!a || std::memcmp(a->data(), b->data(),
                            sizeof(typename T::Scalar) * T::SizeAtCompileTime) == 0);
}

// Object shapes built for earlier worlds, by what they were built from (bit for bit), most
// recently used first. Bullet only reads a shape while it collides, so worlds stepped one at a
// time can share them.
class ObjectShapeStore {
 public:
  std::shared_ptr<ObjectShapes> Get(const ObjectBodySpec& o, btScalar margin) {
    for (auto it = entries_.begin(); it != entries_.end(); ++it) {
      if (!it->BuiltFrom(o, margin)) continue;
      entries_.splice(entries_.begin(), entries_, it);
      return entries_.front().shapes;
    }
    entries_.push_front(
        {o.hulls_O, o.mass_kg, o.com_O, o.inertia_O, margin, BuildObjectShapes(o, margin)});
    if (entries_.size() > kCapacity) entries_.pop_back();
    return entries_.front().shapes;
  }

 private:
  static constexpr std::size_t kCapacity =
      16;  // objects: a sweep of the paper's twelve keeps them all
  struct Entry {
    std::vector<TriangleMesh> hulls_O;
    double mass_kg;
    std::optional<Eigen::Vector3d> com_O;
    std::optional<Eigen::Matrix3d> inertia_O;
    btScalar margin;
    std::shared_ptr<ObjectShapes> shapes;

    bool BuiltFrom(const ObjectBodySpec& o, btScalar margin_m) const {
      if (hulls_O.size() != o.hulls_O.size() || mass_kg != o.mass_kg || margin != margin_m ||
          !SameBits(com_O, o.com_O) || !SameBits(inertia_O, o.inertia_O)) {
        return false;
      }
      for (std::size_t i = 0; i < hulls_O.size(); ++i) {
        if (!SameBits(hulls_O[i].vertices, o.hulls_O[i].vertices) ||
            !SameBits(hulls_O[i].faces, o.hulls_O[i].faces))
          return false;
      }
      return true;
    }
  };
  std::list<Entry> entries_;
};

struct Hand {
  fixtures::GripperModel model;
  fixtures::ArmModel arm;
  btRigidBody* palm = nullptr;
  btRigidBody* finger[2] = {nullptr, nullptr};
  btSliderConstraint* slider[2] = {nullptr, nullptr};
  HandCommand command;
  std::optional<HandLimiter> limiter;          // what of the command the hardware carries out
  bool travel_limited = false;                 // the sliders' limits were moved off the full stroke
  std::optional<btTransform> previous_target;  // the palm's target one step ago, for its velocity
  Wrench wrench;
  std::string name;  // "hand0"
};

class BulletWorld final : public World {
 public:
  // With a store, the object's shapes come from it (and go into it when new).
  BulletWorld(const WorldSpec& spec, ObjectShapeStore* shape_store)
      : spec_(spec), shape_store_(shape_store) {
    dispatcher_ = std::make_unique<btCollisionDispatcher>(&configuration_);
    dispatcher_->registerCollisionCreateFunc(BOX_SHAPE_PROXYTYPE, CONVEX_HULL_SHAPE_PROXYTYPE,
                                             &box_hull_collision_);
    dispatcher_->registerCollisionCreateFunc(CONVEX_HULL_SHAPE_PROXYTYPE, BOX_SHAPE_PROXYTYPE,
                                             &box_hull_collision_);
    for (int type = 0; type < MAX_BROADPHASE_COLLISION_TYPES; ++type) {
      if (type == COMPOUND_SHAPE_PROXYTYPE) continue;
      dispatcher_->registerCollisionCreateFunc(COMPOUND_SHAPE_PROXYTYPE, type,
                                               &compound_collision_);
      dispatcher_->registerCollisionCreateFunc(type, COMPOUND_SHAPE_PROXYTYPE,
                                               &swapped_compound_collision_);
    }
    dispatcher_->registerCollisionCreateFunc(COMPOUND_SHAPE_PROXYTYPE, BOX_SHAPE_PROXYTYPE,
                                             &box_compound_collision_);
    dispatcher_->registerCollisionCreateFunc(BOX_SHAPE_PROXYTYPE, COMPOUND_SHAPE_PROXYTYPE,
                                             &swapped_box_compound_collision_);
    world_ =
        std::make_unique<BodyPairDynamicsWorld>(dispatcher_.get(), &broadphase_, &solver_,
                                                &configuration_, &box_hull_collision_.body_pairs());
    world_->set_velocity_cap([this] {
      for (Hand& h : hands_) CapPalmVelocity(h), CapFingerVelocity(h);
    });
    world_->setGravity(ToBt(spec.physics.gravity_W));
    btContactSolverInfo& info = world_->getSolverInfo();
    info.m_numIterations = spec.physics.solver_iterations;
    // Two friction directions per contact, or a held object creeps (ENVIRONMENT.md).
    info.m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS;
    info.m_erp2 = btScalar(spec.physics.contact_erp);  // Bullet's m_erp is its joints'
    info.m_frictionERP =
        btScalar(spec.physics.friction_anchor_erp);  // the anchors' pull back together
    world_->getDispatchInfo().m_enableSatConvex = true;
    BuildObject();
    for (std::size_t k = 0; k < spec.hands.size(); ++k) BuildHand(static_cast<int>(k));
    for (const auto& f : spec.fixtures) BuildFixture(f);
    WatchRest();
  }

  ~BulletWorld() override {
    for (int i = world_->getNumConstraints() - 1; i >= 0; --i) {
      btTypedConstraint* c = world_->getConstraint(i);
      world_->removeConstraint(c);
      delete c;
    }
    for (int i = world_->getNumCollisionObjects() - 1; i >= 0; --i) {
      btCollisionObject* o = world_->getCollisionObjectArray()[i];
      world_->removeCollisionObject(o);
      if (auto* body = btRigidBody::upcast(o)) delete body->getMotionState();
      delete o;
    }
    box_hull_collision_.body_pairs().Release(*dispatcher_);
  }

  void Command(int hand, const HandCommand& command) override {
    HandCommand& current = hands_.at(hand).command;
    if (current.grip_force_n != command.grip_force_n || !current.X_WH.IsApprox(command.X_WH, 0.0))
      WakeUp();
    current = command;
  }

  void Step() override {
    if (divergence_) return;  // a diverged world stays where it failed
    time_s_ += spec_.physics.dt_s;
    if (asleep_) return;  // nothing moves and nothing is commanded to: the state stands as it is
    for (std::size_t k = 0; k < hands_.size(); ++k) {
      Hand& h = hands_[k];
      const LimitedCommand& drive =
          h.limiter->Next(h.command, finger_width_m(static_cast<int>(k)), spec_.physics.dt_s);
      DriveWrist(h, drive.X_WH);
      ApplyFingerForces(h, drive);
      // An ideal drive limits the travel only to open to a commanded width.
      const bool limit_travel = !h.limiter->ideal() || drive.max_width_m.has_value();
      if (limit_travel || h.travel_limited) LimitFingerTravel(h, drive);
      h.travel_limited = limit_travel;
    }
    world_->stepSimulation(btScalar(spec_.physics.dt_s), 0, btScalar(spec_.physics.dt_s));
    CheckDivergence();
    if (!divergence_) UpdateRest();
  }

  std::optional<std::string> divergence() const override { return divergence_; }

  int hand_count() const override { return static_cast<int>(hands_.size()); }

  Wrench wrist_wrench(int hand) const override { return hands_.at(hand).wrench; }

  double grip_force_n(int hand) const override {
    const Hand& h = hands_.at(hand);
    return h.limiter->GripForce(h.command.grip_force_n);
  }

  double time_s() const override { return time_s_; }

  Pose object_pose() const override {
    btTransform X;
    object_->getMotionState()->getWorldTransform(X);
    return FromBt(X) * X_BO_;
  }

  Pose hand_pose(int hand) const override { return HandPose(hands_.at(hand)); }

  void TeleportObject(const Pose& X_WO) override {
    const btTransform X_WB = ToBt(X_WO * X_BO_.inverse());
    object_->setWorldTransform(X_WB);
    object_->getMotionState()->setWorldTransform(X_WB);
    object_->setLinearVelocity(btVector3(0, 0, 0));
    object_->setAngularVelocity(btVector3(0, 0, 0));
    WakeUp();
  }

  double finger_width_m(int hand) const override {
    const Hand& h = hands_.at(hand);
    const Pose X_HW = hand_pose(hand).inverse();
    // Pad faces: finger 0's inner face at +thickness/2 of its centre, finger 1's at −.
    const double z0 =
        (X_HW * FromBt(h.finger[0]->getCenterOfMassPosition())).z() + h.model.pad_size_m.z() / 2;
    const double z1 =
        (X_HW * FromBt(h.finger[1]->getCenterOfMassPosition())).z() - h.model.pad_size_m.z() / 2;
    // Closed on nothing, the sliders' soft limits let the pads overlap by a few millimetres.
    return std::max(0.0, z1 - z0);
  }

  std::vector<LogContact> object_contacts() const override {
    std::vector<LogContact> out;
    const int manifolds = dispatcher_->getNumManifolds();
    for (int m = 0; m < manifolds; ++m) {
      const btPersistentManifold* manifold = dispatcher_->getManifoldByIndexInternal(m);
      const auto* a = manifold->getBody0();
      const auto* b = manifold->getBody1();
      if (a != object_ && b != object_) continue;
      for (int p = 0; p < manifold->getNumContacts(); ++p) {
        const btManifoldPoint& point = manifold->getContactPoint(p);
        if (point.getDistance() > 2 * spec_.physics.contact_margin_m) continue;
        LogContact c;
        c.a = NameOf(a);
        c.b = NameOf(b);
        c.point_W = FromBt(point.getPositionWorldOnB());
        c.normal_W = FromBt(point.m_normalWorldOnB);  // on B, pointing towards A: from b into a
        c.normal_force_n = point.getAppliedImpulse() / spec_.physics.dt_s;
        out.push_back(std::move(c));
      }
    }
    return out;
  }

  std::vector<LogBody> bodies() const override { return WorldBodies(spec_); }

  const std::vector<FixtureSpec>& fixtures() const override { return spec_.fixtures; }
  const Eigen::Vector3d& gravity_W() const override { return spec_.physics.gravity_W; }
  const fixtures::GripperModel& gripper(int hand) const override { return hands_.at(hand).model; }
  const fixtures::ArmModel& arm(int hand) const override { return hands_.at(hand).arm; }
  const std::vector<LogLimit>& limited(int hand) const override {
    return hands_.at(hand).limiter->limited();
  }

  std::map<std::string, Pose> body_poses() const override {
    std::map<std::string, Pose> out = {{"object", object_pose()}};
    for (std::size_t k = 0; k < hands_.size(); ++k) {
      const Hand& h = hands_[k];
      out[h.name + "/palm"] = hand_pose(static_cast<int>(k));
      out[h.name + "/finger_left"] = FromBt(h.finger[0]->getWorldTransform());
      out[h.name + "/finger_right"] = FromBt(h.finger[1]->getWorldTransform());
    }
    return out;
  }

 private:
  // The wrist: a critically damped PD on the palm's pose towards the commanded one, with the
  // command's own velocity fed forward, its force and torque capped at the arm's limits.
  void DriveWrist(Hand& h, const Pose& X_WH_target) {
    const double dt = spec_.physics.dt_s;
    const fixtures::GripperModel& m = h.model;
    const btTransform target = ToBt(X_WH_target * fixtures::X_HPalm(m));
    const btTransform previous = h.previous_target.value_or(target);
    h.previous_target = target;
    const btVector3 v_target = (target.getOrigin() - previous.getOrigin()) / btScalar(dt);
    const btVector3 w_target =
        RotationVector(target.getRotation(), previous.getRotation()) / btScalar(dt);
    const btTransform& X_WP = h.palm->getWorldTransform();
    // Explicit PD: keep ω·dt small whatever the time step.
    const double wn = std::min(2.0 * M_PI * m.wrist_bandwidth_hz, 0.3 / dt);
    const double mass = m.wrist_mass_kg + 2.0 * m.finger_mass_kg;
    const btVector3 force =
        ClampNorm(btScalar(mass * wn * wn) * (target.getOrigin() - X_WP.getOrigin()) +
                      btScalar(mass * 2.0 * wn) * (v_target - h.palm->getLinearVelocity()),
                  m.wrist_max_force_n);
    const btVector3 torque = ClampNorm(
        btScalar(m.wrist_inertia_kg_m2 * wn * wn) *
                RotationVector(target.getRotation(), X_WP.getRotation()) +
            btScalar(m.wrist_inertia_kg_m2 * 2.0 * wn) * (w_target - h.palm->getAngularVelocity()),
        m.wrist_max_torque_nm);
    h.palm->applyCentralForce(force);
    h.palm->applyTorque(torque);
    // Reported about the hand origin, where strategies think of the hand.
    const btVector3 r_HP = X_WP.getOrigin() - ToBt(HandPose(h).translation());
    h.wrench.force_W = FromBt(force);
    h.wrench.torque_W = FromBt(torque + r_HP.cross(force));
  }

  // The arm's motors turn no faster than its limits, whatever a contact does to the wrist: a
  // struck or a released object may lag the palm behind its target or kick it, and the PD then
  // catches up or swings back, but at no more than the arm's speed and turn rate at the hand
  // frame's origin (applied to the solver's velocities, before they move the bodies). An ideal
  // arm is not capped.
  static void CapPalmVelocity(Hand& h) {
    if (h.arm.ideal()) return;
    const fixtures::CartesianLimits& limits = h.arm.limits;
    const btVector3 w = ClampNorm(h.palm->getAngularVelocity(), limits.angular_speed_rad_s);
    const btVector3 r_PH = ToBt(HandPose(h).translation()) - h.palm->getCenterOfMassPosition();
    const btVector3 v_H = ClampNorm(h.palm->getLinearVelocity() + w.cross(r_PH), limits.speed_m_s);
    h.palm->setAngularVelocity(w);
    h.palm->setLinearVelocity(v_H - w.cross(r_PH));
  }

  // Nor does the finger drive change the pads' distance faster than its speed, the way it drives
  // them (closing while it grips, opening while it lets go): pads that lose what they pressed
  // close on at the drive's speed, not at what the grip's force could give them. The excess is
  // taken from both fingers alike, so the pair's sideways motion (its centring) stays as it is.
  static void CapFingerVelocity(Hand& h) {
    const double cap_m_s = h.model.finger_speed_m_s;
    if (!std::isfinite(cap_m_s)) return;
    const btVector3 z = h.palm->getWorldTransform().getBasis().getColumn(2);  // closing axis, world
    const btVector3 closing =
        z * btScalar(h.command.grip_force_n > 0.0 ? 1.0 : -1.0);  // finger 0's way
    const auto relative = [&](const btRigidBody* finger) {
      return finger->getLinearVelocity() -
             h.palm->getVelocityInLocalPoint(finger->getCenterOfMassPosition() -
                                             h.palm->getCenterOfMassPosition());
    };
    const double rate_m_s = (relative(h.finger[0]) - relative(h.finger[1])).dot(closing);
    if (rate_m_s <= cap_m_s) return;
    const btVector3 half_excess = closing * btScalar((rate_m_s - cap_m_s) / 2);
    h.finger[0]->setLinearVelocity(h.finger[0]->getLinearVelocity() - half_excess);
    h.finger[1]->setLinearVelocity(h.finger[1]->getLinearVelocity() + half_excess);
  }

  // Where the hand frame is: the palm's pose less the palm's offset behind the pads.
  static Pose HandPose(const Hand& h) {
    return FromBt(h.palm->getWorldTransform()) * fixtures::X_HPalm(h.model).inverse();
  }

  // Each finger is pushed towards the other with the grip force (or away, opening); a stiff,
  // damped spring on their mean position keeps the pinch centred on the palm, as a parallel
  // gripper's linkage does, so the object's weight cannot push it off centre. A real finger
  // drive takes each finger to its reach (drive.min_width_m or max_width_m) in one step, so that
  // it rides the drive instead of striking its moving stop, pushing with the grip and what the
  // finger's and the arm's accelerations ask of it more; stalled on what the pads press, the
  // drive leaves them the grip force.
  void ApplyFingerForces(Hand& h, const LimitedCommand& drive) {
    const Pose X_WH = HandPose(h);
    const btVector3 z =
        ToBt(Eigen::Vector3d(X_WH.rotation() * Eigen::Vector3d::UnitZ()));  // closing axis, world
    const btVector3 origin = ToBt(X_WH.translation());
    const double grip = drive.grip_force_n > 0.0 ? std::min(drive.grip_force_n, h.model.max_force_n)
                                                 : -kOpeningForce_n;
    double mean = 0.0, mean_speed = 0.0, offset[2], closing_speed[2];
    for (int side = 0; side < 2; ++side) {
      const btRigidBody* finger = h.finger[side];
      const btVector3 p = finger->getCenterOfMassPosition();
      offset[side] = (p - origin).dot(z);
      mean += 0.5 * offset[side];
      // Relative to the palm, which moves too.
      const btVector3 palm_velocity =
          h.palm->getVelocityInLocalPoint(p - h.palm->getCenterOfMassPosition());
      closing_speed[side] =
          (finger->getLinearVelocity() - palm_velocity).dot(z) * (side == 0 ? 1.0 : -1.0);
      mean_speed += 0.5 * (finger->getLinearVelocity() - palm_velocity).dot(z);
    }
    const double centring = -kCentringStiffness * mean - kCentringDamping * mean_speed;
    double push[2] = {grip, grip};  // each finger's, towards the other (negative: opening)
    if ((drive.min_width_m || drive.max_width_m) && !drive.drive_stalled) {
      const double dt = spec_.physics.dt_s, m = h.model.finger_mass_kg,
                   half_pad = h.model.pad_size_m.z() / 2;
      const double strongest =
          std::min(h.model.max_force_n,
                   std::abs(grip) + m * (h.model.finger_accel_m_s2 + h.arm.limits.accel_m_s2));
      for (int side = 0; side < 2; ++side) {
        const double face =
            std::abs(offset[side]) - half_pad;  // the pad's face from the hand's centre
        // Never faster than the drive moves a finger: one that lags (a caught object knocked it
        // back) catches up at the drive's speed, not at what its force could give.
        const double finger_speed_m_s = h.model.finger_speed_m_s / 2;
        if (drive.min_width_m && grip > 0.0) {
          const double allowed_m_s =
              std::min((face - *drive.min_width_m / 2) / dt, finger_speed_m_s);
          push[side] =
              std::clamp(m * (allowed_m_s - closing_speed[side]) / dt, -strongest, strongest);
        } else if (drive.max_width_m && grip < 0.0) {
          const double allowed_m_s =
              std::min((*drive.max_width_m / 2 - face) / dt, finger_speed_m_s);
          push[side] = -std::clamp(m * (allowed_m_s + closing_speed[side]) / dt, 0.0, strongest);
        }
      }
    }
    h.finger[0]->applyCentralForce(z * btScalar(push[0] + 0.5 * centring));
    h.finger[1]->applyCentralForce(z * btScalar(-push[1] + 0.5 * centring));
    // The palm carries the fingers' drive: the pair's net force acts back on it.
    h.palm->applyCentralForce(-z * btScalar(centring + push[0] - push[1]));
  }

  // The finger drive's reach this step: each slider closes at most to the drive's narrowest
  // width and opens at most to its widest (slider positions count from fully open).
  static void LimitFingerTravel(Hand& h, const LimitedCommand& drive) {
    const double stroke = h.model.max_width_m;
    const double closed_most = (stroke - drive.min_width_m.value_or(0.0)) / 2;
    const double open_most = (stroke - drive.max_width_m.value_or(stroke)) / 2;
    for (btSliderConstraint* slider : h.slider) {
      slider->setLowerLinLimit(btScalar(std::max(0.0, open_most)));
      slider->setUpperLinLimit(btScalar(std::min(stroke / 2, closed_most)));
    }
  }

  // Sleeping, as engines put resting bodies to sleep, but judged on where the bodies are, not on
  // their speed (sim/rest_judge.h): a firm grasp's contact jitter keeps speeds above any useful
  // threshold while the bodies go nowhere.
  void UpdateRest() {
    if (!rest_) return;
    watched_.clear();
    for (const RestWatch& w : rest_watch_) watched_.push_back(FromBt(w.Pose()));
    asleep_ = rest_->Observe(time_s_, watched_);
  }

  // What is watched, with its drift: every body's position (kRestDrift_m); the object's orientation
  // in hand 0 (kRestDrift_rad: a grasp that turns never sleeps), and the hands' orientation in the
  // world, by the wobble of a servoed wrist, which cannot drift (its PD holds the palm on its
  // command, the sliders hold the fingers on the palm, and the object rocks along with them).
  void WatchRest() {
    for (const Hand& h : hands_) {
      for (const btRigidBody* body : {h.palm, h.finger[0], h.finger[1]}) {
        rest_watch_.push_back({body, nullptr, kRestDrift_m, kWristWobble_rad});
      }
    }
    rest_watch_.push_back(
        {object_, hands_.empty() ? nullptr : hands_[0].palm, kRestDrift_m, kRestDrift_rad});
    if (spec_.physics.sleep_at_rest_s <= 0.0) return;
    std::vector<RestJudge::Drift> drifts;
    for (const RestWatch& w : rest_watch_) drifts.push_back({w.drift_m, w.drift_rad});
    rest_.emplace(std::move(drifts), spec_.physics.sleep_at_rest_s, spec_.physics.dt_s);
  }

  void WakeUp() {
    asleep_ = false;
    if (rest_) rest_->Restart();
  }

  bool OfOneHand(const btCollisionObject* a, const btCollisionObject* b) const {
    for (const Hand& h : hands_) {
      const auto in = [&](const btCollisionObject* o) {
        return o == h.palm || o == h.finger[0] || o == h.finger[1];
      };
      if (in(a) && in(b)) return true;
    }
    return false;
  }

  // Ends the simulation at the first sign it cannot be trusted; names what and where.
  void CheckDivergence() {
    const PhysicsSettings& p = spec_.physics;
    auto fail = [&](const std::string& why) {
      divergence_ = "the simulation diverged at t = " + std::to_string(time_s_) + " s: " + why;
    };
    for (int i = 0; i < world_->getNumCollisionObjects(); ++i) {
      const btCollisionObject* o = world_->getCollisionObjectArray()[i];
      const btTransform& X = o->getWorldTransform();
      const btQuaternion q = X.getRotation();
      const btVector3 v = o->getInterpolationLinearVelocity();
      if (!std::isfinite(X.getOrigin().length2()) || !std::isfinite(q.length2()) ||
          !std::isfinite(v.length2()) || X.getOrigin().length() > 1000.0) {
        return fail(NameOf(o) + " left the finite world");
      }
    }
    // Penetration first: it is the cause, the speed and energy that follow are its effects. The
    // two fingers of a hand closed on nothing press into each other at their sliders' soft limit
    // (10 mm at 2 ms steps under a Robotiq's 235 N): the hand's own affair, not a blow-up.
    for (int m = 0; m < dispatcher_->getNumManifolds(); ++m) {
      const btPersistentManifold* manifold = dispatcher_->getManifoldByIndexInternal(m);
      if (OfOneHand(manifold->getBody0(), manifold->getBody1())) continue;
      for (int k = 0; k < manifold->getNumContacts(); ++k) {
        const double depth = -manifold->getContactPoint(k).getDistance();
        if (depth > p.max_penetration_m) {
          return fail(NameOf(manifold->getBody0()) + " penetrates " + NameOf(manifold->getBody1()) +
                      " by " + std::to_string(depth * 1000) + " mm");
        }
      }
    }
    const double speed = object_->getLinearVelocity().length();
    const double spin = object_->getAngularVelocity().length();
    if (speed > p.max_speed_m_s)
      return fail("the object moves at " + std::to_string(speed) + " m/s");
    if (spin > p.max_spin_rad_s)
      return fail("the object spins at " + std::to_string(spin) + " rad/s");
    const double energy = KineticEnergy(*object_);
    if (energy - object_energy_j_ > p.max_energy_jump_j) {
      return fail("the object's kinetic energy jumped by " +
                  std::to_string(energy - object_energy_j_) + " J in one step");
    }
    object_energy_j_ = energy;
  }

  const std::string& NameOf(const btCollisionObject* o) const {
    static const std::string kUnknown = "?";
    const int index = o->getUserIndex();
    return index >= 0 && index < static_cast<int>(names_.size()) ? names_[index] : kUnknown;
  }

  btScalar Margin() const { return btScalar(spec_.physics.contact_margin_m); }

  // A body of `mass` (0: static) at X_WB; `inertia` overrides the shape's own. The robot's bodies
  // feel no gravity: the arm compensates for its own weight.
  btRigidBody* AddBody(std::unique_ptr<btCollisionShape> shape, btScalar mass,
                       const btTransform& X_WB, const std::string& name,
                       std::optional<btVector3> inertia = {}, bool robot = false) {
    btVector3 local_inertia(0, 0, 0);
    if (mass > 0) shape->calculateLocalInertia(mass, local_inertia);
    if (inertia) local_inertia = *inertia;
    btRigidBody::btRigidBodyConstructionInfo info(mass, new btDefaultMotionState(X_WB), shape.get(),
                                                  local_inertia);
    auto* body = new btRigidBody(info);
    body->setUserIndex(static_cast<int>(names_.size()));
    names_.push_back(name);
    body->setActivationState(DISABLE_DEACTIVATION);
    if (robot) body->setFlags(body->getFlags() | BT_DISABLE_WORLD_GRAVITY);
    world_->addRigidBody(body);
    if (robot) body->setGravity(btVector3(0, 0, 0));
    shapes_.push_back(std::move(shape));
    return body;
  }

  void BuildObject() {
    const ObjectBodySpec& o = spec_.object;
    object_shapes_ =
        shape_store_ != nullptr ? shape_store_->Get(o, Margin()) : BuildObjectShapes(o, Margin());
    const btTransform& principal = object_shapes_->X_OB;
    X_BO_ = FromBt(principal).inverse();
    btRigidBody::btRigidBodyConstructionInfo info(
        btScalar(o.mass_kg), new btDefaultMotionState(ToBt(o.X_WO) * principal),
        object_shapes_->compound.get(), object_shapes_->inertia);
    object_ = new btRigidBody(info);
    object_->setUserIndex(static_cast<int>(names_.size()));
    names_.push_back("object");
    object_->setFriction(btScalar(o.friction));
    object_->setRollingFriction(kRollingFriction);
    object_->setAnisotropicFriction(btVector3(0, 0, 0),
                                    btCollisionObject::CF_ANISOTROPIC_ROLLING_FRICTION);
    object_->setSpinningFriction(btScalar(spec_.physics.spinning_friction_m));
    object_->setActivationState(DISABLE_DEACTIVATION);
    // Friction anchors: a contact inside its friction cone keeps its points on both bodies, and the
    // solver pulls them back together, so a held object does not creep as the iterative solver's
    // residual would otherwise let it (5 mm in 5 s at 20 iterations without, 0.01 mm with).
    object_->setCollisionFlags(object_->getCollisionFlags() |
                               btCollisionObject::CF_HAS_FRICTION_ANCHOR);
    world_->addRigidBody(object_);
  }

  void BuildHand(int k) {
    const HandSpec& spec = spec_.hands[k];
    Hand h;
    h.model = spec.model;
    h.arm = spec.arm;
    h.name = HandName(k);
    h.command.X_WH = spec.X_WH;
    const auto& m = spec.model;
    auto palm_shape = std::make_unique<btBoxShape>(ToBt(m.palm_size_m / 2));
    palm_shape->setMargin(Margin());
    palm_shape->initializePolyhedralFeatures();
    // The palm stands for the arm's flange: the wrist's mass and inertia, driven by DriveWrist.
    const btScalar inertia = btScalar(m.wrist_inertia_kg_m2);
    h.palm = AddBody(std::move(palm_shape), btScalar(m.wrist_mass_kg),
                     ToBt(spec.X_WH * fixtures::X_HPalm(m)), h.name + "/palm",
                     btVector3(inertia, inertia, inertia), true);
    h.palm->setFriction(btScalar(m.pad_friction));
    const double half_open = std::min(spec.initial_width_m, m.max_width_m) / 2;
    for (int side = 0; side < 2; ++side) {
      // Finger 0 (left) on −z, finger 1 (right) on +z; each pad's inner face at ±half_open.
      const double sign = side == 0 ? -1.0 : 1.0;
      auto pad = std::make_unique<btBoxShape>(ToBt(fixtures::FingerBoxSize(m) / 2));
      pad->setMargin(Margin());
      // Polyhedral features let SAT clip a face contact into a multi-point patch; with one
      // point per pad the object pivots freely about it.
      pad->initializePolyhedralFeatures();
      const Pose X_HF = X_HFinger(m, side, 2 * half_open);
      btRigidBody* finger =
          AddBody(std::move(pad), btScalar(m.finger_mass_kg), ToBt(spec.X_WH * X_HF),
                  h.name + (side == 0 ? "/finger_left" : "/finger_right"), {}, true);
      finger->setFriction(btScalar(m.pad_friction));
      finger->setRollingFriction(kRollingFriction);
      finger->setSpinningFriction(btScalar(spec_.physics.spinning_friction_m));
      // Slider along the hand's z axis; its frames' x axes point the way the finger closes. Frame A
      // (on the palm) sits where the finger's centre is when fully open, frame B at the finger's
      // centre, so the slider position is how far the finger has closed: 0 to half the stroke.
      const btQuaternion x_to_closing = sign < 0
                                            ? btQuaternion(btVector3(0, 1, 0), btScalar(-M_PI / 2))
                                            : btQuaternion(btVector3(0, 1, 0), btScalar(M_PI / 2));
      const btTransform X_PalmH = ToBt(fixtures::X_HPalm(m).inverse());
      const Eigen::Vector3d open_centre_H(fixtures::FingerCentreX(m), 0,
                                          sign * (m.max_width_m / 2 + m.pad_size_m.z() / 2));
      const btTransform frame_in_palm = X_PalmH * btTransform(x_to_closing, ToBt(open_centre_H));
      const btTransform frame_in_finger(x_to_closing, btVector3(0, 0, 0));
      auto* slider = new btSliderConstraint(*h.palm, *finger, frame_in_palm, frame_in_finger, true);
      // Travel from fully open (0) to closed (half the stroke) along the closing direction.
      slider->setLowerLinLimit(0);
      slider->setUpperLinLimit(btScalar(m.max_width_m / 2));
      slider->setLowerAngLimit(0);
      slider->setUpperAngLimit(0);
      slider->setPoweredLinMotor(false);
      world_->addConstraint(slider, true);
      h.finger[side] = finger;
      h.slider[side] = slider;
    }
    h.limiter.emplace(k, m, spec.arm, spec.X_WH, 2 * half_open);
    hands_.push_back(h);
  }

  std::unique_ptr<btBoxShape> Box(const Eigen::Vector3d& size_m) {
    auto box = std::make_unique<btBoxShape>(ToBt(size_m / 2));
    box->setMargin(Margin());
    box->initializePolyhedralFeatures();
    return box;
  }

  std::unique_ptr<btConvexShape> PartShape(const ShapePart& part) {
    if (part.kind != ShapePart::Kind::kCylinder) return Box(part.box_size_m);
    const double r = part.cylinder_diameter_m / 2;
    auto cylinder =
        std::make_unique<btCylinderShapeZ>(ToBt(Eigen::Vector3d(r, r, part.cylinder_length_m / 2)));
    cylinder->setMargin(Margin());
    return cylinder;
  }

  // Shapes by type as fixtures/fixture_shape.h defines them; a single centred part goes in as it
  // is (a compound would only add a level of collision dispatch).
  void BuildFixture(const FixtureSpec& f) {
    const std::vector<ShapePart> parts = fixtures::FixtureShape(f);
    std::unique_ptr<btCollisionShape> shape;
    if (parts.size() == 1 && parts[0].X_BS.IsApprox(Pose(), 0.0)) {
      shape = PartShape(parts[0]);
    } else {
      auto compound = std::make_unique<btCompoundShape>();
      for (const ShapePart& part : parts) {
        std::unique_ptr<btConvexShape> child = PartShape(part);
        compound->addChildShape(ToBt(part.X_BS), child.get());
        shapes_.push_back(std::move(child));
      }
      shape = std::move(compound);
    }
    btRigidBody* body = AddBody(std::move(shape), 0, ToBt(f.X_WF), f.name);
    body->setFriction(btScalar(f.friction));
    body->setRollingFriction(kRollingFriction);
    body->setSpinningFriction(btScalar(spec_.physics.spinning_friction_m));
  }

  WorldSpec spec_;
  ObjectShapeStore* shape_store_;
  std::shared_ptr<ObjectShapes> object_shapes_;  // shared with other worlds of the store
  btDefaultCollisionConfiguration configuration_{CollisionConstructionInfo()};
  // Before the dispatcher, which holds their algorithms.
  BoxHullCollisionCreateFunc box_hull_collision_;
  CompoundCollisionCreateFunc compound_collision_{false}, swapped_compound_collision_{true};
  BoxCompoundCollisionCreateFunc box_compound_collision_{&box_hull_collision_, &compound_collision_,
                                                         false};
  BoxCompoundCollisionCreateFunc swapped_box_compound_collision_{
      &box_hull_collision_, &swapped_compound_collision_, true};
  btDbvtBroadphase broadphase_;
  ImpulseSolver solver_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<BodyPairDynamicsWorld> world_;
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<std::string> names_;
  btRigidBody* object_ = nullptr;
  Pose X_BO_;  // the task frame O in the object body's (centre-of-mass) frame
  std::vector<Hand> hands_;
  double time_s_ = 0.0;
  double object_energy_j_ = 0.0;  // last step's, for the energy-jump check
  std::optional<std::string> divergence_;
  // A body, and how far it may wander and still count as resting: its position in the world, its
  // orientation relative to another body's (the world's when null).
  struct RestWatch {
    const btRigidBody* body;
    const btRigidBody* turning_with;
    double drift_m, drift_rad;
    btTransform Pose() const {
      const btTransform& X = body->getWorldTransform();
      if (!turning_with) return X;
      return btTransform(
          turning_with->getWorldTransform().getRotation().inverse() * X.getRotation(),
          X.getOrigin());
    }
  };
  std::vector<RestWatch> rest_watch_;
  std::optional<RestJudge> rest_;  // none when the scene never sleeps
  std::vector<Pose> watched_;      // scratch: the watched poses of a step
  bool asleep_ = false;
};

}  // namespace

std::unique_ptr<World> MakeBulletWorld(const WorldSpec& spec) {
  return std::make_unique<BulletWorld>(spec, nullptr);
}

std::function<std::unique_ptr<World>(const WorldSpec&)> BulletWorldMaker() {
  auto store = std::make_shared<ObjectShapeStore>();
  return [store](const WorldSpec& spec) -> std::unique_ptr<World> {
    return std::make_unique<BulletWorld>(spec, store.get());
  };
}

int BulletScalarBytes() { return static_cast<int>(sizeof(btScalar)); }

}  // namespace ihm::sim
