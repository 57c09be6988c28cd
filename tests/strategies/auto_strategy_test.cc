#include "strategies/auto_strategy.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "sim/bullet/bullet_world.h"
#include "strategies/trial_runner.h"

namespace ihm::strategies {
namespace {

namespace fs = std::filesystem;
const fs::path kRoot = IHM_SOURCE_ROOT;

TrialRecord RunAuto(AutoStrategy& strategy, const std::string& task, const std::string& scene) {
  TrialOptions options;
  options.log_file = fs::temp_directory_path() / "ihm_auto.jsonl";
  options.initial_hold_s = 0.5;  // the choice is made after the initial hold; the rest is not under test
  options.final_hold_s = 0.5;
  MeshCache meshes;
  return RunTrial(ReadTask(kRoot / "scenes" / "tasks" / "primitives" / task), ReadScene(kRoot / "scenes" / scene),
                  strategy, {}, sim::MakeBulletWorld, options, meshes);
}

TEST(AutoStrategy, PicksTheStrategyThatCanAttemptTheChange) {
  AutoStrategy turn;
  RunAuto(turn, "009_gelatin_box-pivot-30.json", "open_air.json");
  ASSERT_NE(turn.chosen(), nullptr);
  EXPECT_EQ(turn.chosen()->name(), "pivot");

  AutoStrategy slide;
  RunAuto(slide, "003_cracker_box-slide-0.04.json", "table_edge_franka.json");
  ASSERT_NE(slide.chosen(), nullptr);
  EXPECT_EQ(slide.chosen()->name(), "push");
}

TEST(AutoStrategy, SaysWhyNoneCanAttemptAFlip) {
  AutoStrategy flip;
  const TrialRecord r = RunAuto(flip, "009_gelatin_box-flip-180.json", "open_air.json");
  EXPECT_EQ(flip.chosen(), nullptr);
  ASSERT_TRUE(r.outcome);
  EXPECT_EQ(*r.outcome, Outcome::kInfeasible);
  for (const char* candidate : {"pivot: ", "push: ", "bimanual: ", "toss: "}) {
    EXPECT_NE(r.cause.find(candidate), std::string::npos) << r.cause;
  }
}

}  // namespace
}  // namespace ihm::strategies
