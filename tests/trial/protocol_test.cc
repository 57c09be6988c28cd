#include "trial/protocol.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <utility>

#include <gtest/gtest.h>

#include "rules/rule_checker.h"
#include "sim/bullet/bullet_world.h"
#include "tests/support/expect_input_error.h"
#include "tests/support/protocol_record.h"

namespace ihm::trial {
namespace {

namespace fs = std::filesystem;
const fs::path kRoot = IHM_SOURCE_ROOT;

// The gelatin box pinched across its 30 mm thickness 1 cm inside its edge, hanging below the
// fingertips (the scene turns the object so its x axis, the approach, points down): gravity acts
// along the fingers, with no torque about the pinch — a grasp that must hold.
Task CentredPinch() {
  Task task = ReadTask(kRoot / "scenes" / "tasks" / "paper" / "level3-009_gelatin_box-task2.json");
  task.initial.X_OH = Pose::FromTranslation({-0.035, 0.0, -0.00115});
  return task;
}

Scene HangingScene() {
  Scene scene = ReadScene(kRoot / "scenes" / "open_air.json");
  scene.X_WO_setup =
      Pose(Eigen::Vector3d(0.5, 0.0, 0.3),
           Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY())));
  return scene;
}

std::string ReadAll(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TrialRecord RunOpenAir(const Task& task, strategies::Strategy& strategy,
                       const nlohmann::ordered_json& params, const fs::path& log,
                       long long seed = 0, TrialLog* kept = nullptr) {
  const Scene scene = HangingScene();
  TrialOptions options;
  options.seed = seed;
  options.log_file = log;
  MeshCache meshes;
  return testing::RunProtocolRecord(task, scene, strategy, params, sim::MakeBulletWorld, options,
                                    meshes, kept);
}

TEST(Protocol, HoldingACentredPinchIsCleanAndRecordsTheGrasp) {
  const fs::path log = fs::temp_directory_path() / "ihm_runner_hold.jsonl";
  auto hold = strategies::MakeStrategy("hold", {}, "test");
  const Task task = CentredPinch();
  const TrialRecord r = RunOpenAir(task, *hold, {}, log);
  ASSERT_TRUE(r.setup.X_OH && r.reached && r.reached->X_OH);
  EXPECT_LT((r.setup.X_OH->translation() - task.initial.X_OH->translation()).norm(), 0.003)
      << r.setup.X_OH->translation().transpose();
  EXPECT_LT((r.reached->X_OH->translation() - r.setup.X_OH->translation()).norm(), 0.002);
  std::set<std::string> links;
  for (const auto& c : r.reached->contacts) links.insert(c.link);
  EXPECT_TRUE(links.count("hand0/finger_left") && links.count("hand0/finger_right"));
  EXPECT_EQ(*r.times.exec_s, 0.0);
  const rules::Verdict v = rules::CheckLog(log);
  EXPECT_EQ(v.outcome(), "success") << (v.violations.empty() ? "" : v.violations[0].sentence);
  // The log declares every body that can touch the object with its role.
  LogReader reader(log);
  EXPECT_EQ(reader.header().FindBody("object")->role, BodyRole::kObject);
  EXPECT_EQ(reader.header().FindBody("hand0/finger_left")->hand, 0);
}

// Ideal pads closing with the Robotiq's 235 N jolt this tuna can grasp into a turn that lasts
// past the first 0.3 s: setup goes on until the can rests in the hand, so the initial hold does
// not slip (it slipped 2.2 mm and 1.85°, R-hold, when setup stopped at 0.3 s). The real drive's
// 150 mm/s closes them without the jolt.
TEST(Protocol, SetupWaitsForTheGraspToSettle) {
  const fs::path log = fs::temp_directory_path() / "ihm_runner_settle.jsonl";
  const Task task =
      ReadTask(kRoot / "tests" / "data" / "tasks" / "007_tuna_fish_can-pivot-30-robotiq.json");
  Scene scene = ReadScene(kRoot / "scenes" / "open_air.json");
  scene.grippers[0].preset = "robotiq_2f85";
  scene.limits = HardwareLimits::kNone;
  auto hold = strategies::MakeStrategy("hold", {}, "test");
  TrialOptions options;
  options.log_file = log;
  MeshCache meshes;
  const TrialRecord r =
      testing::RunProtocolRecord(task, scene, *hold, {}, sim::MakeBulletWorld, options, meshes);
  const rules::Verdict v = rules::CheckLog(log);
  EXPECT_EQ(v.outcome(), "success") << (v.violations.empty() ? "" : v.violations[0].sentence);
  double setup_end_s = 0.0;
  LogReader reader(log);
  LogStep step;
  while (reader.Next(&step)) {
    if (step.phase == Phase::kSetup) setup_end_s = step.t_s;
  }
  EXPECT_GT(setup_end_s, 0.35);  // longer than settle_s
  EXPECT_LE(setup_end_s, options.max_settle_s);
}

TEST(Protocol, SameInputsGiveAByteIdenticalLog) {
  const fs::path a = fs::temp_directory_path() / "ihm_runner_a.jsonl",
                 b = fs::temp_directory_path() / "ihm_runner_b.jsonl";
  auto s1 = strategies::MakeStrategy("hold", {}, "test"),
       s2 = strategies::MakeStrategy("hold", {}, "test");
  RunOpenAir(CentredPinch(), *s1, {}, a, 7);
  RunOpenAir(CentredPinch(), *s2, {}, b, 7);
  const std::string la = ReadAll(a), lb = ReadAll(b);
  EXPECT_GT(la.size(), 10000u);
  EXPECT_TRUE(la == lb) << "logs differ";
}

TEST(Protocol, OpeningTheGripDropsTheObject) {
  const fs::path log = fs::temp_directory_path() / "ihm_runner_drop.jsonl";
  const nlohmann::ordered_json params = nlohmann::ordered_json::parse(
      R"({"keyframes": [{"t_s": 0.2, "grip_force_n": 0}, {"t_s": 1.0}]})");
  auto scripted = strategies::MakeStrategy("scripted", params, "test");
  const TrialRecord r = RunOpenAir(CentredPinch(), *scripted, params, log);
  // In open air nothing stops the fall: once the box touches nothing 1 m from the hand (0.45 s of
  // free fall after the pads let go) the trial stops as a drop, with no reached grasp.
  ASSERT_TRUE(r.outcome);
  EXPECT_EQ(*r.outcome, Outcome::kDropped) << r.cause;
  EXPECT_FALSE(r.reached);
  EXPECT_GT(*r.times.exec_s, 0.6);
  EXPECT_LT(*r.times.exec_s, 0.8);
  const rules::Verdict v = rules::CheckLog(log);
  ASSERT_TRUE(v.dropped_at_s.has_value());
  EXPECT_GT(*v.dropped_at_s, 5.3);  // after the initial hold (setup 0.3 s, hold 5 s) ...
  EXPECT_LT(*v.dropped_at_s,
            5.7);  // ... once the pads, told to open at 0.2 s, let go at the drive's speed
  EXPECT_EQ(v.outcome(), "dropped");
  LogReader reader(log);
  LogStep step, last;
  while (reader.Next(&step)) last = step;
  EXPECT_LT(last.X_WB.at("object").translation().z(), 0.3 - 0.9);  // fallen, and not for ever
}

// Sweeps and `ihmbench run` check the log kept in memory instead of reading the file back: it is
// the file, line for line, and the rules give it the same verdict.
TEST(Protocol, TheKeptLogIsTheLogAsWritten) {
  const fs::path log = fs::temp_directory_path() / "ihm_runner_kept.jsonl";
  const nlohmann::ordered_json params = nlohmann::ordered_json::parse(
      R"({"keyframes": [{"t_s": 0.2, "grip_force_n": 0}, {"t_s": 1.0}]})");
  auto scripted = strategies::MakeStrategy("scripted", params, "test");
  TrialLog kept;
  RunOpenAir(CentredPinch(), *scripted, params, log, 3, &kept);
  std::ifstream in(log);
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line, LogHeaderToJsonLine(kept.header));
  std::size_t i = 0;
  for (; std::getline(in, line); ++i) {
    ASSERT_LT(i, kept.steps.size());
    ASSERT_EQ(line, LogStepToJsonLine(kept.steps[i])) << "step " << i;
  }
  EXPECT_EQ(i, kept.steps.size());
  EXPECT_GT(i, 500u);
  const rules::Verdict from_file = rules::CheckLog(log),
                       from_memory = rules::CheckSteps(kept.header, kept.steps);
  EXPECT_EQ(from_memory.outcome(), from_file.outcome());
  EXPECT_EQ(from_memory.outcome(), "dropped");
  EXPECT_EQ(from_memory.dropped_at_s, from_file.dropped_at_s);
  EXPECT_EQ(from_memory.violations.size(), from_file.violations.size());
}

