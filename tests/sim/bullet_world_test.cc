#include "sim/bullet/bullet_world.h"

#include <cmath>
#include <filesystem>
#include <functional>
#include <map>

#include <gtest/gtest.h>

#include "core/task.h"
#include "sim/object_spec.h"
#include "tests/support/expect_input_error.h"
#include "tests/support/grippers.h"
#include "tests/support/hold_until_pressed.h"

namespace ihm::sim {
namespace {

namespace fs = std::filesystem;
const fs::path kTasks = fs::path(IHM_SOURCE_ROOT) / "scenes" / "tasks" / "paper";

TEST(BulletWorld, BuiltInSinglePrecision) { EXPECT_EQ(BulletScalarBytes(), 4); }

// The YuMi gripper pinches the gelatin box across its 30 mm thickness, 1 cm inside its edge, in
// the air; R_WO turns the box (and the hand with it).
struct Pinch {
  std::unique_ptr<World> world;
  Pose X_WH;
};

// Sleeping off unless asked for: the hold tests measure the contact physics' own creep.
WorldSpec GelatinBoxPinchSpec(const Eigen::Quaterniond& R_WO, double sleep_at_rest_s = 0.0) {
  const Task task = ReadTask(kTasks / "level3-009_gelatin_box-task2.json");
  MeshCache meshes;
  WorldSpec spec;
  spec.physics.sleep_at_rest_s = sleep_at_rest_s;
  // Object at 30 cm height; the hand at the task's initial pose relative to it.
  const Pose X_WO(Eigen::Vector3d(0.5, 0.0, 0.3), R_WO);
  spec.object = ObjectFromTask(task, X_WO, meshes);
  HandSpec hand;
  hand.model = testing::GripperPreset("yumi_smart_gripper");
  hand.X_WH = X_WO * Pose::FromTranslation({-0.035, 0.0, -0.00115});
  hand.initial_width_m = 0.035;
  spec.hands.push_back(hand);
  return spec;
}

Pinch PinchGelatinBox(double grip_force_n, const Eigen::Quaterniond& R_WO,
                      double sleep_at_rest_s = 0.0) {
  const WorldSpec spec = GelatinBoxPinchSpec(R_WO, sleep_at_rest_s);
  Pinch p{MakeBulletWorld(spec), spec.hands[0].X_WH};
  p.world->Command(0, {p.X_WH, grip_force_n});
  testing::HoldUntilPadsPress(*p.world, spec.physics.dt_s);
  return p;
}

// Hand pose relative to the object after `seconds`.
Pose HandInObjectAfter(World& world, double seconds) {
  const int steps = static_cast<int>(std::lround(seconds / 0.001));
  for (int i = 0; i < steps; ++i) world.Step();
  return world.object_pose().inverse() * world.hand_pose(0);
}

// Hanging below the fingertips (the approach axis points down): the weight pulls along the pads.
const Eigen::Quaterniond kHanging(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()));
// Lying flat, pinched from above and below: the weight pushes along the closing axis.
const Eigen::Quaterniond kFlat = Eigen::Quaterniond::Identity();
// Standing on its side: the closing axis horizontal, the weight across the pads.
const Eigen::Quaterniond kSideways(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()));

TEST(BulletWorld, GripperHoldsTheGelatinBoxForFiveSeconds) {
  Pinch p = PinchGelatinBox(20.0, kHanging);
  const Pose start = HandInObjectAfter(*p.world, 0.5);  // close and settle
  EXPECT_GT(p.world->finger_width_m(0), 0.025);         // stopped by a 30 mm box, not closed
  const Pose end = HandInObjectAfter(*p.world, 5.0);
  const double slip_mm = (end.translation() - start.translation()).norm() * 1000;
  EXPECT_LT(slip_mm, 1.0) << "slip " << slip_mm << " mm";
  RecordProperty("slip_mm", std::to_string(slip_mm));
  // Both pads press on the box.
  int pad_contacts = 0;
  double force = 0;
  for (const auto& c : p.world->object_contacts()) {
    if (c.b.find("finger") != std::string::npos || c.a.find("finger") != std::string::npos) {
      ++pad_contacts;
      force += c.normal_force_n;
    }
  }
  EXPECT_GE(pad_contacts, 2);
  EXPECT_GT(force, 10.0);
}

