// Every object of the paper's tasks, held in the air for 5 s by the smallest shipped gripper
// whose stroke takes it, at that gripper's preset force, in the best antipodal grasp the sampler
// finds: the hand must not slip more than 1 mm relative to the object.
#include <filesystem>
#include <map>
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "core/task.h"
#include "planning/antipodal_grasps.h"
#include "sim/bullet/bullet_world.h"
#include "sim/object_spec.h"
#include "tests/support/hold_until_pressed.h"

namespace ihm::sim {
namespace {

namespace fs = std::filesystem;
const fs::path kTasks = fs::path(IHM_SOURCE_ROOT) / "scenes" / "tasks" / "paper";

class PaperObjectHold : public ::testing::TestWithParam<const char*> {};

TEST_P(PaperObjectHold, SlipsLessThanOneMillimetreInFiveSeconds) {
  const Task task = ReadTask(kTasks / (std::string(GetParam()) + ".json"));
  MeshCache meshes;
  const TriangleMesh mesh_O =
      Transformed(*meshes.Get(task.mesh_path()), task.object.X_MO.inverse());
  const Eigen::Vector3d com_O = VolumeCentroid(mesh_O);
  const auto found =
      planning::GraspsForSmallestGripper(mesh_O, com_O, fixtures::GripperPresetNames());
  const fixtures::GripperModel& gripper = found.gripper;
  std::optional<planning::AntipodalGrasp> grasp;
  if (!found.grasps.empty()) grasp = found.grasps.front();
  ASSERT_TRUE(grasp) << "no antipodal grasp for " << task.object.id;

  WorldSpec spec;
  spec.physics.sleep_at_rest_s = 0.0;  // the contact physics' own creep, every step integrated
  const Pose X_WO = Pose::FromTranslation({0.5, 0.0, 0.4});
  spec.object = ObjectFromTask(task, X_WO, meshes);
  HandSpec hand;
  // The preset's real finger drive: the object is held where it was placed until the pads press
  // (as the trial's setup does). Capping each finger at half the drive's speed instead of the
  // pads' rate left the fork's handle on one point of a pad, turning 2.4 degrees in the 5 s.
  hand.model = gripper;
  hand.X_WH = X_WO * grasp->X_OH;
  // Open just wider than the collision hulls across the pads, as the trial runner does.
  double lo = 1e9, hi = -1e9;
  const Eigen::Vector3d z_O = grasp->X_OH.rotation() * Eigen::Vector3d::UnitZ();
  for (const auto& hull : spec.object.hulls_O) {
    for (const auto& v : hull.vertices)
      lo = std::min(lo, v.dot(z_O)), hi = std::max(hi, v.dot(z_O));
  }
  hand.initial_width_m = std::min(gripper.max_width_m, hi - lo + 0.004);
  spec.hands.push_back(hand);
  auto world = MakeBulletWorld(spec);
  world->Command(0, {hand.X_WH, gripper.max_force_n});
  testing::HoldUntilPadsPress(*world, spec.physics.dt_s);
  auto run = [&](double seconds) {
    for (int i = 0; i < static_cast<int>(std::lround(seconds / spec.physics.dt_s)); ++i)
      world->Step();
    return world->object_pose().inverse() * world->hand_pose(0);
  };
  const Pose start = run(0.5);
  const Pose end = run(5.0);
  ASSERT_FALSE(world->divergence()) << *world->divergence();
  const double slip_mm = (end.translation() - start.translation()).norm() * 1000;
  const double turn_deg =
      Eigen::AngleAxisd(start.rotation().inverse() * end.rotation()).angle() * 180 / M_PI;
  RecordProperty("slip_mm", std::to_string(slip_mm));
  std::printf(
      "%-28s %-20s width %5.1f mm, off-centre %4.1f mm, patch %4.1f mm: slip %.3f mm, %.3f deg\n",
      task.object.id.c_str(), gripper.preset.c_str(), grasp->width_m * 1000,
      grasp->com_distance_m * 1000, grasp->contact_patch_m * 1000, slip_mm, turn_deg);
  EXPECT_LT(slip_mm, 1.0);
  EXPECT_LT(turn_deg, 2.0) << "R-hold would flag this hold";
  EXPECT_GT(world->object_pose().translation().z(), 0.3);  // still in the hand
  // However many hull pieces a pad lies on, the pair's manifold holds at most four points.
  std::map<std::pair<std::string, std::string>, int> points_per_pair;
  for (const LogContact& c : world->object_contacts()) ++points_per_pair[{c.a, c.b}];
  for (const auto& [pair, points] : points_per_pair)
    EXPECT_LE(points, 4) << pair.first << " – " << pair.second;
}

INSTANTIATE_TEST_SUITE_P(
    Paper, PaperObjectHold,
    ::testing::Values("level1-007_tuna_fish_can-i1-d1", "level1-009_gelatin_box-i1-d1",
                      "level1-011_banana-i1-d1", "level1-013_apple-i1-d1",
                      "level1-017_orange-i1-d1", "level1-030_fork-i1-d1",
                      "level1-033_spatula-i1-d1", "level1-043_phillips_screwdriver-i1-d1",
                      "level1-072-a_toy_airplane-i1-d1", "level1-073-a_lego_duplo-i1-d1",
                      "level3-003_cracker_box-task1", "level3-010_potted_meat_can-task4"));

}  // namespace
}  // namespace ihm::sim
