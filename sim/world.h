#pragma once
// The narrow world interface strategies use (STYLE.md): commands in, observations out, no engine
// type crossing it. One World is one trial's mutable state; its WorldSpec is read-only.
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/log.h"
#include "core/mesh.h"
#include "core/pose.h"
#include "core/scene.h"
#include "fixtures/arm_model.h"
#include "fixtures/gripper_model.h"

namespace ihm::sim {

struct ObjectBodySpec {
  std::vector<TriangleMesh> hulls_O;  // convex pieces in the task frame O (collision geometry)
  double mass_kg = 0.1;
  // Mass properties of the solid the visual mesh encloses (uniform density), in O; when unset,
  // those of the hulls (split by volume).
  std::optional<Eigen::Vector3d> com_O;
  std::optional<Eigen::Matrix3d> inertia_O;  // about com_O
  double friction = 0.5;
  Pose X_WO;  // initial pose
};

// A hand and the arm it is on. The world drives it within the gripper's and the arm's limits
// (sim/hand_limiter.h); the trial builds every hand with its scene's arm, and one left at the
// default ideal arm (as the engines' own tests build them) takes every command as it is.
struct HandSpec {
  fixtures::GripperModel model;
  fixtures::ArmModel arm = fixtures::IdealArm();
  Pose X_WH;                      // initial hand pose (world)
  double initial_width_m = 0.05;  // initial distance between the pads
};

struct WorldSpec {
  PhysicsSettings physics;
  ObjectBodySpec object;
  std::vector<HandSpec> hands;
  std::vector<FixtureSpec> fixtures;  // boxes of size_m at X_WF
};

// What a strategy asks of a hand. The world follows it within the hardware's limits: the hand
// frame at most as fast as the arm moves it and within its reach, the pads as fast as the finger
// drive moves them, the grip within the gripper's force range; limited() says what it held back.
struct HandCommand {
  Pose X_WH;                // where the hand should be; the wrist controller drives it there
  double grip_force_n = 0;  // > 0 closes the fingers with at most this force; 0 opens them
  // How far an opening hand opens its pads (m apart): a real gripper's move to a width, so that a
  // catch need only close what it opened. Absent: the full stroke.
  std::optional<double> open_width_m = std::nullopt;
};

// A force and a torque in the world frame, the torque about the hand origin.
struct Wrench {
  Eigen::Vector3d force_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque_W = Eigen::Vector3d::Zero();
};

// A contact of the object with another body, told apart by role and index rather than by name.
enum class HandLink { kPalm, kFingerLeft, kFingerRight };
struct ObjectTouch {
  BodyRole role = BodyRole::kHand;  // of the other body: kHand, kFixture or kGround
  int hand = -1;                    // kHand: which hand
  HandLink link = HandLink::kPalm;  // kHand: which of its links
  int fixture = -1;                 // kFixture: its index in fixtures()
  Eigen::Vector3d point_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal_W = Eigen::Vector3d::UnitZ();  // into the object
  double normal_force_n = 0.0;
  bool is_finger() const { return role == BodyRole::kHand && link != HandLink::kPalm; }
};

// What a strategy sees of the world: the state of this step and what the world was built from,
// read-only. A strategy plans and acts through this and a command sink only
// (strategies/strategy.h).
class WorldView {
 public:
  virtual ~WorldView() = default;
  virtual double time_s() const = 0;
  virtual Pose object_pose() const = 0;  // X_WO
  virtual int hand_count() const = 0;
  virtual Pose hand_pose(int hand) const = 0;  // X_WH, where the hand is (not where it was sent)
  virtual double finger_width_m(int hand) const = 0;
  virtual double grip_force_n(int hand) const = 0;  // as commanded, within the gripper's limit
  // What the wrist controller applied last step, within the arm's limits: at rest, the opposite
  // of what the world pushes on the hand with (a hand pressed into a wall reads the wall's push).
  virtual Wrench wrist_wrench(int hand) const = 0;
  // The object's contacts this step, as the log writes them (normal from b into a, force in N).
  virtual std::vector<LogContact> object_contacts() const = 0;
  // What the world was built from: a strategy plans with the scene's fixtures and the hands'
  // dimensions as a robot's planner knows its cell.
  virtual const std::vector<FixtureSpec>& fixtures() const = 0;
  virtual const fixtures::GripperModel& gripper(int hand) const = 0;
  // The arm a hand is on: its limits, reach and base, for strategies to plan within.
  virtual const fixtures::ArmModel& arm(int hand) const = 0;
  virtual const Eigen::Vector3d& gravity_W() const = 0;  // the scene's (m/s², world frame)
  // The limits that held the hand's command back in the last step, and by how much (empty when
  // the command was within them).
  virtual const std::vector<LogLimit>& limited(int hand) const = 0;
};

// The object's contacts this step, each with the other body's role and index.
std::vector<ObjectTouch> ObjectTouches(const WorldView& world);

// One trial's world: the view, and what the trial (not a strategy) does to it.
class World : public WorldView {
 public:
  virtual void Command(int hand, const HandCommand& command) = 0;
  virtual void Step() = 0;  // one fixed time step of spec.physics.dt_s
  // Why the simulation can no longer be trusted (NaN, deep penetration, energy blow-up), once it
  // happened; the world then refuses to step further.
  virtual std::optional<std::string> divergence() const = 0;
  // Every body that can touch the object, with its role, for log headers.
  virtual std::vector<LogBody> bodies() const = 0;
  // Moves the object to X_WO at once, at rest: the intervention the protocol forbids (R-intervene),
  // offered only so that the rule checker can be tested against it.
  virtual void TeleportObject(const Pose& X_WO) = 0;
  // Poses of every body, for log steps.
  virtual std::map<std::string, Pose> body_poses() const = 0;
};

// The bodies every engine builds from `spec`, with their roles and shapes, in the order the log
// header lists them: the object, each hand's palm and fingers ("hand<k>/palm", "/finger_left",
// "/finger_right"), the fixtures.
std::vector<LogBody> WorldBodies(const WorldSpec& spec);
std::string HandName(int hand);  // "hand0"
// A finger box's pose in the hand frame at pad distance width_m: finger 0 (left) on −z, 1 on +z.
Pose X_HFinger(const fixtures::GripperModel& model, int side, double width_m);

}  // namespace ihm::sim
