#include "strategies/auto_strategy.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "sim/bullet/bullet_world.h"
#include "strategies/dmg_strategy.h"
#include "tests/support/protocol_record.h"
#include "tests/support/scenes.h"
#include "trial/protocol.h"

namespace ihm::strategies {
namespace {

namespace fs = std::filesystem;
const fs::path kRoot = IHM_SOURCE_ROOT;

TrialRecord RunAuto(AutoStrategy& strategy, const Task& task, const Scene& scene) {
  trial::TrialOptions options;
  options.log_file = fs::temp_directory_path() / "ihm_auto.jsonl";
  options.initial_hold_s =
      0.5;  // the choice is made after the initial hold; the rest is not under test
  options.final_hold_s = 0.5;
  MeshCache meshes;
  return testing::RunProtocolRecord(task, scene, strategy, {}, sim::MakeBulletWorld, options,
                                    meshes);
}

TrialRecord RunAuto(AutoStrategy& strategy, const Task& task, const std::string& scene) {
  return RunAuto(strategy, task, ReadScene(kRoot / "scenes" / scene));
}

// `task` relative to scenes/tasks.
TrialRecord RunAuto(AutoStrategy& strategy, const std::string& task, const std::string& scene) {
  return RunAuto(strategy, ReadTask(kRoot / "scenes" / "tasks" / task), scene);
}

// The same on an idealised robot: no speed, reach or finger drive limits.
TrialRecord RunAutoIdealised(AutoStrategy& strategy, const std::string& task,
                             const std::string& scene) {
  Scene ideal = ReadScene(kRoot / "scenes" / scene);
  ideal.limits = HardwareLimits::kNone;
  return RunAuto(strategy, ReadTask(kRoot / "scenes" / "tasks" / task), ideal);
}

TEST(AutoStrategy, PicksTheStrategyThatCanAttemptTheChange) {
  // A turn of 5°: too small to toss, pivoted.
  Task small =
      ReadTask(kRoot / "scenes" / "tasks" / "primitives" / "009_gelatin_box-pivot-30.json");
  small.desired.X_OH =
      *small.initial.X_OH *
      Pose(Eigen::Vector3d::Zero(),
           Eigen::Quaterniond(Eigen::AngleAxisd(5 * M_PI / 180, Eigen::Vector3d::UnitZ())));
  AutoStrategy turn;
  RunAuto(turn, small, "open_air.json");
  ASSERT_NE(turn.chosen(), nullptr);
  EXPECT_EQ(turn.chosen()->name(), "pivot");

  // A slide under a ledge 45 cm over the box: no room to throw, pushed.
  const Scene scene =
      testing::WithLedgeOver(ReadScene(kRoot / "scenes" / "table_edge_franka.json"), 0.45, 0.3);
  AutoStrategy slide;
  const TrialRecord r = RunAuto(
      slide,
      ReadTask(kRoot / "scenes" / "tasks" / "primitives" / "003_cracker_box-slide-0.04.json"),
      scene);
  ASSERT_NE(slide.chosen(), nullptr) << r.cause;
  EXPECT_EQ(slide.chosen()->name(), "push");
}

// On an idealised robot, auto gives the task in the scene to toss's regrasp in flight.
void ExpectRegraspedInFlight(const char* task, const char* scene) {
  AutoStrategy strategy;
  const TrialRecord r = RunAutoIdealised(strategy, task, scene);
  ASSERT_NE(strategy.chosen(), nullptr) << r.cause;
  EXPECT_EQ(strategy.chosen()->name(), "toss");
  EXPECT_EQ(r.extra["strategy_report"]["report"]["regrasp"], true) << r.extra.dump();
}

// The banana's slide, which push makes barely half way (its widening cross-section catches the
// loosened pads), goes to toss's regrasp in flight first.
TEST(AutoStrategy, OnAnIdealisedRobotRegraspsASlideInFlight) {
  ExpectRegraspedInFlight("primitives/011_banana-slide-0.02.json", "table_edge.json");
}

// On an idealised robot a turn about the grasp axis goes to toss's spin before pivot: gravity
// pivoting misses a quarter turn by over a centimetre, and drops light, long objects at 60°.
TEST(AutoStrategy, OnAnIdealisedRobotSpinsATurnInsteadOfPivotingIt) {
  AutoStrategy quarter;
  const TrialRecord r =
      RunAutoIdealised(quarter, "primitives/009_gelatin_box-pivot-90.json", "open_air.json");
  ASSERT_NE(quarter.chosen(), nullptr) << r.cause;
  EXPECT_EQ(quarter.chosen()->name(), "toss");
  EXPECT_EQ(r.extra["strategy_report"]["report"]["regrasp"], false) << r.extra.dump();  // a spin

  AutoStrategy sixty;
  RunAutoIdealised(sixty, "primitives/009_gelatin_box-pivot-60.json", "open_air.json");
  ASSERT_NE(sixty.chosen(), nullptr);
  EXPECT_EQ(sixty.chosen()->name(), "toss");
}

// Within the hardware's limits a turn is pivoted, even where a Franka could spin it: toss's
// spins catch it within 4 % of the turn, gravity pivoting within 2 %.
TEST(AutoStrategy, WithinTheHardwaresLimitsPivotsATurnBeforeTossingIt) {
  AutoStrategy thirty;
  const TrialRecord r =
      RunAuto(thirty, "primitives/003_cracker_box-pivot-30.json", "open_air_franka.json");
  ASSERT_NE(thirty.chosen(), nullptr) << r.cause;
  EXPECT_EQ(thirty.chosen()->name(), "pivot");
}

// Within the hardware's limits a flip in open air is infeasible for auto: no pivot or push does
// it, and toss's regrasp in flight needs longer in the air than a YuMi's arm can throw.
TEST(AutoStrategy, WithinTheHardwaresLimitsAFlipInOpenAirIsInfeasibleAndSaysWhy) {
  AutoStrategy flip;
  const TrialRecord r = RunAuto(flip, "primitives/009_gelatin_box-flip-180.json", "open_air.json");
  EXPECT_EQ(flip.chosen(), nullptr);
  ASSERT_TRUE(r.outcome);
  EXPECT_EQ(*r.outcome, Outcome::kInfeasible);
  EXPECT_NE(r.cause.find("toss: "), std::string::npos) << r.cause;
  EXPECT_NE(r.cause.find("yumi_irb14000 arm"), std::string::npos) << r.cause;
}

// The paper's spatula task turns and slides the grasp: no pivot or push does both, and its regrasp
// in flight would take over a second in the air; the manipulation graph's sequence of pivots and
// pushes does it.
TEST(AutoStrategy, ComposesASequenceWhenNoSingleStrategyWill) {
  AutoStrategy level3;
  const TrialRecord r = RunAuto(level3, "paper/level3-033_spatula-task2.json", "table_edge.json");
  ASSERT_NE(level3.chosen(), nullptr) << r.cause;
  EXPECT_EQ(level3.chosen()->name(), "dmg");
  EXPECT_EQ(r.extra["strategy_report"]["chosen"], "dmg");
  EXPECT_GE(r.extra["strategy_report"]["report"]["executed"].size(), 3u) << r.extra.dump();
  ASSERT_TRUE(r.times.offline_s);
  EXPECT_GT(*r.times.offline_s, 0.0);
}

// A flip crosses an edge of the box: no pivot or push does it, toss's regrasp in flight does.
TEST(AutoStrategy, OnAnIdealisedRobotRegraspsAFlipInFlight) {
  ExpectRegraspedInFlight("primitives/009_gelatin_box-flip-180.json", "open_air.json");
}

// The paper's spatula task in open air: no support to push on, and its regrasp would need the
// spatula over a second in the air.
TEST(AutoStrategy, SaysWhyNoneCanAttemptIt) {
  AutoStrategy none;
  const TrialRecord r = RunAuto(none, "paper/level3-033_spatula-task2.json", "open_air.json");
  EXPECT_EQ(none.chosen(), nullptr);
  ASSERT_TRUE(r.outcome);
  EXPECT_EQ(*r.outcome, Outcome::kInfeasible);
  for (const char* candidate : {"pivot: ", "push: ", "bimanual: ", "toss: ", "dmg: "}) {
    EXPECT_NE(r.cause.find(candidate), std::string::npos) << r.cause;
  }
  EXPECT_NE(r.cause.find("in flight"), std::string::npos) << r.cause;
}

// The fork's 4 cm slide plans a push and then a 3.9° turn, which neither pivot (the centre of
// mass 3 mm off the axis) nor toss (under 10°) can make: the report names that second move.
// (It named the move after it, past the plan's end, until 2026-12-17.)
TEST(DmgStrategy, NamesTheMoveThatCouldNotStart) {
  auto dmg = DmgStrategy::FromParams({}, "test");
  trial::TrialOptions options;
  options.log_file = fs::temp_directory_path() / "ihm_dmg_stopped.jsonl";
  MeshCache meshes;
  const TrialRecord r = testing::RunProtocolRecord(
      ReadTask(kRoot / "tests" / "data" / "tasks" / "030_fork-slide-0.04.json"),
      ReadScene(kRoot / "scenes" / "table_edge.json"), *dmg, {}, sim::MakeBulletWorld, options,
      meshes);
  ASSERT_TRUE(r.extra.contains("strategy_report")) << r.extra.dump();
  const auto& report = r.extra["strategy_report"];
  ASSERT_EQ(report["planned"].size(), 2u) << report.dump();
  ASSERT_TRUE(report.contains("stopped")) << report.dump();
  EXPECT_EQ(report["stopped"].get<std::string>().rfind("move 2 (rotate", 0), 0u) << report.dump();
}

}  // namespace
}  // namespace ihm::strategies