// A recorded step stands for the physics steps since the one before: every body pair that touched
// in any of them, at its mean normal force. Checked against the same trial recorded every step,
// while the scripted grip lets go and the box slides out of the pads (the contacts change often).
TEST(Protocol, ARecordedStepHoldsTheContactsOfItsWholeInterval) {
  const nlohmann::ordered_json params = nlohmann::ordered_json::parse(
      R"({"keyframes": [{"t_s": 0.2, "grip_force_n": 0}, {"t_s": 1.0}]})");
  TrialLog every, tenth;
  for (auto [log, steps] : {std::pair{&every, 1}, std::pair{&tenth, 10}}) {
    auto scripted = strategies::MakeStrategy("scripted", params, "test");
    TrialOptions options;
    options.log_every_steps = steps;
    MeshCache meshes;
    testing::RunProtocolRecord(CentredPinch(), HangingScene(), *scripted, params,
                               sim::MakeBulletWorld, options, meshes, log);
  }
  ASSERT_EQ(every.steps.size(), 10 * (tenth.steps.size() - 1) + 1);
  using Pair = std::pair<std::string, std::string>;
  auto forces = [](const LogStep& step) {
    std::map<Pair, double> out;
    for (const LogContact& c : step.contacts) out[{c.a, c.b}] += c.normal_force_n;
    return out;
  };
  int pairs_seen_only_between_samples = 0;
  for (std::size_t k = 1; k < tenth.steps.size(); ++k) {
    std::map<Pair, double> mean;
    for (std::size_t i = 10 * k - 9; i <= 10 * k; ++i) {
      for (const auto& [pair, f] : forces(every.steps[i])) mean[pair] += f / 10;
    }
    const std::map<Pair, double> recorded = forces(tenth.steps[k]);
    ASSERT_EQ(recorded.size(), mean.size()) << "step " << k;
    for (const auto& [pair, f] : mean) {
      ASSERT_TRUE(recorded.count(pair)) << pair.first << "-" << pair.second << " at step " << k;
      EXPECT_NEAR(recorded.at(pair), f, 1e-9 + 1e-9 * f) << "step " << k;
      pairs_seen_only_between_samples += !forces(every.steps[10 * k]).count(pair);
    }
  }
  EXPECT_GT(pairs_seen_only_between_samples, 0);  // the case a sample at the step alone would miss
}

