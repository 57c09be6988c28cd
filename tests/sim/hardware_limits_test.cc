// Both engines drive their hands within the hardware's limits whatever is commanded: the pads
// close at the finger drive's speed, the hand moves at the arm's, a target out of reach is
// clamped and reported, and an ideal hand does what it is told at once.
#include <cmath>
#include <functional>
#include <memory>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "sim/box2d/box2d_world.h"
#include "sim/bullet/bullet_world.h"
#include "sim/world.h"
#include "tests/support/grippers.h"
#include "tests/support/mesh_shapes.h"

namespace ihm::sim {
namespace {

constexpr double kDt = 0.001;
using MakeWorld = std::function<std::unique_ptr<World>(const WorldSpec&)>;

fixtures::ArmModel UsualArm(const char* gripper, const Pose& X_WBase) {
  GripperSpec spec;
  spec.preset = gripper;
  fixtures::ArmModel arm = fixtures::ArmFromSpec(spec, "test", "grippers[0].arm");
  arm.X_WBase = X_WBase;
  return arm;
}

// A YuMi hand open to its full 50 mm in the air, its closing axis along the world's y (as the
// planar engine needs), a 4 cm box on the floor far from it, the arm's base 25 cm behind it.
WorldSpec OpenHand(bool ideal) {
  WorldSpec spec;
  spec.physics.dt_s = kDt;
  TriangleMesh hull = testing::GridBox(1.0, 1);
  for (auto& v : hull.vertices) v = (v - Eigen::Vector3d::Constant(0.5)) * 0.04;
  spec.object.hulls_O = {hull};
  spec.object.mass_kg = 0.1;
  spec.object.X_WO = Pose::FromTranslation({0.5, 0.0, 0.02});
  FixtureSpec floor;
  floor.name = "floor";
  floor.type = "floor";
  floor.size_m = {4, 4, 0.02};
  floor.X_WF = Pose::FromTranslation({0, 0, -0.01});
  spec.fixtures.push_back(floor);
  HandSpec hand;
  hand.model = testing::GripperPreset("yumi_smart_gripper");
  hand.X_WH = Pose(Eigen::Vector3d(0.5, 0.0, 0.4),
                   Eigen::Quaterniond(Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitX())));
  hand.initial_width_m = hand.model.max_width_m;
  hand.arm = UsualArm("yumi_smart_gripper", Pose::FromTranslation({0.25, 0.0, 0.4}));
  if (ideal) {
    hand.model = fixtures::Idealised(hand.model);
    hand.arm = fixtures::IdealArm();
  }
  spec.hands.push_back(hand);
  return spec;
}

void ExpectFingersCloseAtTheDrivesSpeed(const MakeWorld& make) {
  const WorldSpec spec = OpenHand(false);
  const fixtures::GripperModel& m = spec.hands[0].model;
  std::unique_ptr<World> world = make(spec);
  world->Command(0, {spec.hands[0].X_WH, 10.0});
  double closed_s = -1.0, fastest_m_s = 0.0, width = world->finger_width_m(0);
  bool reported = false;
  for (int i = 0; i < 2000 && closed_s < 0; ++i) {
    world->Step();
    const double now = world->finger_width_m(0);
    // Over 10 ms, as a 100 Hz log sees it.
    if ((i + 1) % 10 == 0) {
      fastest_m_s = std::max(fastest_m_s, (width - now) / (10 * kDt));
      width = now;
    }
    for (const LogLimit& l : world->limited(0)) reported |= l.limit == "finger_speed";
    if (now < 0.001) closed_s = world->time_s();
  }
  // 49 of the 50 mm at 50 mm/s, after reaching that speed within the drive's acceleration.
  const double expected_s =
      (m.max_width_m - 0.001) / m.finger_speed_m_s + m.finger_speed_m_s / (2 * m.finger_accel_m_s2);
  EXPECT_NEAR(closed_s, expected_s, 0.03);
  EXPECT_LT(fastest_m_s, 1.01 * m.finger_speed_m_s);
  EXPECT_TRUE(reported);
}

TEST(HardwareLimits, BulletFingersCloseTheStrokeAtTheDrivesSpeed) {
  ExpectFingersCloseAtTheDrivesSpeed(MakeBulletWorld);
}
TEST(HardwareLimits, Box2dFingersCloseTheStrokeAtTheDrivesSpeed) {
  ExpectFingersCloseAtTheDrivesSpeed([](const WorldSpec& spec) { return MakeBox2dWorld(spec); });
}

void ExpectAFarTargetClampedToTheReachAndTheSpeed(const MakeWorld& make) {
  const WorldSpec spec = OpenHand(false);
  const fixtures::ArmModel& arm = spec.hands[0].arm;
  std::unique_ptr<World> world = make(spec);
  // 1 m further along the world's x from a base 25 cm behind: 1.25 m, beyond the YuMi's 0.559 m.
  const Pose far = Pose::FromTranslation({1.0, 0, 0}) * spec.hands[0].X_WH;
  world->Command(0, {far, 0.0});
  Eigen::Vector3d p = world->hand_pose(0).translation();
  double fastest_m_s = 0.0, asked_reach_m = 0.0;
  for (int i = 0; i < 3000; ++i) {
    world->Step();
    const Eigen::Vector3d now = world->hand_pose(0).translation();
    fastest_m_s = std::max(fastest_m_s, (now - p).norm() / kDt);
    p = now;
    for (const LogLimit& l : world->limited(0)) {
      if (l.limit == "reach") asked_reach_m = l.asked;
    }
  }
  EXPECT_NEAR((p - arm.X_WBase.translation()).norm(), arm.reach_m, 0.002);
  EXPECT_NEAR(asked_reach_m, 1.25, 1e-9);
  EXPECT_LT(fastest_m_s, 1.05 * arm.limits.speed_m_s);
  EXPECT_GT(fastest_m_s, 0.8 * arm.limits.speed_m_s);  // it still moves as fast as it may
}

TEST(HardwareLimits, BulletClampsAFarTargetToTheReachAndTheArmsSpeed) {
  ExpectAFarTargetClampedToTheReachAndTheSpeed(MakeBulletWorld);
}
TEST(HardwareLimits, Box2dClampsAFarTargetToTheReachAndTheArmsSpeed) {
  ExpectAFarTargetClampedToTheReachAndTheSpeed(
      [](const WorldSpec& spec) { return MakeBox2dWorld(spec); });
}

TEST(HardwareLimits, AnIdealHandClosesAndMovesAsFastAsItsForcesDriveIt) {
  const WorldSpec spec = OpenHand(true);
  std::unique_ptr<World> world = MakeBulletWorld(spec);
  world->Command(0, {Pose::FromTranslation({0.1, 0, 0}) * spec.hands[0].X_WH, 10.0});
  for (int i = 0; i < 100; ++i) world->Step();
  EXPECT_LT(world->finger_width_m(0), 0.001);  // closed within 0.1 s: 0.5 m/s on average
  for (int i = 0; i < 900; ++i) world->Step();
  EXPECT_NEAR(world->hand_pose(0).translation().x(), 0.6,
              0.002);  // as fast as the wrist's force drives it
  EXPECT_TRUE(world->limited(0).empty());
}

}  // namespace
}  // namespace ihm::sim
