#include "strategies/pivot_strategy.h"

#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "core/input_error.h"
#include "core/log.h"
#include "rules/rule_checker.h"
#include "sim/bullet/bullet_world.h"
#include "tests/support/protocol_record.h"
#include "trial/protocol.h"

namespace ihm::strategies {
namespace {

namespace fs = std::filesystem;
const fs::path kRoot = IHM_SOURCE_ROOT;
const fs::path kSuite = kRoot / "scenes" / "tasks" / "primitives";

TrialRecord RunPivot(const std::string& task_file, const fs::path& log,
                     const std::string& scene_file = "open_air.json",
                     const nlohmann::ordered_json& params = nlohmann::ordered_json::object(),
                     HardwareLimits limits = HardwareLimits::kHardware) {
  const Task task = ReadTask(kSuite / task_file);
  Scene scene = ReadScene(kRoot / "scenes" / scene_file);
  scene.limits = limits;
  auto strategy = PivotStrategy::FromParams(params, "test");
  trial::TrialOptions options;
  options.log_file = log;
  MeshCache meshes;
  return testing::RunProtocolRecord(task, scene, *strategy, params, sim::MakeBulletWorld, options,
                                    meshes);
}

// How far the object turned in the hand about the hand's z axis, initial to reached (degrees).
double HandTurnDeg(const Task& task, const TrialRecord& r) {
  return PivotStrategy::TurnAboutZ(task.initial.X_OH->inverse(), r.reached->X_OH->inverse()) * 180 /
         M_PI;
}

TEST(PivotStrategy, TurnsTheGelatinBoxThirtyDegreesInTheHand) {
  const fs::path log = fs::temp_directory_path() / "ihm_pivot_gelatin.jsonl";
  const TrialRecord r = RunPivot("009_gelatin_box-pivot-30.json", log);
  ASSERT_TRUE(r.outcome == std::nullopt || *r.outcome != Outcome::kError) << r.cause;
  ASSERT_TRUE(r.reached);
  const Task task = ReadTask(kSuite / "009_gelatin_box-pivot-30.json");
  // The object turns by −30° relative to the hand: the hand by +30° relative to the object.
  EXPECT_NEAR(HandTurnDeg(task, r), -30.0, 3.0);
  EXPECT_LT((r.reached->X_OH->translation() - task.desired.X_OH->translation()).norm(), 0.005);
  EXPECT_TRUE(rules::CheckLog(log).violations.empty());  // a pivot in the hand breaks no rule
  // The record says what it planned and what each swing did.
  ASSERT_TRUE(r.extra.contains("strategy_report"));
  const auto& report = r.extra.at("strategy_report");
  EXPECT_NEAR(report["planned_turn_deg"].get<double>(), 30.0, 1e-9);
  EXPECT_EQ(report["planned_swings"], 1);
  ASSERT_EQ(report["swings"].size(), 1u);
  EXPECT_EQ(report["swings"][0]["stopped"], "reached its aim");
  // Its own measure of the turn agrees with the reached grasp's (the hand's turn, +30°).
  EXPECT_NEAR(report["turned_deg"].get<double>(), -HandTurnDeg(task, r), 1.0);
}

// Beside the table the box would swing into it: the hand first goes up, on a planned way, to
// where the swing is clear, and nothing but the hand touches the box after the setup.
TEST(PivotStrategy, RisesClearOfTheTableToSwing) {
  const fs::path log = fs::temp_directory_path() / "ihm_pivot_table.jsonl";
  const TrialRecord r = RunPivot("009_gelatin_box-pivot-30.json", log, "table_edge.json");
  ASSERT_TRUE(r.outcome == std::nullopt || *r.outcome == Outcome::kSuccess) << r.cause;
  const Task task = ReadTask(kSuite / "009_gelatin_box-pivot-30.json");
  EXPECT_NEAR(HandTurnDeg(task, r), -30.0, 3.0);
  EXPECT_TRUE(rules::CheckLog(log).violations.empty());
  LogReader reader(log);
  LogStep step;
  while (reader.Next(&step)) {
    if (step.phase == Phase::kSetup) continue;
    for (const LogContact& c : step.contacts) {
      EXPECT_TRUE(c.a.rfind("hand0/", 0) == 0 || c.b.rfind("hand0/", 0) == 0)
          << c.a << " touches " << c.b << " at t = " << step.t_s;
    }
  }
}

// How many times the grip of hand 0 was loosened below `below_n` in the execution (the swings).
int LoosenedGrips(const fs::path& log, double below_n) {
  LogReader reader(log);
  LogStep step;
  int count = 0;
  bool loose = false;
  while (reader.Next(&step)) {
    if (step.phase != Phase::kExecute) continue;
    const bool now = step.grippers.at(0).force_n < below_n;
    count += now && !loose;
    loose = now;
  }
  return count;
}

// A quarter turn is beyond pivot's default reach (max_turn_deg 60): the box would turn about the
// loaded pad corner, off the hand's axis, and end 1.5 cm off H_d.
TEST(PivotStrategy, AQuarterTurnIsOverMaxTurnDeg) {
  const TrialRecord r = RunPivot("009_gelatin_box-pivot-90.json",
                                 fs::temp_directory_path() / "ihm_pivot_reach.jsonl");
  ASSERT_TRUE(r.outcome);
  EXPECT_EQ(*r.outcome, Outcome::kInfeasible);
  EXPECT_NE(r.cause.find("max_turn_deg"), std::string::npos) << r.cause;
}

// Allowed (max_turn_deg 90), a quarter turn is made in two swings of 45° (max_swing_deg 60), the
// hand turned level again in between; with max_swing_deg 90, in one. Each swing gathers less
// speed, so the box slides less along the pads.
TEST(PivotStrategy, AQuarterTurnIsMadeInTwoSwings) {
  const Task task = ReadTask(kSuite / "009_gelatin_box-pivot-90.json");
  const fs::path log = fs::temp_directory_path() / "ihm_pivot_quarter.jsonl";
  const TrialRecord two =
      RunPivot("009_gelatin_box-pivot-90.json", log, "open_air.json", {{"max_turn_deg", 90}});
  ASSERT_TRUE(two.reached) << two.cause;
  EXPECT_EQ(LoosenedGrips(log, 5.0), 2);
  EXPECT_NEAR(HandTurnDeg(task, two), -90.0, 6.0);
  EXPECT_TRUE(rules::CheckLog(log).violations.empty());
  const TrialRecord one = RunPivot("009_gelatin_box-pivot-90.json", log, "open_air.json",
                                   {{"max_swing_deg", 90}, {"max_turn_deg", 90}});
  ASSERT_TRUE(one.reached) << one.cause;
  EXPECT_EQ(LoosenedGrips(log, 5.0), 1);
  auto grasp_error_m = [&](const TrialRecord& r) {
    return (r.reached->X_OH->translation() - task.desired.X_OH->translation()).norm();
  };
  EXPECT_LT(grasp_error_m(two), grasp_error_m(one));
}

TEST(PivotStrategy, AChangeThatIsNoTurnAboutTheGraspAxisIsInfeasible) {
  const TrialRecord r = RunPivot("009_gelatin_box-slide-0.02.json",
                                 fs::temp_directory_path() / "ihm_pivot_slide.jsonl");
  ASSERT_TRUE(r.outcome);
  EXPECT_EQ(*r.outcome, Outcome::kInfeasible);
  EXPECT_NE(r.cause.find("pivoting keeps the contacts"), std::string::npos) << r.cause;
}

TEST(PivotStrategy, AGraspThroughTheCentreOfMassIsInfeasible) {
  // The primitive suite's slide tasks grasp near the centre of mass; turned into a pivot request.
  Task task = ReadTask(kSuite / "009_gelatin_box-slide-0.01.json");
  task.desired = task.initial;
  task.desired.X_OH = *task.initial.X_OH *
                      Pose(Eigen::Vector3d::Zero(),
                           Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ())));
  const Scene scene = ReadScene(kRoot / "scenes" / "open_air.json");
  auto strategy = PivotStrategy::FromParams({}, "test");
  MeshCache meshes;
  const TrialRecord r =
      testing::RunProtocolRecord(task, scene, *strategy, {}, sim::MakeBulletWorld, {}, meshes);
  ASSERT_TRUE(r.outcome);
  EXPECT_EQ(*r.outcome, Outcome::kInfeasible);
  EXPECT_NE(r.cause.find("from the grasp axis"), std::string::npos) << r.cause;
}

