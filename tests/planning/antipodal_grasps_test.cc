#include "planning/antipodal_grasps.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "core/mesh_io.h"
#include "tests/support/grippers.h"
#include "tests/support/mesh_shapes.h"

namespace ihm::planning {
namespace {

fixtures::GripperModel Yumi() { return testing::GripperPreset("yumi_smart_gripper"); }

TEST(AntipodalGrasps, ACubeIsGraspedAcrossOppositeFaces) {
  const TriangleMesh cube = testing::GridBox(0.03, 6);  // [0, 3 cm]^3
  const Eigen::Vector3d centre(0.015, 0.015, 0.015);
  const auto grasps = SampleAntipodalGrasps(cube, centre, Yumi());
  ASSERT_GT(grasps.size(), 10u);
  for (const auto& g : grasps) {
    EXPECT_NEAR(g.width_m, 0.03, 1e-9);
    EXPECT_NEAR(g.alignment, 1.0, 1e-9);
    // The hand's z axis runs from finger 0's contact to finger 1's, through the hand origin.
    const Eigen::Vector3d z = g.X_OH.rotation() * Eigen::Vector3d::UnitZ();
    EXPECT_NEAR((g.contact_O[1] - g.contact_O[0]).normalized().dot(z), 1.0, 1e-9);
    EXPECT_LT((0.5 * (g.contact_O[0] + g.contact_O[1]) - g.X_OH.translation()).norm(), 1e-12);
    EXPECT_TRUE(HandClearsObject(cube, Yumi(), g.X_OH, g.width_m));
  }
  EXPECT_LT(grasps.front().com_distance_m, 0.005);  // best first: through the middle
}

TEST(AntipodalGrasps, NothingWiderThanTheStroke) {
  const TriangleMesh cube = testing::GridBox(0.06, 4);  // 6 cm: the YuMi opens to 5 cm
  EXPECT_TRUE(SampleAntipodalGrasps(cube, Eigen::Vector3d::Constant(0.03), Yumi()).empty());
}

TEST(AntipodalGrasps, APalmInsideTheObjectCollides) {
  const TriangleMesh cube = testing::GridBox(0.03, 6);
  // Hand origin at the centre, approaching along +x: the palm sits 2.5–6.5 cm behind the pads,
  // outside the cube; pushed 4 cm further in, it is inside it.
  const Pose outside(Eigen::Vector3d(0.015, 0.015, 0.015), Eigen::Quaterniond::Identity());
  const Pose inside(Eigen::Vector3d(0.05, 0.015, 0.015), Eigen::Quaterniond::Identity());
  EXPECT_TRUE(HandClearsObject(cube, Yumi(), outside, 0.03));
  EXPECT_FALSE(HandClearsObject(cube, Yumi(), inside, 0.03));
  // Closed narrower than the cube, the pads are inside it.
  EXPECT_FALSE(HandClearsObject(cube, Yumi(), outside, 0.02));
}

// A part of the object behind the contact plane but within the fingers' stroke: the closed pads
// clear it, the fingers closing from the open stroke would not (the trial's setup opens past it).
TEST(AntipodalGrasps, APartInTheFingersStrokeCollides) {
  TriangleMesh mesh = testing::GridBox(0.02, 4);  // [0, 2 cm]^3, grasped across z at its centre
  const Pose X_OH(Eigen::Vector3d(0.01, 0.01, 0.01), Eigen::Quaterniond::Identity());
  EXPECT_TRUE(HandClearsObject(mesh, Yumi(), X_OH, 0.02));
  // A 5 mm cube 8–13 mm beyond the right pad's contact plane (its pad is 6 mm thick, the open
  // stroke reaches 25 mm from the axis), 2–2.5 cm behind the fingertips.
  TriangleMesh part = testing::GridBox(0.005, 2);
  const int offset = static_cast<int>(mesh.vertices.size());
  for (const auto& v : part.vertices)
    mesh.vertices.push_back(v + Eigen::Vector3d(-0.01, 0.0075, 0.028));
  for (const auto& f : part.faces)
    mesh.faces.push_back({f[0] + offset, f[1] + offset, f[2] + offset});
  EXPECT_FALSE(HandClearsObject(mesh, Yumi(), X_OH, 0.02));
  // Beyond the open fingers' outer faces (31 mm from the axis) it is out of their way.
  for (int k = offset; k < static_cast<int>(mesh.vertices.size()); ++k)
    mesh.vertices[k].z() += 0.015;
  EXPECT_TRUE(HandClearsObject(mesh, Yumi(), X_OH, 0.02));
}

// The trial's setup opens the hand over the collision hulls too, which stand up to 3 mm off the
// scan, also beside the pads: with that margin every sampled grasp of the toy airplane opens
// within the YuMi's stroke over its 1,184 hulls; without it some need more than the stroke.
TEST(AntipodalGrasps, TheOpeningOverTheHullsFitsTheStroke) {
  const std::filesystem::path folder =
      std::filesystem::path(IHM_SOURCE_ROOT) / "data/ycb/072-a_toy_airplane";
  const TriangleMesh mesh = LoadMesh(folder / "textured.obj");
  std::vector<Eigen::Vector3d> hull_points;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    if (entry.path().filename().string().rfind("collision_ihm_", 0) != 0) continue;
    const TriangleMesh hull = LoadMesh(entry.path());
    hull_points.insert(hull_points.end(), hull.vertices.begin(), hull.vertices.end());
  }
  ASSERT_GT(hull_points.size(), 1000u);
  auto widest_opening_m = [&](double standoff_m) {
    GraspSamplingOptions options;
    options.hull_standoff_m = standoff_m;
    double widest = 0.0;
    for (const auto& g : SampleAntipodalGrasps(mesh, VolumeCentroid(mesh), Yumi(), options)) {
      widest = std::max(widest, OpeningWidth(hull_points, Yumi(), g.X_OH));
    }
    return widest;
  };
  EXPECT_LE(widest_opening_m(GraspSamplingOptions{}.hull_standoff_m), Yumi().max_width_m);
  EXPECT_GT(widest_opening_m(0.0), Yumi().max_width_m);
}

TEST(AntipodalGrasps, SameSeedSameGrasps) {
  const TriangleMesh mesh =
      LoadMesh(std::filesystem::path(IHM_SOURCE_ROOT) / "data/ycb/009_gelatin_box/textured.obj");
  const Eigen::Vector3d com = VolumeCentroid(mesh);
  GraspSamplingOptions options;
  options.surface_samples = 150;
  const auto a = SampleAntipodalGrasps(mesh, com, Yumi(), options),
             b = SampleAntipodalGrasps(mesh, com, Yumi(), options);
  ASSERT_FALSE(a.empty());
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].contact_O[0], b[i].contact_O[0]);
  // The gelatin box (89 × 73 × 28 mm) only fits the 5 cm stroke across its thickness.
  for (const auto& g : a) EXPECT_LT(g.width_m, 0.035);
}