TEST(Protocol, ScriptedMovesTheHandAndTheObjectFollows) {
  const fs::path log = fs::temp_directory_path() / "ihm_runner_move.jsonl";
  const nlohmann::ordered_json params = nlohmann::ordered_json::parse(
      R"({"keyframes": [{"t_s": 1.0, "translate_m": [0, 0, 0.05]}]})");
  auto scripted = strategies::MakeStrategy("scripted", params, "test");
  const TrialRecord r = RunOpenAir(CentredPinch(), *scripted, params, log);
  LogReader reader(log);
  LogStep step, last;
  while (reader.Next(&step)) last = step;
  EXPECT_NEAR(last.X_WB.at("object").translation().z(), 0.35, 0.005);  // lifted 5 cm with the hand
  (void)r;
  EXPECT_EQ(rules::CheckLog(log).outcome(), "success");
}

// The one intervention a strategy can make is written into its record, whatever the rules say.
TEST(Protocol, AnInterventionIsListedInTheRecord) {
  const fs::path log = fs::temp_directory_path() / "ihm_runner_intervene.jsonl";
  const nlohmann::ordered_json params = nlohmann::ordered_json::parse(
      R"({"keyframes": [{"t_s": 0.5, "teleport_m": [0, 0, 0.05]}, {"t_s": 1.0}]})");
  auto scripted = strategies::MakeStrategy("scripted", params, "test");
  const TrialRecord r = RunOpenAir(CentredPinch(), *scripted, params, log);
  ASSERT_TRUE(r.extra.contains("interventions"));
  ASSERT_EQ(r.extra["interventions"].size(), 1u);
  EXPECT_EQ(r.extra["interventions"][0]["kind"], "teleport");
  const double t_s = r.extra["interventions"][0]["t_s"].get<double>();
  EXPECT_GT(t_s, 5.5);  // after setup and the initial hold, half a second into execution

  auto hold = strategies::MakeStrategy("hold", {}, "test");
  EXPECT_FALSE(RunOpenAir(CentredPinch(), *hold, {}, log).extra.contains("interventions"));
}
// A strategy's plan reads the object's mesh through the trial's cache, as the world's setup does:
// once a process, not once a trial. With the mesh in the cache, its file may even be gone.
TEST(Protocol, PlansReadTheObjectMeshFromTheTrialsCache) {
  const fs::path dir = fs::temp_directory_path() / "ihm_runner_cached_mesh";
  fs::remove_all(dir);
  fs::copy(kRoot / "data" / "ycb" / "009_gelatin_box", dir);
  Task task = ReadTask(kRoot / "scenes" / "tasks" / "primitives" / "009_gelatin_box-pivot-30.json");
  task.object.mesh = dir / "textured.obj";
  const Scene scene = ReadScene(kRoot / "scenes" / "open_air.json");
  TrialOptions options;
  options.initial_hold_s = options.final_hold_s = 0.5;
  MeshCache meshes;
  auto hold = strategies::MakeStrategy("hold", {}, "test");
  const TrialRecord held =
      testing::RunProtocolRecord(task, scene, *hold, {}, sim::MakeBulletWorld, options, meshes);
  EXPECT_FALSE(held.outcome) << held.cause;  // ran to its end, for the rules to judge
  fs::remove(dir / "textured.obj");
  for (const char* name : {"pivot", "push", "toss"}) {
    auto strategy = strategies::MakeStrategy(name, {}, "test");
    const TrialRecord r = testing::RunProtocolRecord(task, scene, *strategy, {},
                                                     sim::MakeBulletWorld, options, meshes);
    EXPECT_NE(r.outcome, Outcome::kError) << name << ": " << r.cause;
    EXPECT_NE(r.outcome, Outcome::kDiscarded) << name << ": " << r.cause;
  }
  MeshCache empty;  // without it the file is needed, and its absence named
  auto pivot = strategies::MakeStrategy("pivot", {}, "test");
  const std::string error = testing::InputErrorOf([&] {
    testing::RunProtocolRecord(task, scene, *pivot, {}, sim::MakeBulletWorld, options, empty);
  });
  EXPECT_NE(error.find("textured.obj"), std::string::npos) << error;
  fs::remove_all(dir);
}