// A strategy tells the object's contacts apart by role and link, each normal into the object:
// the left pad (on the hand's −z) pushes along +z, the right one along −z.
TEST(BulletWorld, ObjectTouchesNameTheHandLinkAndPointIntoTheObject) {
  Pinch p = PinchGelatinBox(20.0, kHanging);
  HandInObjectAfter(*p.world, 0.5);
  const Eigen::Vector3d z_W = p.world->hand_pose(0).rotation() * Eigen::Vector3d::UnitZ();
  std::map<HandLink, int> seen;
  for (const ObjectTouch& touch : ObjectTouches(*p.world)) {
    ASSERT_EQ(touch.role, BodyRole::kHand);
    EXPECT_EQ(touch.hand, 0);
    ++seen[touch.link];
    if (touch.link == HandLink::kFingerLeft) {
      EXPECT_GT(touch.normal_W.dot(z_W), 0.9);
    } else if (touch.link == HandLink::kFingerRight) {
      EXPECT_LT(touch.normal_W.dot(z_W), -0.9);
    }
  }
  EXPECT_GT(seen[HandLink::kFingerLeft], 0);
  EXPECT_GT(seen[HandLink::kFingerRight], 0);
}

// With the grasp axis horizontal, friction at the pads carries the whole weight.
TEST(BulletWorld, GripperHoldsTheGelatinBoxSidewaysForFiveSeconds) {
  Pinch p = PinchGelatinBox(20.0, kSideways);
  const Pose start = HandInObjectAfter(*p.world, 0.5);
  const Pose end = HandInObjectAfter(*p.world, 5.0);
  const double slip_mm = (end.translation() - start.translation()).norm() * 1000;
  EXPECT_LT(slip_mm, 1.0) << "slip " << slip_mm << " mm";
  EXPECT_GT(p.world->object_pose().translation().z(), 0.29);  // still in the hand
}

TEST(BulletWorld, TheObjectFallsWhenTheGripOpens) {
  Pinch p = PinchGelatinBox(20.0, kHanging);
  HandInObjectAfter(*p.world, 0.5);
  p.world->Command(0, {p.X_WH, 0.0});
  HandInObjectAfter(*p.world, 0.5);
  // Half a second after opening it has fallen well away (free fall alone would be 1.2 m).
  EXPECT_LT(p.world->object_pose().translation().z(), 0.3 - 0.3);
}

TEST(BulletWorld, SameSpecSameTrajectory) {
  Pinch a = PinchGelatinBox(15.0, kFlat), b = PinchGelatinBox(15.0, kFlat);
  const Pose pa = HandInObjectAfter(*a.world, 1.0), pb = HandInObjectAfter(*b.world, 1.0);
  EXPECT_EQ(pa.translation(), pb.translation());
  EXPECT_EQ(pa.quat_wxyz(), pb.quat_wxyz());
}

// Worlds of one maker share the object's shapes: one after another, side by side, and with another
// object in between, each steps as a world of its own does.
TEST(BulletWorld, WorldsThatShareShapesStepAsTheirOwn) {
  const WorldSpec box = GelatinBoxPinchSpec(kFlat);
  WorldSpec can = box;
  MeshCache meshes;
  can.object = ObjectFromTask(ReadTask(kTasks / "level3-010_potted_meat_can-task4.json"),
                              box.object.X_WO, meshes);
  const auto hand_in_object = [](const std::unique_ptr<World>& world) {
    world->Command(0, {world->hand_pose(0), 15.0});
    return HandInObjectAfter(*world, 0.5);
  };
  const Pose box_alone = hand_in_object(MakeBulletWorld(box));
  const Pose can_alone = hand_in_object(MakeBulletWorld(can));
  const auto make = BulletWorldMaker();
  const auto same = [](const Pose& a, const Pose& b) {
    return a.translation() == b.translation() && a.quat_wxyz() == b.quat_wxyz();
  };
  EXPECT_TRUE(same(hand_in_object(make(box)), box_alone));
  EXPECT_TRUE(same(hand_in_object(make(can)), can_alone));
  EXPECT_TRUE(same(hand_in_object(make(box)), box_alone));
  std::unique_ptr<World> first = make(box), second = make(box);
  first->Command(0, {first->hand_pose(0), 15.0});
  second->Command(0, {second->hand_pose(0), 15.0});
  for (int i = 0; i < 500; ++i) {
    first->Step();
    second->Step();
  }
  for (const auto& world : {std::cref(first), std::cref(second)}) {
    EXPECT_TRUE(same(world.get()->object_pose().inverse() * world.get()->hand_pose(0), box_alone));
  }
}

