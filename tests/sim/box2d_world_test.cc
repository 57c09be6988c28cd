#include "sim/box2d/box2d_world.h"

#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "sim/world.h"
#include "tests/support/grippers.h"
#include "tests/support/mesh_shapes.h"

namespace ihm::sim {
namespace {

constexpr double kDt = 0.002;

// A 6 x 8 x 2.8 cm box of 100 g with O at its centre.
ObjectBodySpec Box(const Pose& X_WO) {
  TriangleMesh hull = testing::GridBox(1.0, 1);
  const Eigen::Vector3d size(0.06, 0.08, 0.028);
  for (auto& v : hull.vertices) v = (v - Eigen::Vector3d::Constant(0.5)).cwiseProduct(size);
  ObjectBodySpec o;
  o.hulls_O = {hull};
  o.mass_kg = 0.1;
  o.com_O = Eigen::Vector3d::Zero();
  o.inertia_O = Eigen::Vector3d(size.y() * size.y() + size.z() * size.z(),
                                size.x() * size.x() + size.z() * size.z(),
                                size.x() * size.x() + size.y() * size.y())
                    .asDiagonal() *
                (0.1 / 12);
  o.friction = 0.5;
  o.X_WO = X_WO;
  return o;
}

// The box turned so that its z (the pads' closing axis) lies along the world's y and its y
// points down: the YuMi pinches it across the 2.8 cm, 1 cm inside its -x edge, and the weight
// pulls along the pads. The pads' centre is 2 cm from the centre of mass, across gravity.
const Eigen::Quaterniond kR_WO(Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitX()));
const Pose kX_OH = Pose::FromTranslation({-0.02, 0.0, 0.0});

WorldSpec PinchedBox() {
  WorldSpec spec;
  spec.physics.dt_s = kDt;
  spec.physics.solver_iterations = 10;
  const Pose X_WO({0.5, 0.0, 0.3}, kR_WO);
  spec.object = Box(X_WO);
  HandSpec hand;
  hand.model = testing::GripperPreset("yumi_smart_gripper");
  hand.X_WH = X_WO * kX_OH;
  hand.initial_width_m = 0.032;
  spec.hands.push_back(hand);
  return spec;
}

void StepFor(World& world, double seconds) {
  for (int i = 0; i < std::lround(seconds / kDt); ++i) world.Step();
}

Pose HandInObject(const World& world) { return world.object_pose().inverse() * world.hand_pose(0); }

TEST(Box2dWorld, HoldsAPinchedBoxWithoutSlipAtTheChosenScale) {
  const WorldSpec spec = PinchedBox();
  auto world = MakeBox2dWorld(spec);
  world->Command(0, {spec.hands[0].X_WH, 20.0});
  StepFor(*world, 0.3);
  EXPECT_NEAR(world->finger_width_m(0), 0.028, 1e-6);  // stopped by the box
  const Pose start = HandInObject(*world);
  StepFor(*world, 5.0);
  const double slip_m = (HandInObject(*world).translation() - start.translation()).norm();
  const double turn_rad = HandInObject(*world).rotation().angularDistance(start.rotation());
  EXPECT_LT(slip_m, 1e-4) << "slip " << slip_m * 1000 << " mm in 5 s";
  EXPECT_LT(turn_rad, 1e-3);
  RecordProperty("slip_mm", std::to_string(slip_m * 1000));
  // The two pads are the object's contacts, each pressing with the grip force along ±z of the hand.
  int pads = 0;
  for (const LogContact& c : world->object_contacts()) {
    if (c.a.rfind("hand0/finger", 0) != 0) continue;
    ++pads;
    EXPECT_DOUBLE_EQ(c.normal_force_n, 20.0);
    EXPECT_NEAR(std::abs(c.normal_W.y()), 1.0, 1e-9);  // the closing axis is the world's y
  }
  EXPECT_EQ(pads, 2);
  EXPECT_FALSE(world->divergence());
}

TEST(Box2dWorld, ALooseGripLetsTheBoxPivotAboutTheGraspAxis) {
  // At 1.5 N the pads carry the weight (2 · 0.5 · 1.5 N > 0.98 N) but not its 0.02 N·m torque.
  const WorldSpec spec = PinchedBox();
  auto world = MakeBox2dWorld(spec);
  world->Command(0, {spec.hands[0].X_WH, 20.0});
  StepFor(*world, 0.3);
  const Pose start = HandInObject(*world);
  world->Command(0, {spec.hands[0].X_WH, 1.5});
  StepFor(*world, 3.0);
  const Pose end = HandInObject(*world);
  const Eigen::AngleAxisd turn(start.rotation().inverse() * end.rotation());
  // It swings about z (the plane's normal) towards hanging below the pads, and stops short of it
  // where the weight's torque, 0.02 N·m · cos(turn), falls below the pads' 0.009 N·m (64°); the
  // pads stay near where they were on the box.
  EXPECT_GT(turn.angle(), 40.0 * M_PI / 180);
  EXPECT_LT(turn.angle(), 95.0 * M_PI / 180);
  EXPECT_NEAR(std::abs(turn.axis().z()), 1.0, 1e-6);
  EXPECT_LT((end.translation() - start.translation()).norm(), 0.01);
  // Hand and object stay in their planes: the object did not move along the normal.
  EXPECT_NEAR(world->object_pose().translation().y(), spec.object.X_WO.translation().y(), 1e-12);
}

// The box resting on a table, the hand open and away: the gap Box2D leaves between resting
// polygons is its skin, 2 · b2_polygonRadius less the allowed overlap, in its length units.
double RestingGap(double units_per_metre) {
  WorldSpec spec;
  spec.physics.dt_s = kDt;
  spec.physics.solver_iterations = 10;
  spec.physics.max_penetration_m = 0.05;
  // Lying flat: its 6 cm x-side across the plane's x, its 8 cm y-side up.
  const Pose X_WO({0.5, 0.0, 0.3}, kR_WO);
  spec.object = Box(X_WO);
  HandSpec hand;
  hand.model = testing::GripperPreset("yumi_smart_gripper");
  hand.X_WH = X_WO * Pose::FromTranslation({-0.2, 0.0, 0.0});  // 17 cm beside it, open
  hand.initial_width_m = hand.model.max_width_m;
  spec.hands.push_back(hand);
  FixtureSpec table;
  table.name = "table";
  table.type = "table";
  table.size_m = {0.6, 0.8, 0.04};
  table.X_WF =
      Pose::FromTranslation({0.5, 0.0, 0.3 - 0.04 - 0.02});  // top 4 cm below the box's bottom
  spec.fixtures.push_back(table);
  auto world = MakeBox2dWorld(spec, units_per_metre);
  world->Command(0, {hand.X_WH, 0.0});
  StepFor(*world, 1.0);
  EXPECT_FALSE(world->divergence());
  const double bottom = world->object_pose().translation().z() - 0.04;
  return bottom - 0.26;
}

TEST(Box2dWorld, ScaledLengthsShrinkTheContactSkinToATenthOfAMillimetre) {
  const double gap_scaled = RestingGap(kBox2dUnitsPerMetre);
  const double gap_metres = RestingGap(1.0);
  RecordProperty("gap_scaled_mm", std::to_string(gap_scaled * 1000));
  RecordProperty("gap_unscaled_mm", std::to_string(gap_metres * 1000));
  EXPECT_GT(gap_scaled, -1e-4);  // no penetration beyond a tenth of a millimetre
  EXPECT_LT(gap_scaled, 2e-4);
  EXPECT_GT(gap_metres, 5e-3);  // in metres the box floats on a centimetre of skin
}

TEST(Box2dWorld, SolidsBesideEachOtherAlongTheNormalDoNotMeet) {
  WorldSpec spec = PinchedBox();
  // Two walls below the box: one spanning the plane, one 5 cm behind it (the box is 2.8 cm deep).
  for (double y : {0.0, 0.05}) {
    FixtureSpec wall;
    wall.name = y == 0.0 ? "across" : "behind";
    wall.type = "table";
    wall.size_m = {0.2, 0.02, 0.02};
    wall.X_WF = Pose::FromTranslation({0.5, y, 0.3 - 0.045});
    spec.fixtures.push_back(wall);
  }
  spec.fixtures[0].X_WF = Pose::FromTranslation({0.5, 0.0, 0.3 - 0.06});
  auto world = MakeBox2dWorld(spec);
  world->Command(0, {spec.hands[0].X_WH, 0.0});  // let it fall
  StepFor(*world, 1.0);
  bool touched_across = false, touched_behind = false;
  for (const LogContact& c : world->object_contacts()) {
    touched_across |= c.a == "across" || c.b == "across";
    touched_behind |= c.a == "behind" || c.b == "behind";
  }
  EXPECT_TRUE(touched_across);
  EXPECT_FALSE(touched_behind);
}

TEST(Box2dWorld, ANonFiniteCommandEndsTheTrialInsteadOfReachingBox2d) {
  const WorldSpec spec = PinchedBox();
  auto world = MakeBox2dWorld(spec);
  Pose bad = spec.hands[0].X_WH;
  bad = Pose(Eigen::Vector3d(std::nan(""), 0.0, 0.0), bad.rotation());
  world->Command(0, {bad, 20.0});
  world->Step();
  ASSERT_TRUE(world->divergence());
  EXPECT_NE(world->divergence()->find("non-finite"), std::string::npos) << *world->divergence();
  EXPECT_TRUE(world->object_pose().translation().allFinite());
}

TEST(Box2dWorld, NeedsAHorizontalClosingAxis) {
  WorldSpec spec = PinchedBox();
  spec.hands[0].X_WH = Pose::FromTranslation({0.5, 0, 0.3});  // closing axis vertical
  spec.object.X_WO = spec.hands[0].X_WH * kX_OH.inverse();
  EXPECT_THROW(MakeBox2dWorld(spec), std::invalid_argument);
}

TEST(Box2dWorld, ReportsItsBodiesAndPosesAsTheBulletWorldDoes) {
  const WorldSpec spec = PinchedBox();
  auto world = MakeBox2dWorld(spec);
  const auto bodies = world->bodies();
  ASSERT_EQ(bodies.size(), 4u);
  EXPECT_EQ(bodies[0].name, "object");
  EXPECT_EQ(bodies[1].name, "hand0/palm");
  const auto poses = world->body_poses();
  EXPECT_TRUE(poses.at("object").IsApprox(spec.object.X_WO, 1e-6));
  EXPECT_TRUE(poses.at("hand0/palm").IsApprox(spec.hands[0].X_WH, 1e-6));
  EXPECT_TRUE(poses.at("hand0/finger_right")
                  .IsApprox(spec.hands[0].X_WH * X_HFinger(spec.hands[0].model, 1, 0.032), 1e-6));
  // The teleport the rule checker must catch moves the object at once.
  const Pose moved = spec.object.X_WO * Pose::FromTranslation({0.01, 0.02, 0.0});
  world->TeleportObject(moved);
  EXPECT_TRUE(world->object_pose().IsApprox(moved, 1e-6));
}

}  // namespace
}  // namespace ihm::sim
