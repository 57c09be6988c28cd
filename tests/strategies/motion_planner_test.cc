#include "strategies/motion_planner.h"

#include <gtest/gtest.h>

namespace ihm::strategies {
namespace {

Box BoxAt(const Eigen::Vector3d& centre, const Eigen::Vector3d& size) {
  return {Pose::FromTranslation(centre), size};
}

TEST(MotionPlanner, BoxesOverlapBySeparatingAxes) {
  const Box a = BoxAt({0, 0, 0}, {0.1, 0.1, 0.1});
  EXPECT_TRUE(BoxesOverlap(a, BoxAt({0.09, 0, 0}, {0.1, 0.1, 0.1}), 0.0));
  EXPECT_FALSE(BoxesOverlap(a, BoxAt({0.11, 0, 0}, {0.1, 0.1, 0.1}), 0.0));
  EXPECT_TRUE(BoxesOverlap(a, BoxAt({0.11, 0, 0}, {0.1, 0.1, 0.1}), 0.02));  // within the clearance
  // Turned 45° about z, its corner reaches 0.0707 from its centre: it touches a box 0.12 away.
  const Box turned{Pose(Eigen::Vector3d(0.12, 0, 0),
                        Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitZ()))),
                   {0.1, 0.1, 0.1}};
  EXPECT_TRUE(BoxesOverlap(a, turned, 0.0));
  const Box far_turned{Pose(Eigen::Vector3d(0.125, 0, 0), turned.X_FB.rotation()), {0.1, 0.1, 0.1}};
  EXPECT_FALSE(BoxesOverlap(a, far_turned, 0.0));
}

struct WallScene {
  std::vector<Box> load_H = {BoxAt({-0.03, 0, 0}, {0.04, 0.05, 0.08}),
                             BoxAt({0.03, 0, 0}, {0.06, 0.04, 0.04})};
  std::vector<Box> obstacles = {
      BoxAt({0.5, 0, 0.2}, {0.04, 0.6, 0.4}),     // a wall between start and goal
      BoxAt({0.5, 0, -0.01}, {2.0, 2.0, 0.02})};  // and the floor
  Pose start = Pose::FromTranslation({0.3, 0.0, 0.15});
  Pose goal = Pose(Eigen::Vector3d(0.7, 0.05, 0.12),
                   Eigen::Quaterniond(Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitZ())));
};

TEST(MotionPlanner, APathAroundAWallIsCollisionFreeWhenReplayed) {
  const WallScene scene;
  MotionPlanOptions options;
  options.seed = 7;
  const MotionPlan plan =
      PlanHandMotion(scene.start, scene.goal, scene.load_H, scene.obstacles, options);
  ASSERT_TRUE(plan.solved) << plan.why;
  ASSERT_GE(plan.waypoints_WH.size(), 3u);  // the straight line goes through the wall
  EXPECT_FALSE(MotionClear(scene.start, scene.goal, scene.load_H, scene.obstacles, options));
  EXPECT_TRUE(plan.waypoints_WH.front().IsApprox(scene.start));
  EXPECT_TRUE(plan.waypoints_WH.back().IsApprox(scene.goal));
  // Replayed at 1 mm steps, with no clearance taken off: never inside the wall or the floor.
  MotionPlanOptions replay = options;
  replay.check_step_m = 0.001;
  for (std::size_t i = 0; i + 1 < plan.waypoints_WH.size(); ++i) {
    EXPECT_TRUE(MotionClear(plan.waypoints_WH[i], plan.waypoints_WH[i + 1], scene.load_H,
                            scene.obstacles, replay))
        << i;
  }
}

TEST(MotionPlanner, TheSameSeedGivesTheSamePathWhateverWasPlannedBefore) {
  const WallScene scene;
  MotionPlanOptions options;
  options.seed = 11;
  const MotionPlan first =
      PlanHandMotion(scene.start, scene.goal, scene.load_H, scene.obstacles, options);
  MotionPlanOptions other = options;
  other.seed = 12;
  PlanHandMotion(scene.start, scene.goal, scene.load_H, scene.obstacles, other);
  const MotionPlan again =
      PlanHandMotion(scene.start, scene.goal, scene.load_H, scene.obstacles, options);
  ASSERT_TRUE(first.solved && again.solved) << first.why << again.why;
  EXPECT_EQ(first.iterations, again.iterations);

  ASSERT_EQ(first.waypoints_WH.size(), again.waypoints_WH.size());
  for (std::size_t i = 0; i < first.waypoints_WH.size(); ++i) {
    EXPECT_TRUE(first.waypoints_WH[i].IsApprox(again.waypoints_WH[i], 1e-12)) << i;
  }
}

TEST(MotionPlanner, AGoalInsideAnObstacleHasNoPlanAndSaysWhy) {
  const WallScene scene;
  const MotionPlan plan = PlanHandMotion(scene.start, Pose::FromTranslation({0.5, 0.0, 0.2}),
                                         scene.load_H, scene.obstacles, MotionPlanOptions{});
  EXPECT_FALSE(plan.solved);
  EXPECT_NE(plan.why.find("goal"), std::string::npos) << plan.why;
}

}  // namespace
}  // namespace ihm::strategies