// The gelatin box in the YuMi's 20 N: at its own 97 g every grasp holds; made to weigh 1 kg, only
// those near enough the centre of mass for the pads' friction to carry its torque, and at 1.5 kg
// none (its weight alone needs 1.5 × 14.7 N of the pads' 20 N).
TEST(AntipodalGrasps, WithAMassOnlyGraspsWhoseGripHoldsIt) {
  const TriangleMesh mesh =
      LoadMesh(std::filesystem::path(IHM_SOURCE_ROOT) / "data/ycb/009_gelatin_box/textured.obj");
  const Eigen::Vector3d com = VolumeCentroid(mesh);
  GraspSamplingOptions any, own, heavy, too_heavy;
  any.surface_samples = own.surface_samples = heavy.surface_samples = too_heavy.surface_samples =
      400;
  own.mass_kg = 0.097;
  heavy.mass_kg = 1.0;
  too_heavy.mass_kg = 1.5;
  const auto all = SampleAntipodalGrasps(mesh, com, Yumi(), any);
  ASSERT_GT(all.size(), 10u);
  EXPECT_EQ(SampleAntipodalGrasps(mesh, com, Yumi(), own).size(), all.size());
  const auto held = SampleAntipodalGrasps(mesh, com, Yumi(), heavy);
  ASSERT_FALSE(held.empty());
  EXPECT_LT(held.size(), all.size());
  for (const auto& g : held) {
    // The weight's torque about the contact line within the pads' friction at the patch corners.
    EXPECT_LE(1.0 * 9.81 * g.com_distance_m, 2 * 0.5 * Yumi().max_force_n * g.twist_radius_m);
  }
  EXPECT_FALSE(GripHoldsWeight(all.back(), Yumi(), heavy));  // the worst: farthest from the centre
  EXPECT_TRUE(SampleAntipodalGrasps(mesh, com, Yumi(), too_heavy).empty());
}

}  // namespace
}  // namespace ihm::planning