// Bit for bit where the object and the hand were `steps` steps ago.
bool StandsStill(World& world, int steps) {
  const Pose object = world.object_pose(), hand = world.hand_pose(0);
  for (int i = 0; i < steps; ++i) world.Step();
  return world.object_pose().translation() == object.translation() &&
         world.object_pose().quat_wxyz() == object.quat_wxyz() &&
         world.hand_pose(0).translation() == hand.translation() &&
         world.hand_pose(0).quat_wxyz() == hand.quat_wxyz();
}

TEST(BulletWorld, AGraspAtRestSleepsAndWakesWhenCommanded) {
  Pinch awake = PinchGelatinBox(20.0, kHanging, 0.0),
        sleeping = PinchGelatinBox(20.0, kHanging, 0.5);
  HandInObjectAfter(*awake.world, 1.5);
  HandInObjectAfter(*sleeping.world, 1.5);
  EXPECT_FALSE(StandsStill(*awake.world, 100));  // the contact solver's jitter
  const double asleep_from_s = sleeping.world->time_s();
  EXPECT_TRUE(StandsStill(*sleeping.world, 100));
  EXPECT_NEAR(sleeping.world->time_s(), asleep_from_s + 0.1, 1e-9);  // asleep, time goes on
  // A new command wakes it: the hand carries the box 2 cm up.
  const double z0 = sleeping.world->object_pose().translation().z();
  sleeping.world->Command(0, {Pose::FromTranslation({0, 0, 0.02}) * sleeping.X_WH, 20.0});
  HandInObjectAfter(*sleeping.world, 0.5);
  EXPECT_NEAR(sleeping.world->object_pose().translation().z() - z0, 0.02, 0.001);
}

TEST(BulletWorld, ASlippingGraspNeverSleeps) {
  // 0.2 N of grip cannot carry the 97 g box hanging from the pads: it slides out and falls.
  Pinch p = PinchGelatinBox(0.2, kHanging, 0.5);
  HandInObjectAfter(*p.world, 1.5);
  EXPECT_LT(p.world->object_pose().translation().z(), 0.2);
}

// A world with the gelatin box somewhere and the YuMi hand at X_WH, open; no gravity unless asked.
WorldSpec HandAndBox(const Pose& X_WO, const Pose& X_WH, std::vector<FixtureSpec> fixtures,
                     bool gravity = false) {
  const Task task = ReadTask(kTasks / "level3-009_gelatin_box-task2.json");
  MeshCache meshes;
  WorldSpec spec;
  if (!gravity) spec.physics.gravity_W.setZero();
  spec.object = ObjectFromTask(task, X_WO, meshes);
  HandSpec hand;
  hand.model = testing::GripperPreset("yumi_smart_gripper");
  hand.X_WH = X_WH;
  spec.hands.push_back(hand);
  spec.fixtures = std::move(fixtures);
  return spec;
}

FixtureSpec Wall(double face_x) {
  FixtureSpec wall;
  wall.name = "wall";
  wall.type = "wall";
  wall.size_m = {0.02, 0.4, 0.4};
  wall.X_WF = Pose::FromTranslation({face_x + 0.01, 0, 0.3});
  return wall;
}

TEST(BulletWorld, AHandPushedIntoAWallStopsAndReportsTheForce) {
  // Fingertips (x_H = +1 cm) start 9 cm before the wall; the hand is sent 10 cm into it.
  const Pose X_WH = Pose::FromTranslation({0.5, 0, 0.3});
  auto world = MakeBulletWorld(HandAndBox(Pose::FromTranslation({0, 1, 0.3}), X_WH, {Wall(0.6)}));
  world->Command(0, {Pose::FromTranslation({0.7, 0, 0.3}), 0.0});
  for (int i = 0; i < 1500; ++i) world->Step();
  const double x_then = world->hand_pose(0).translation().x();
  for (int i = 0; i < 500; ++i) world->Step();
  const double x_now = world->hand_pose(0).translation().x();
  EXPECT_NEAR(x_now, 0.59, 0.003);   // fingertips at the wall face
  EXPECT_NEAR(x_now, x_then, 1e-4);  // and stopped there
  const Wrench w = world->wrist_wrench(0);
  EXPECT_NEAR(w.force_W.x(), 40.0, 0.5);  // the YuMi arm's force limit, pushing on
  EXPECT_LT(w.force_W.tail<2>().norm(), 1.0);
  EXPECT_FALSE(world->divergence());
}