// The spatula's quarter turn slides its handle out along the loosened pads as it swings; a grip
// that grows with the swing's centripetal pull ("load") keeps it at least 1 cm closer. With an
// ideal finger drive: the YuMi's 50 mm/s pads do not close again on the swinging handle in time,
// and drop it either way (docs/strategies.md).
TEST(PivotStrategy, ALoadSwingGripKeepsTheSpatulaCloserInItsQuarterTurn) {
  const Task task = ReadTask(kSuite / "033_spatula-pivot-90.json");
  auto grasp_error_m = [&](const char* swing_grip) {
    const fs::path log = fs::temp_directory_path() / "ihm_pivot_spatula.jsonl";
    const nlohmann::ordered_json params = {{"swing_grip", swing_grip}, {"max_turn_deg", 90}};
    const TrialRecord r =
        RunPivot("033_spatula-pivot-90.json", log, "open_air.json", params, HardwareLimits::kNone);
    EXPECT_TRUE(r.reached) << swing_grip << ": " << r.cause;
    return r.reached ? (r.reached->X_OH->translation() - task.desired.X_OH->translation()).norm()
                     : 1.0;
  };
  const double weight_m = grasp_error_m("weight"), load_m = grasp_error_m("load");
  EXPECT_LT(load_m, weight_m - 0.01) << "weight " << weight_m << " m, load " << load_m << " m";
}

