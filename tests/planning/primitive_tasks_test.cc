#include "planning/primitive_tasks.h"

#include <gtest/gtest.h>

#include "tests/support/grippers.h"
#include "tests/support/mesh_shapes.h"

namespace ihm::planning {
namespace {

fixtures::GripperModel Yumi() { return testing::GripperPreset("yumi_smart_gripper"); }

// A 3 × 4 × 8 cm box: the YuMi (50 mm) pinches it across 3 or 4 cm, never across 8.
TriangleMesh Box() {
  TriangleMesh box = testing::GridBox(1.0, 8);
  for (auto& v : box.vertices) v = v.cwiseProduct(Eigen::Vector3d(0.03, 0.04, 0.08));
  return box;
}

struct Fixture {
  TriangleMesh mesh = Box();
  Eigen::Vector3d com = Eigen::Vector3d(0.015, 0.02, 0.04);
  std::vector<AntipodalGrasp> grasps = SampleAntipodalGrasps(mesh, com, Yumi());
  std::optional<PrimitiveGrasps> Make(PrimitiveKind kind, double amount) const {
    return MakePrimitive(mesh, com, Yumi(), grasps, {kind, amount});
  }
};

Eigen::Vector3d Z(const Pose& X) { return X.rotation() * Eigen::Vector3d::UnitZ(); }

TEST(PrimitiveTasks, APivotTurnsTheHandAboutItsClosingAxisAndKeepsTheContacts) {
  const Fixture f;
  const auto pivot = f.Make(PrimitiveKind::kPivot, 60.0);
  ASSERT_TRUE(pivot);
  const Eigen::AngleAxisd turn(pivot->initial.X_OH.rotation().inverse() *
                               pivot->desired.X_OH.rotation());
  EXPECT_NEAR(turn.angle(), M_PI / 3, 1e-9);
  EXPECT_NEAR(std::abs(turn.axis().z()), 1.0, 1e-9);
  for (int k = 0; k < 2; ++k)
    EXPECT_LT((pivot->desired.contact_O[k] - pivot->initial.contact_O[k]).norm(), 1e-3);
}

TEST(PrimitiveTasks, ASlideMovesTheContactsAlongThePads) {
  const Fixture f;
  const auto slide = f.Make(PrimitiveKind::kSlide, 0.02);
  ASSERT_TRUE(slide);
  EXPECT_TRUE(slide->desired.X_OH.rotation().isApprox(slide->initial.X_OH.rotation(), 1e-12));
  for (int k = 0; k < 2; ++k)
    EXPECT_NEAR((slide->desired.contact_O[k] - slide->initial.contact_O[k]).norm(), 0.02, 1e-6);
  EXPECT_TRUE(HandClearsObject(f.mesh, Yumi(), slide->desired.X_OH, slide->desired.width_m));
}

TEST(PrimitiveTasks, APushableSlideLeavesTheObjectReachingPastTheHand) {
  const Fixture f;
  for (const double d : {0.01, 0.02, 0.03}) {
    const auto slide =
        MakePrimitive(f.mesh, f.com, Yumi(), f.grasps, {PrimitiveKind::kSlide, d}, {}, true);
    ASSERT_TRUE(slide) << d;
    const Eigen::Vector3d along_H =
        slide->initial.X_OH.inverse().rotation() *
        (slide->desired.X_OH.translation() - slide->initial.X_OH.translation()) / d;
    EXPECT_TRUE(LeavesRoomToPush(f.mesh, Yumi(), slide->initial, along_H, d)) << d;
    // Independently: the box's corners past the YuMi's fingertips, palm and fingers that way.
    double object = -1.0, hand = fixtures::HandReachAlong(Yumi(), slide->initial.width_m, along_H);
    for (const auto& v : f.mesh.vertices)
      object = std::max(object, (slide->initial.X_OH.inverse() * v).dot(along_H));
    EXPECT_GE(object - hand, d + 0.005) << d;
  }
  // The box is 8 cm long: no grasp leaves room to push it 8 cm, though a slide along the pads may
  // exist.
  EXPECT_FALSE(
      MakePrimitive(f.mesh, f.com, Yumi(), f.grasps, {PrimitiveKind::kSlide, 0.08}, {}, true));
}

TEST(PrimitiveTasks, FlipsSwapTheFingersOrTurnToAnotherFacePair) {
  const Fixture f;
  const auto half = f.Make(PrimitiveKind::kFlip, 180.0);
  ASSERT_TRUE(half);
  EXPECT_NEAR(Z(half->desired.X_OH).dot(Z(half->initial.X_OH)), -1.0, 1e-9);
  EXPECT_LT((half->desired.contact_O[0] - half->initial.contact_O[1]).norm(), 1e-6);
  const auto quarter = f.Make(PrimitiveKind::kFlip, 90.0);
  ASSERT_TRUE(quarter);
  EXPECT_LT(std::abs(Z(quarter->desired.X_OH).dot(Z(quarter->initial.X_OH))),
            std::sin(20.0 * M_PI / 180));
  EXPECT_LT(quarter->desired.width_m, 0.05);
}

TEST(PrimitiveTasks, AChangeNoGraspAllowsIsNone) {
  const Fixture f;
  EXPECT_FALSE(f.Make(PrimitiveKind::kSlide, 0.10));  // 10 cm off an 8 cm box
}

TEST(PrimitiveTasks, NamesSayTheChange) {
  EXPECT_EQ((Primitive{PrimitiveKind::kPivot, 30}).name(), "pivot-30");
  EXPECT_EQ((Primitive{PrimitiveKind::kSlide, 0.05}).name(), "slide-0.05");
  EXPECT_EQ(DefaultPrimitives().size(), 10u);
}

}  // namespace
}  // namespace ihm::planning