TEST(BulletWorld, TheWristFollowsACommandedMotion) {
  const Pose X_WH = Pose::FromTranslation({0.5, 0, 0.3});
  auto world = MakeBulletWorld(HandAndBox(Pose::FromTranslation({0, 1, 0.3}), X_WH, {}));
  // 5 cm along y in 1 s, turning 30 degrees about z, then hold.
  for (int i = 1; i <= 1500; ++i) {
    const double s = std::min(1.0, i / 1000.0);
    world->Command(
        0, {Pose(Eigen::Vector3d(0.5, 0.05 * s, 0.3),
                 Eigen::Quaterniond(Eigen::AngleAxisd(s * M_PI / 6, Eigen::Vector3d::UnitZ()))),
            0.0});
    world->Step();
  }
  const Pose end = world->hand_pose(0);
  EXPECT_NEAR(end.translation().y(), 0.05, 2e-4);
  EXPECT_NEAR(Eigen::AngleAxisd(end.rotation()).angle(), M_PI / 6, 1e-3);
}

TEST(BulletWorld, DeepPenetrationEndsTheSimulationWithItsReason) {
  // The box starts 2 cm deep inside a wall.
  auto world = MakeBulletWorld(HandAndBox(Pose::FromTranslation({0.61, 0, 0.3}),
                                          Pose::FromTranslation({0.3, 0, 0.3}), {Wall(0.6)}));
  world->Step();
  ASSERT_TRUE(world->divergence());
  EXPECT_NE(world->divergence()->find("penetrates"), std::string::npos) << *world->divergence();
  const double t = world->time_s();
  world->Step();  // a diverged world no longer steps
  EXPECT_EQ(world->time_s(), t);
}

TEST(BulletWorld, AnEnergyJumpEndsTheSimulation) {
  WorldSpec spec = HandAndBox(Pose::FromTranslation({0, 1, 0.3}),
                              Pose::FromTranslation({0.3, 0, 0.3}), {}, true);
  spec.physics.max_energy_jump_j = 1e-7;  // a falling 97 g box gains more than that per step
  auto world = MakeBulletWorld(spec);
  for (int i = 0; i < 100 && !world->divergence(); ++i) world->Step();
  ASSERT_TRUE(world->divergence());
  EXPECT_NE(world->divergence()->find("kinetic energy jumped"), std::string::npos)
      << *world->divergence();
}

TEST(BulletWorld, ADivergedWorldDoesNotDisturbAnother) {
  auto alone = PinchGelatinBox(15.0, kFlat);
  const Pose expected = HandInObjectAfter(*alone.world, 0.5);
  auto healthy = PinchGelatinBox(15.0, kFlat);
  auto broken = MakeBulletWorld(HandAndBox(Pose::FromTranslation({0.61, 0, 0.3}),
                                           Pose::FromTranslation({0.3, 0, 0.3}), {Wall(0.6)}));
  for (int i = 0; i < 500; ++i) {
    broken->Step();
    healthy.world->Step();
  }
  EXPECT_TRUE(broken->divergence());
  const Pose got = healthy.world->object_pose().inverse() * healthy.world->hand_pose(0);
  EXPECT_EQ(got.translation(), expected.translation());
}

TEST(BulletWorld, AnUnknownGripperPresetNamesTheField) {
  GripperSpec spec;
  spec.preset = "barrett_hand";
  const std::string message =
      testing::InputErrorOf([&] { fixtures::GripperFromSpec(spec, "scene.json", "grippers[1]"); });
  EXPECT_NE(message.find(
                "scene.json: field 'grippers[1].preset': unknown gripper preset \"barrett_hand\""),
            std::string::npos)
      << message;
}

}  // namespace
}  // namespace ihm::sim