// The fork's hulls touch the fingers only at their edge: loosened to 0.4 N for its 60° turn, it
// swings free and leaves the pads within 0.1 s (R-toss, landed on the floor). Once no finger
// carries it and it falls past the hand's axis, the grip closes: the turn is short, the fork kept.
// With an ideal finger drive: the YuMi's 50 mm/s pads close after the fork has gone.
TEST(PivotStrategy, GripsAgainWhenTheObjectFallsOutOfTheLoosenedPads) {
  const Task task = ReadTask(kRoot / "tests" / "data" / "tasks" / "030_fork-pivot-60.json");
  Scene scene = ReadScene(kRoot / "scenes" / "table_edge.json");
  scene.limits = HardwareLimits::kNone;
  const fs::path log = fs::temp_directory_path() / "ihm_pivot_fork.jsonl";
  for (const double max_fall_m_s : {100.0, 0.1}) {  // the guard off, then at its default
    auto strategy = PivotStrategy::FromParams({{"max_fall_m_s", max_fall_m_s}}, "test");
    trial::TrialOptions options;
    options.log_file = log;
    MeshCache meshes;
    const TrialRecord r = testing::RunProtocolRecord(task, scene, *strategy, {},
                                                     sim::MakeBulletWorld, options, meshes);
    const rules::Verdict verdict = rules::CheckLog(log);
    if (max_fall_m_s > 1.0) {
      EXPECT_TRUE(verdict.dropped_at_s.has_value())
          << "the fork no longer falls without the guard: the test shows nothing";
      continue;
    }
    ASSERT_TRUE(r.outcome == std::nullopt || *r.outcome != Outcome::kError) << r.cause;
    EXPECT_FALSE(verdict.dropped_at_s.has_value());
    EXPECT_TRUE(verdict.violations.empty()) << verdict.violations.front().sentence;
    ASSERT_TRUE(r.reached);
    EXPECT_GT(std::abs(HandTurnDeg(task, r)), 10.0);  // turned some of the way
  }
}

TEST(PivotStrategy, ABadParameterNamesItself) {
  try {
    PivotStrategy::FromParams(nlohmann::ordered_json::parse(R"({"loose_factor": -1})"), "--params");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("field 'params.loose_factor'"), std::string::npos)
        << e.what();
  }
  try {
    PivotStrategy::FromParams(nlohmann::ordered_json::parse(R"({"swing_grip": "ramp"})"),
                              "--params");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("field 'params.swing_grip'"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace ihm::strategies