TEST(Protocol, BadStrategiesAndScenesAreRejected) {
  EXPECT_NE(testing::InputErrorOf([] {
              strategies::MakeStrategy("teleport", {}, "cli");
            }).find("unknown strategy \"teleport\""),
            std::string::npos);
  EXPECT_NE(testing::InputErrorOf([] {
              strategies::MakeStrategy("scripted", nlohmann::ordered_json::object(), "cli");
            }).find("field 'strategy.params.keyframes': missing"),
            std::string::npos);
  Scene empty = ReadScene(kRoot / "scenes" / "open_air.json");
  empty.grippers.clear();
  auto hold = strategies::MakeStrategy("hold", {}, "test");
  MeshCache meshes;
  EXPECT_NE(testing::InputErrorOf([&] {
              testing::RunProtocolRecord(CentredPinch(), empty, *hold, {}, sim::MakeBulletWorld, {},
                                         meshes);
            }).find("the scene has no gripper"),
            std::string::npos);
}

}  // namespace
}  // namespace ihm::trial

namespace ihm::trial {
namespace {

// The demo's toss of the gelatin box's 30° turn (seed 0, trial 0) on an idealised robot is the
// trial it was before the hardware's limits: the hand where it reached then, to a nanometre.
TEST(Protocol, AnIdealRobotReproducesTheTrialAsItWasBeforeTheLimits) {
  const Task task =
      ReadTask(kRoot / "scenes" / "tasks" / "primitives" / "009_gelatin_box-pivot-30.json");
  Scene scene = ReadScene(kRoot / "scenes" / "open_air.json");
  scene.limits = HardwareLimits::kNone;
  auto toss = strategies::MakeStrategy("toss", {}, "test");
  TrialOptions options;
  options.setup_noise_position_m = 0.001;
  options.setup_noise_orientation_rad = 0.01;
  MeshCache meshes;
  const TrialRecord r =
      testing::RunProtocolRecord(task, scene, *toss, {}, sim::BulletWorldMaker(), options, meshes);
  ASSERT_TRUE(r.reached) << r.cause;
  EXPECT_EQ(*r.limits, "none");
  const Pose before = Pose::FromPositionQuatWxyz(
      {-0.044785924539206046, -0.032428266313137166, 0.013981709503835135},
      {-0.022283228113972913, 0.9985763641624258, 0.04846308281890288, 0.00017967932349725966});
  EXPECT_TRUE(r.reached->X_OH->IsApprox(before, 1e-9));
  EXPECT_NEAR(*r.times.exec_s, 1.181, 1e-9);
}

// The paper's Level I poses are an Allegro hand's palm poses: a parallel gripper put there holds
// nothing. That is an infeasible task for this hand (the 10 % rule is about a person's setup
// error), stopped at setup with the reason and no setup pose, whose error would be absurd.
TEST(Protocol, AHandThatCannotHoldTheObjectAtHiMakesTheTaskInfeasible) {
  const Task task = ReadTask(kRoot / "scenes" / "tasks" / "paper" / "level1-013_apple-i1-d1.json");
  const Scene scene = ReadScene(kRoot / "scenes" / "open_air_franka.json");
  auto hold = strategies::MakeStrategy("hold", {}, "test");
  MeshCache meshes;
  const ProtocolRun run =
      RunProtocol(task, scene, *hold, {}, sim::MakeBulletWorld, TrialOptions{}, meshes);
  ASSERT_TRUE(run.stop);
  EXPECT_EQ(run.stop->stop, Stop::kCannotHold);
  EXPECT_EQ(OutcomeOf(run.stop->stop), Outcome::kInfeasible);
  EXPECT_EQ(run.stop->why.rfind("the hand at H_i cannot hold the object", 0), 0u) << run.stop->why;
  EXPECT_FALSE(run.record.setup.X_OH);
  EXPECT_FALSE(run.record.setup.discarded.value_or(false));
}

// A robot that cannot lift the object does not serve the task: infeasible, never set up.
TEST(Protocol, AnObjectOverTheArmsPayloadIsInfeasible) {
  Task task = CentredPinch();
  task.object.mass_kg = 0.4;  // the YuMi arm carries 0.5 kg, its gripper 0.23 of it
  auto hold = strategies::MakeStrategy("hold", {}, "test");
  const TrialRecord r =
      RunOpenAir(task, *hold, {}, fs::temp_directory_path() / "ihm_runner_payload.jsonl");
  ASSERT_TRUE(r.outcome);
  EXPECT_EQ(*r.outcome, Outcome::kInfeasible);
  EXPECT_NE(r.cause.find("the yumi_irb14000 arm carries 0.50 kg"), std::string::npos) << r.cause;
  EXPECT_FALSE(r.setup.X_OH);
}

TEST(Protocol, ABasePoseThatLeavesTheHandOutOfReachIsBadInput) {
  Scene scene = HangingScene();
  scene.grippers[0].arm.X_WBase = Pose::FromTranslation({-0.5, 0, 0.3});  // 1 m from the hand
  auto hold = strategies::MakeStrategy("hold", {}, "test");
  MeshCache meshes;
  const std::string error = testing::InputErrorOf([&] {
    testing::RunProtocolRecord(CentredPinch(), scene, *hold, {}, sim::MakeBulletWorld, {}, meshes);
  });
  EXPECT_NE(error.find("field 'grippers[0].arm.base_pose'"), std::string::npos) << error;
  EXPECT_NE(error.find("beyond the yumi_irb14000's reach of 559.0 mm"), std::string::npos) << error;
}

TEST(Protocol, AnUnknownArmPresetIsBadInput) {
  Scene scene = HangingScene();
  scene.grippers[0].arm.preset = "kuka_iiwa";
  auto hold = strategies::MakeStrategy("hold", {}, "test");
  MeshCache meshes;
  const std::string error = testing::InputErrorOf([&] {
    testing::RunProtocolRecord(CentredPinch(), scene, *hold, {}, sim::MakeBulletWorld, {}, meshes);
  });
  EXPECT_NE(error.find("field 'grippers[0].arm.preset': unknown arm preset \"kuka_iiwa\""),
            std::string::npos)
      << error;
}

// The log records the limits in force and when they held a command back.
TEST(Protocol, TheLogRecordsTheHardwareAndWhatItHeldBack) {
  const fs::path log = fs::temp_directory_path() / "ihm_runner_limited.jsonl";
  // A jump of 30 cm in one step: far faster than the YuMi's arm moves.
  const nlohmann::ordered_json params = nlohmann::ordered_json::parse(
      R"({"keyframes": [{"t_s": 0.001, "translate_m": [0, 0, 0.3]}, {"t_s": 1.0, "translate_m": [0, 0, 0.3]}]})");
  auto scripted = strategies::MakeStrategy("scripted", params, "test");
  RunOpenAir(CentredPinch(), *scripted, params, log);
  LogReader reader(log);
  const auto& hardware = reader.header().extra.at("hardware");
  EXPECT_EQ(hardware.at("limits"), "hardware");
  EXPECT_EQ(hardware.at("hands")[0].at("arm"), "yumi_irb14000");
  EXPECT_EQ(hardware.at("hands")[0].at("speed_m_s"), 1.5);
  EXPECT_EQ(hardware.at("hands")[0].at("finger_speed_m_s"), 0.05);
  LogStep step;
  double asked_m_s = 0.0;
  while (reader.Next(&step)) {
    for (const LogLimit& l : step.limited) {
      if (l.limit == "speed") asked_m_s = std::max(asked_m_s, l.asked);
    }
  }
  EXPECT_GT(asked_m_s, 100.0);  // 0.3 m in 1 ms asks for 300 m/s
}

}  // namespace
}  // namespace ihm::trial

