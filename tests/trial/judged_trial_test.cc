#include "trial/judged_trial.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "sim/world_factory.h"
#include "trial/judge.h"

namespace ihm::trial {
namespace {

namespace fs = std::filesystem;
const fs::path kRoot = IHM_SOURCE_ROOT;

rules::Verdict WithViolation() {
  rules::Verdict verdict;
  verdict.violations.push_back(
      {"R-regrasp", 7.5, 7.6, {"table"}, "picked and placed", "logged contacts"});
  verdict.dropped_at_s = 8.0;
  return verdict;
}

TEST(Judge, AStopDecidesBeforeTheRules) {
  const std::pair<Stop, Outcome> cases[] = {{Stop::kCannotHold, Outcome::kInfeasible},
                                            {Stop::kInfeasible, Outcome::kInfeasible},
                                            {Stop::kSetupDiscarded, Outcome::kDiscarded},
                                            {Stop::kDiverged, Outcome::kError}};
  for (const auto& [stop, outcome] : cases) {
    TrialRecord record;
    Judge(ProtocolStop{stop, "why"}, WithViolation(), &record);
    ASSERT_TRUE(record.outcome);
    EXPECT_EQ(*record.outcome, outcome);
    EXPECT_EQ(record.cause, "why");
    EXPECT_TRUE(record.violations.empty());
  }
}

TEST(Judge, ABrokenRuleBeatsADropBeatsSuccess) {
  TrialRecord broken, dropped, clean;
  Judge(std::nullopt, WithViolation(), &broken);
  EXPECT_EQ(*broken.outcome, Outcome::kViolation);
  EXPECT_EQ(broken.cause, "R-regrasp: picked and placed");
  ASSERT_EQ(broken.violations.size(), 1u);
  rules::Verdict drop;
  drop.dropped_at_s = 8.0;
  Judge(std::nullopt, drop, &dropped);
  EXPECT_EQ(*dropped.outcome, Outcome::kDropped);
  Judge(std::nullopt, rules::Verdict{}, &clean);
  EXPECT_EQ(*clean.outcome, Outcome::kSuccess);
  EXPECT_TRUE(clean.cause.empty());
}

// The protocol stops a fall once the object is 1 m away; the rules judge the release (a landing
// on a support is R-toss), and a fall is never a success, whatever the log's last steps show.
TEST(Judge, AFallAwayIsJudgedByTheRulesAndIsNeverASuccess) {
  const ProtocolStop fell{Stop::kFellAway, "the object fell away"};
  TrialRecord broken, quiet;
  Judge(fell, WithViolation(), &broken);
  EXPECT_EQ(*broken.outcome, Outcome::kViolation);
  Judge(fell, rules::Verdict{}, &quiet);
  EXPECT_EQ(*quiet.outcome, Outcome::kDropped);
  EXPECT_EQ(quiet.cause, "the object fell away");
}

TEST(Judge, ARecordedTrialIsDiscardedByItsScoredSetupUnlessInfeasible) {
  TrialRecord record;
  record.outcome = Outcome::kSuccess;
  record.setup.discarded = true;
  record.setup.errors = PoseErrors{};
  record.setup.errors->err_pos_pct = 12.5;
  record.setup.errors->err_or_pct = 0.31;
  TrialRecord infeasible = record;
  infeasible.outcome = Outcome::kInfeasible;
  JudgeRecorded(&record);
  EXPECT_EQ(*record.outcome, Outcome::kDiscarded);
  EXPECT_EQ(record.cause, "setup error above 10 %: position 12.5 %, orientation 0.31 %");
  JudgeRecorded(&infeasible);
  EXPECT_EQ(*infeasible.outcome, Outcome::kInfeasible);
  TrialRecord kept;
  kept.outcome = Outcome::kSuccess;
  kept.setup.discarded = false;
  JudgeRecorded(&kept);
  EXPECT_EQ(*kept.outcome, Outcome::kSuccess);
}

// The 10 % rule is applied as soon as setup ends: a discarded trial runs neither the holds nor
// the strategy, and its record has the setup and its errors only.
TEST(JudgedTrial, ASetupOverTheTenPercentRuleIsDiscardedBeforeTheHolds) {
  const Task task =
      ReadTask(kRoot / "scenes" / "tasks" / "primitives" / "009_gelatin_box-slide-0.01.json");
  const Scene scene = ReadScene(kRoot / "scenes" / "table_edge.json");
  TrialOptions options;
  options.setup_noise_position_m = 0.005;  // half the slide: far over 10 % of its 1 cm
  options.log_file = fs::temp_directory_path() / "ihm_judged_discard.jsonl";
  MeshCache meshes;
  scoring::TrialScorer scorer;
  const TrialRecord r =
      RunJudgedTrial(task, scene, "hold", {}, options, meshes, sim::WorldMaker(), scorer);
  ASSERT_TRUE(r.outcome);
  EXPECT_EQ(*r.outcome, Outcome::kDiscarded) << r.cause;
  EXPECT_EQ(r.cause.rfind("setup error above 10 %: position ", 0), 0u) << r.cause;
  EXPECT_TRUE(r.setup.discarded.value_or(false));
  ASSERT_TRUE(r.setup.errors && r.setup.errors->err_pos_pct);
  EXPECT_GT(*r.setup.errors->err_pos_pct, 10.0);
  EXPECT_FALSE(r.reached);
  EXPECT_FALSE(r.times.exec_s);
  LogReader reader(*options.log_file);
  LogStep step;
  int steps = 0;
  while (reader.Next(&step)) {
    EXPECT_EQ(step.phase, Phase::kSetup) << "at " << step.t_s << " s";
    ++steps;
  }
  EXPECT_GT(steps, 10);
}

}  // namespace
}  // namespace ihm::trial