namespace ihm::trial {
namespace {

// A second hand waiting aside gets its arm's base where it can still come under the object: by
// default within 0.6 of its reach from the object's place, its start within reach.
TEST(Protocol, ASecondHandsDefaultBaseLeavesTheObjectWithinReach) {
  const fs::path log = fs::temp_directory_path() / "ihm_runner_second_base.jsonl";
  const Scene scene = ReadScene(kRoot / "scenes" / "two_hands.json");
  auto hold = strategies::MakeStrategy("hold", {}, "test");
  TrialOptions options;
  options.log_file = log;
  options.initial_hold_s = options.final_hold_s = 0.1;
  MeshCache meshes;
  testing::RunProtocolRecord(
      ReadTask(kRoot / "scenes" / "tasks" / "primitives" / "009_gelatin_box-slide-0.04.json"),
      scene, *hold, {}, sim::MakeBulletWorld, options, meshes);
  LogReader reader(log);
  const auto& hand1 = reader.header().extra.at("hardware").at("hands")[1];
  const auto& p = hand1.at("base_pose").at("position");
  const Eigen::Vector3d base_W(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
  const double reach_m = hand1.at("reach_m").get<double>();
  EXPECT_LE((base_W - scene.X_WO_setup.translation()).norm(), 0.6 * reach_m + 1e-9);
  EXPECT_LE((base_W - scene.grippers[1].X_WMount.translation()).norm(), reach_m);
}

// Each strategy lists what it takes with its defaults (`ihmbench strategies`); given back, that
// list is accepted as it stands, and one misspelt key beside it is refused, naming the key.
TEST(Protocol, EveryStrategyTakesItsListedParametersAndRefusesOthers) {
  for (const char* name : strategies::kStrategyNames) {
    if (std::string(name) == "scripted") continue;  // its keyframes are required, not defaulted
    nlohmann::ordered_json listed = strategies::MakeStrategy(name, {}, "test")->parameters();
    for (auto it = listed.begin(); it != listed.end();)
      it = it->is_null() ? listed.erase(it) : std::next(it);
    EXPECT_EQ(strategies::MakeStrategy(name, listed, "test")->parameters(),
              strategies::MakeStrategy(name, {}, "test")->parameters())
        << name;
    listed["reorient_sec"] = 1.0;
    const std::string error =
        testing::InputErrorOf([&] { strategies::MakeStrategy(name, listed, "test"); });
    EXPECT_NE(error.find("params.reorient_sec"), std::string::npos) << name << ": " << error;
  }
  EXPECT_TRUE(strategies::MakeStrategy("pivot", {}, "test")->parameters().contains("reorient_s"));
}

}  // namespace
}  // namespace ihm::trial
