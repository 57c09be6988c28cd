#include "strategies/toss_strategy.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "core/input_error.h"
#include "core/log.h"
#include "rules/rule_checker.h"
#include "sim/bullet/bullet_world.h"
#include "strategies/internal/motion.h"
#include "strategies/pivot_strategy.h"
#include "tests/support/grippers.h"
#include "tests/support/protocol_record.h"
#include "tests/support/scenes.h"
#include "trial/protocol.h"

namespace ihm::strategies {
namespace {

namespace fs = std::filesystem;
const fs::path kRoot = IHM_SOURCE_ROOT;
const fs::path kSuite = kRoot / "scenes" / "tasks" / "primitives";

// A toss in the scene as it is: within its robots' published limits, unless it says "none".
TrialRecord RunTossOnHardware(const Task& task, const fs::path& log,
                              const nlohmann::ordered_json& params, const Scene& scene) {
  auto strategy = TossStrategy::FromParams(params, "test");
  trial::TrialOptions options;
  options.log_file = log;
  MeshCache meshes;
  return testing::RunProtocolRecord(task, scene, *strategy, {}, sim::MakeBulletWorld, options,
                                    meshes);
}

// Most tests here are of the toss's mechanics, which only an idealised robot can carry out: a real
// arm's speed gives a throw too short for a regrasp, and real pads open and close too slowly for
// the flights planned without limits (the hardware's own tests follow at the end).
Scene Idealised(Scene scene) {
  scene.limits = HardwareLimits::kNone;
  return scene;
}

TrialRecord RunToss(const Task& task, const fs::path& log, const nlohmann::ordered_json& params,
                    const Scene& scene) {
  return RunTossOnHardware(task, log, params, Idealised(scene));
}

TrialRecord RunToss(const Task& task, const fs::path& log,
                    const nlohmann::ordered_json& params = {},
                    const std::string& scene = "open_air.json") {
  return RunToss(task, log, params, ReadScene(kRoot / "scenes" / scene));
}

// A toss with default parameters from a grasp set up with 1 mm / 0.01 rad of noise, as the suites'
// trials are.
TrialRecord RunNoisyToss(const Task& task, const fs::path& log, int seed,
                         const std::string& scene) {
  auto strategy = TossStrategy::FromParams({}, "test");
  trial::TrialOptions options;
  options.log_file = log;
  options.seed = seed;
  options.setup_noise_position_m = 0.001;
  options.setup_noise_orientation_rad = 0.01;
  MeshCache meshes;
  return testing::RunProtocolRecord(task, Idealised(ReadScene(kRoot / "scenes" / scene)), *strategy,
                                    {}, sim::MakeBulletWorld, options, meshes);
}

// The rules see a toss of at least `min_flight_s`, allowed, and nothing else. The toss lasts
// until a hand holds the object again: it flies touching nothing (the log is written every
// 10 ms), then the catch's first pad meets it and stays on it until the other closes. A touch is
// what the rules count as one: a logged contact pressing with more than contact_force_n (the log
// also lists points within the contact margin that carry no force).
void ExpectOneCleanFlight(const fs::path& log, double min_flight_s) {
  const rules::Verdict verdict = rules::CheckLog(log);
  EXPECT_TRUE(verdict.violations.empty()) << verdict.violations.front().sentence;
  std::optional<rules::AllowedEvent> toss;
  for (const auto& a : verdict.allowed) {
    if (a.what == "toss") toss = a;
  }
  ASSERT_TRUE(toss);
  LogReader reader(log);
  LogStep step;
  int flight_steps = 0;
  std::optional<double> caught_s;  // the catch's first touch
  while (reader.Next(&step)) {
    if (step.t_s <= toss->t_start_s || step.t_s >= toss->t_end_s) continue;
    const bool touched = std::any_of(
        step.contacts.begin(), step.contacts.end(),
        [](const LogContact& c) { return c.normal_force_n > rules::RuleConfig{}.contact_force_n; });
    if (touched && !caught_s) caught_s = step.t_s;
    if (!caught_s) ++flight_steps;
    EXPECT_TRUE(touched || !caught_s) << "the catch let go at t = " << step.t_s << " s";
  }
  EXPECT_GT(flight_steps, min_flight_s / 0.02);
  EXPECT_GT((caught_s ? *caught_s : toss->t_end_s) - toss->t_start_s, min_flight_s);
}

TEST(TossStrategy, TurnsTheGelatinBoxAQuarterTurnInFlightAndCatchesIt) {
  const fs::path log = fs::temp_directory_path() / "ihm_toss_gelatin.jsonl";
  const Task task = ReadTask(kSuite / "009_gelatin_box-pivot-90.json");
  const TrialRecord r = RunToss(task, log);
  ASSERT_TRUE(r.outcome == std::nullopt || *r.outcome == Outcome::kSuccess) << r.cause;
  ASSERT_TRUE(r.reached);
  const double turned_deg =
      PivotStrategy::TurnAboutZ(task.initial.X_OH->inverse(), r.reached->X_OH->inverse()) * 180 /
      M_PI;
  EXPECT_NEAR(turned_deg, -90.0, 5.0);
  EXPECT_LT((r.reached->X_OH->translation() - task.desired.X_OH->translation()).norm(), 0.005);

  ExpectOneCleanFlight(log, 0.1);
}

// A cracker box caught a quarter turn from hanging slipped back its whole turn in the pads while
// the hand braked (52 % err_or). The open hand turns in flight so that the box is caught
// hanging below the grasp axis, and the turn stays made; without that it is lost.
TEST(TossStrategy, CatchesASpinHangingSoThatTheBrakeKeepsTheTurn) {
  const Task task = ReadTask(kSuite / "003_cracker_box-pivot-90.json");
  const auto turned_deg = [&](const TrialRecord& r) {
    return PivotStrategy::TurnAboutZ(task.initial.X_OH->inverse(), r.reached->X_OH->inverse()) *
           180 / M_PI;
  };
  const fs::path log = fs::temp_directory_path() / "ihm_toss_hang.jsonl";
  const TrialRecord hanging = RunToss(task, log, {}, "open_air_franka.json");
  ASSERT_TRUE(hanging.outcome == std::nullopt || *hanging.outcome == Outcome::kSuccess)
      << hanging.cause;
  ASSERT_TRUE(hanging.reached);
  EXPECT_NEAR(turned_deg(hanging), -90.0, 5.0);
  EXPECT_GT(std::abs(hanging.extra["strategy_report"]["hand_turn_in_flight_deg"].get<double>()),
            10.0)
      << hanging.extra.dump();
  ExpectOneCleanFlight(log, 0.1);

  const TrialRecord level = RunToss(task, log, {{"hang_at_catch", false}}, "open_air_franka.json");
  ASSERT_TRUE(level.reached) << level.cause;
  EXPECT_GT(turned_deg(level), -45.0);
}

// Spun about its grasp axis, a banana would tumble about 20° off it in the quarter turn's flight
// (Euler's equations on its inertia), and was caught tilted: 80 % err_or. The turn is regrasped in
// flight instead, thrown without spin.
TEST(TossStrategy, ATurnThatWouldTumbleIsRegrasped) {
  const fs::path log = fs::temp_directory_path() / "ihm_toss_tumble.jsonl";
  const Task task = ReadTask(kSuite / "011_banana-pivot-90.json");
  // Its way round within the wrist's force takes 1.3 s in flight, over the default limit.
  const TrialRecord over_limit = RunToss(task, log);
  ASSERT_TRUE(over_limit.outcome);
  EXPECT_EQ(*over_limit.outcome, Outcome::kInfeasible);
  EXPECT_NE(over_limit.cause.find("s in flight (max_flight_s 1.2"), std::string::npos)
      << over_limit.cause;
  const TrialRecord r = RunToss(task, log, {{"max_flight_s", 1.4}});
  ASSERT_TRUE(r.outcome == std::nullopt || *r.outcome == Outcome::kSuccess) << r.cause;
  EXPECT_EQ(r.extra["strategy_report"]["regrasp"], true) << r.extra.dump();
  ASSERT_TRUE(r.reached);
  EXPECT_LT((r.reached->X_OH->translation() - task.desired.X_OH->translation()).norm(), 0.005);
  EXPECT_LT(r.reached->X_OH->rotation().angularDistance(task.desired.X_OH->rotation()),
            5 * M_PI / 180);

  // A box spun about its grasp axis, a principal one, does not tumble: it is spun.
  const TrialRecord box = RunToss(ReadTask(kSuite / "009_gelatin_box-pivot-90.json"), log);
  EXPECT_EQ(box.extra["strategy_report"]["regrasp"], false) << box.extra.dump();
}

// Beside the table edge, a screwdriver that has not turned its 60° by the time it falls back
// past the release: followed further down, it landed on the floor and was pressed into it for
// the final hold. It is caught before it lands, braked clear of the table, and from the release
// on it touches nothing but the hand (a task from `ihmbench tasks generate --seed 7`).
TEST(TossStrategy, ASpinBesideATableIsCaughtAndBrakedClearOfIt) {
  const fs::path log = fs::temp_directory_path() / "ihm_toss_table.jsonl";
  const Task task =
      ReadTask(kRoot / "tests" / "data" / "tasks" / "043_phillips_screwdriver-pivot-60.json");
  const TrialRecord r = RunToss(task, log, {}, "table_edge.json");
  ASSERT_TRUE(r.outcome == std::nullopt || *r.outcome == Outcome::kSuccess) << r.cause;
  const rules::Verdict verdict = rules::CheckLog(log);
  EXPECT_TRUE(verdict.violations.empty()) << verdict.violations.front().sentence;
  double released_s = -1.0;
  for (const auto& a : verdict.allowed) {
    if (a.what == "toss") released_s = a.t_start_s;
  }
  ASSERT_GT(released_s, 0.0);
  LogReader reader(log);
  LogStep step;
  while (reader.Next(&step)) {
    if (step.t_s < released_s) continue;
    for (const LogContact& c : step.contacts) {
      const bool hand = c.a.rfind("hand0/", 0) == 0 || c.b.rfind("hand0/", 0) == 0;
      EXPECT_TRUE(hand || c.normal_force_n <= rules::RuleConfig{}.contact_force_n)
          << c.a << " on " << c.b << " at t = " << step.t_s << " s";
    }
  }
}

// Half a turn about the approach axis: the pads change sides. The hand backs off the box in
// flight, turns and comes in again; the box touches nothing between release and catch.
TEST(TossStrategy, FlipsTheGelatinBoxByARegraspInFlight) {
  const fs::path log = fs::temp_directory_path() / "ihm_toss_flip.jsonl";
  const Task task = ReadTask(kSuite / "009_gelatin_box-flip-180.json");
  const TrialRecord r = RunToss(task, log);
  ASSERT_TRUE(r.outcome == std::nullopt || *r.outcome == Outcome::kSuccess) << r.cause;
  ASSERT_TRUE(r.reached);
  EXPECT_LT((r.reached->X_OH->translation() - task.desired.X_OH->translation()).norm(), 0.005);
  EXPECT_LT(r.reached->X_OH->rotation().angularDistance(task.desired.X_OH->rotation()),
            5 * M_PI / 180);
  ASSERT_TRUE(r.extra.contains("strategy_report")) << r.extra.dump();
  const auto& report = r.extra["strategy_report"];
  EXPECT_EQ(report["regrasp"], true);
  EXPECT_LE(report["flight_s"].get<double>(), 1.2);
  ExpectOneCleanFlight(log, 0.5);
}

// The open hand goes round the falling object on the wrist's force: following the fall takes g
// of the palm's acceleration, and the way round must leave it the rest. The banana's quarter
// turn, regrasped (it would tumble), asked for 1.4 times what the wrist can give, and the hand
// lagged its way; its legs are now slowed, so its flight needs 1.3 s (allowed here).
TEST(TossStrategy, TheWayRoundAsksNoMoreOfTheWristThanItCanGive) {
  const Task task = ReadTask(kSuite / "011_banana-pivot-90.json");
  const fs::path log = fs::temp_directory_path() / "ihm_toss_wrist.jsonl";
  const TrialRecord r = RunToss(task, log, {{"max_flight_s", 1.4}});
  ASSERT_TRUE(r.outcome == std::nullopt || *r.outcome == Outcome::kSuccess) << r.cause;
  const auto& way = r.extra["strategy_report"]["way_round"];
  ASSERT_GE(way.size(), 3u) << r.extra.dump();
  // The object's orientation as the flight begins (a regrasped object is thrown without a turn).
  Eigen::Quaterniond R_WO = Eigen::Quaterniond::Identity();
  {
    LogReader reader(log);
    LogStep step;
    while (reader.Next(&step)) {
      if (step.phase == Phase::kExecute) {
        R_WO = step.X_WB.at("object").rotation();
        break;
      }
    }
  }
  const Eigen::Vector3d g_O = R_WO.inverse() * Eigen::Vector3d(0, 0, -9.81);
  const fixtures::GripperModel m = ihm::testing::GripperPreset("yumi_smart_gripper");
  const Eigen::Vector3d palm_H = fixtures::X_HPalm(m).translation();
  const auto pose_of = [](const nlohmann::ordered_json& j) {
    const auto& p = j["position"];
    const auto& q = j["orientation_wxyz"];
    return Pose(Eigen::Vector3d(p[0], p[1], p[2]),
                Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized());
  };
  double largest = 0.0;
  for (std::size_t k = 0; k + 1 < way.size(); ++k) {
    const Pose a = pose_of(way[k]["X_OH"]), b = pose_of(way[k + 1]["X_OH"]);
    const double leg_s = way[k + 1]["t_s"].get<double>() - way[k]["t_s"].get<double>();
    const double h = leg_s / 200;
    for (int i = 1; i < 200; ++i) {
      const auto palm_O = [&](int j) { return internal::Between(a, b, j / 200.0) * palm_H; };
      const Eigen::Vector3d a_O = (palm_O(i + 1) - 2 * palm_O(i) + palm_O(i - 1)) / (h * h);
      largest = std::max(largest, (a_O + g_O).norm());
    }
  }
  const double wrist_m_s2 = m.wrist_max_force_n / (m.wrist_mass_kg + 2 * m.finger_mass_kg);
  EXPECT_LE(largest, 0.9 * wrist_m_s2 * 1.01) << "of " << wrist_m_s2;
  EXPECT_GT(r.extra["strategy_report"]["flight_s"].get<double>(), 1.2);
}

// Turned a quarter turn in the open hand, the banana's far end swings into a finger: a planar
// task (spun whatever its stray, never regrasped) is then infeasible, where its spin had
// dropped the banana in every trial of the planar suites.
TEST(TossStrategy, ASpinThatWouldStrikeTheOpenHandIsNotThrown) {
  const Task task =
      ReadTask(kRoot / "scenes" / "tasks" / "planar" / "011_banana" / "pivot-90.json");
  const TrialRecord r = RunToss(task, fs::temp_directory_path() / "ihm_toss_strike.jsonl");
  ASSERT_TRUE(r.outcome);
  EXPECT_EQ(*r.outcome, Outcome::kInfeasible) << r.cause;
  EXPECT_NE(r.cause.find("would strike it"), std::string::npos) << r.cause;
  // Its 60° turn clears the hand, and is spun.
  const TrialRecord sixty =
      RunToss(ReadTask(kRoot / "scenes" / "tasks" / "planar" / "011_banana" / "pivot-60.json"),
              fs::temp_directory_path() / "ihm_toss_strike.jsonl");
  EXPECT_TRUE(sixty.outcome == std::nullopt || *sixty.outcome == Outcome::kSuccess) << sixty.cause;
}

// The pads' friction must carry the object's weight and the throw's push with a margin of 1.5:
// in the YuMi's 20 N a 97 g gelatin box is tossed, the same box made to weigh 1 kg is not
// (a 0.67 kg hammer twisted out of the pads mid-throw), for a spin or a regrasp alike.
TEST(TossStrategy, ThrowsOnlyWhatTheGripCanThrow) {
  for (const char* name : {"009_gelatin_box-pivot-60.json", "009_gelatin_box-flip-180.json"}) {
    Task task = ReadTask(kSuite / name);
    const TrialRecord light = RunToss(task, fs::temp_directory_path() / "ihm_toss_light.jsonl");
    EXPECT_TRUE(light.outcome == std::nullopt || *light.outcome == Outcome::kSuccess)
        << name << ": " << light.cause;
    task.object.mass_kg = 1.0;
    const TrialRecord heavy = RunToss(task, fs::temp_directory_path() / "ihm_toss_heavy.jsonl");
    ASSERT_TRUE(heavy.outcome) << name;
    EXPECT_EQ(*heavy.outcome, Outcome::kInfeasible) << name << ": " << heavy.cause;
    EXPECT_NE(heavy.cause.find("cannot throw the object"), std::string::npos) << heavy.cause;
  }
}

// The Robotiq's 235 N would drive its open pads into the flying can at several m/s (Bullet then
// threw the can: a divergence). The catch closes with at most 40 N and grips fully once caught.
TEST(TossStrategy, TheRobotiqCatchesWithoutSlammingItsPads) {
  Scene scene = ReadScene(kRoot / "scenes" / "open_air.json");
  scene.grippers[0].preset = "robotiq_2f85";
  const Task task =
      ReadTask(kRoot / "tests" / "data" / "tasks" / "007_tuna_fish_can-pivot-30-robotiq.json");
  const fs::path log = fs::temp_directory_path() / "ihm_toss_robotiq.jsonl";
  const TrialRecord r = RunToss(task, log, {}, scene);
  ASSERT_TRUE(r.outcome == std::nullopt || *r.outcome == Outcome::kSuccess) << r.cause;
  ASSERT_TRUE(r.reached);
  const double turned_deg =
      PivotStrategy::TurnAboutZ(task.initial.X_OH->inverse(), r.reached->X_OH->inverse()) * 180 /
      M_PI;
  EXPECT_NEAR(turned_deg, -30.0, 5.0);
  ExpectOneCleanFlight(log, 0.1);
}

// A ledge 6 cm over the object leaves no room for the spin's 7.7 cm rise: infeasible, where
// auto then pivots instead.
TEST(TossStrategy, ASpinNeedsRoomAbove) {
  const Scene scene = testing::WithLedgeOver(ReadScene(kRoot / "scenes" / "open_air.json"), 0.06);
  const TrialRecord r = RunToss(ReadTask(kSuite / "009_gelatin_box-pivot-90.json"),
                                fs::temp_directory_path() / "ihm_toss_ledge.jsonl", {}, scene);
  ASSERT_TRUE(r.outcome);
  EXPECT_EQ(*r.outcome, Outcome::kInfeasible) << r.cause;
  EXPECT_NE(r.cause.find("no room to toss"), std::string::npos) << r.cause;
}

// The banana's slide, which push cannot make (its widening cross-section catches the loosened
// pads, docs/strategies.md): regrasped in flight, 2 cm further along, touching nothing in between.
TEST(TossStrategy, SlidesTheBananaByARegraspInFlight) {
  const fs::path log = fs::temp_directory_path() / "ihm_toss_slide.jsonl";
  const Task task = ReadTask(kSuite / "011_banana-slide-0.02.json");
  const TrialRecord r = RunToss(task, log, {}, "table_edge.json");
  ASSERT_TRUE(r.outcome == std::nullopt || *r.outcome == Outcome::kSuccess) << r.cause;
  ASSERT_TRUE(r.reached);
  EXPECT_LT((r.reached->X_OH->translation() - task.desired.X_OH->translation()).norm(), 0.003);
  // The pads closing on its curve tilt it 4–5° about the approach axis (with setup noise: 1–2°).
  EXPECT_LT(r.reached->X_OH->rotation().angularDistance(task.desired.X_OH->rotation()),
            6 * M_PI / 180);
  ASSERT_TRUE(r.extra.contains("strategy_report")) << r.extra.dump();
  EXPECT_EQ(r.extra["strategy_report"]["regrasp"], true);
  ExpectOneCleanFlight(log, 0.3);
}

// A regrasp's throw goes up tens of centimetres: under a ledge 30 cm over the object there is no
// room, and a change of 2 mm is not worth a throw.
TEST(TossStrategy, ARegraspNeedsRoomAndAChangeWorthTheThrow) {
  const Scene scene = testing::WithLedgeOver(ReadScene(kRoot / "scenes" / "open_air.json"), 0.3);
  const Task slide = ReadTask(kSuite / "009_gelatin_box-slide-0.02.json");
  const TrialRecord under_ledge =
      RunToss(slide, fs::temp_directory_path() / "ihm_toss_slide_ledge.jsonl", {}, scene);
  ASSERT_TRUE(under_ledge.outcome);
  EXPECT_EQ(*under_ledge.outcome, Outcome::kInfeasible) << under_ledge.cause;
  EXPECT_NE(under_ledge.cause.find("no room to toss"), std::string::npos) << under_ledge.cause;
  Task small = slide;
  const Eigen::Vector3d move =
      slide.desired.X_OH->translation() - slide.initial.X_OH->translation();
  small.desired.X_OH =
      Pose(slide.initial.X_OH->translation() + move * 0.2, slide.desired.X_OH->rotation());
  const TrialRecord tiny = RunToss(small, fs::temp_directory_path() / "ihm_toss_slide_tiny.jsonl");
  ASSERT_TRUE(tiny.outcome);
  EXPECT_EQ(*tiny.outcome, Outcome::kInfeasible) << tiny.cause;
  EXPECT_NE(tiny.cause.find("too small to toss"), std::string::npos) << tiny.cause;
}

// The toy airplane held by its tail, set up with seed 5's noise (1 mm, 0.01 rad): the left
// finger's outer face lies 3 mm from a part of it, which the finger struck as it opened at the
// release (31 N), kicking the airplane 19 cm sideways into the wall beside it (R-regrasp).
// Opening there is refused.
TEST(TossStrategy, DoesNotOpenIntoThePartBehindAFinger) {
  const Task task =
      ReadTask(kRoot / "tests" / "data" / "tasks" / "072-a_toy_airplane-slide-0.03.json");
  const TrialRecord r =
      RunNoisyToss(task, fs::temp_directory_path() / "ihm_toss_airplane.jsonl", 5, "wall.json");
  ASSERT_TRUE(r.outcome);
  EXPECT_EQ(*r.outcome, Outcome::kInfeasible) << r.cause;
  EXPECT_NE(r.cause.find("would strike the object"), std::string::npos) << r.cause;
}

// The fork's 3 cm slide, regrasped in flight over the table-edge scene's table: braked to rest,
// the caught fork's tines lay on the table with 0.03 N through the final hold (R-hold). A caught
// object still pressing on a fixture is lifted off it by 1 cm before the final hold.
TEST(TossStrategy, LiftsACaughtObjectOffTheTableBeforeTheFinalHold) {
  const Task task = ReadTask(kRoot / "tests" / "data" / "tasks" / "030_fork-slide-0.03.json");
  const fs::path log = fs::temp_directory_path() / "ihm_toss_fork_table.jsonl";
  const TrialRecord r = RunNoisyToss(task, log, 0, "table_edge.json");
  ASSERT_TRUE(r.outcome == std::nullopt || *r.outcome == Outcome::kSuccess) << r.cause;
  ASSERT_TRUE(r.reached);
  EXPECT_LT((r.reached->X_OH->translation() - task.desired.X_OH->translation()).norm(), 0.003);
  ExpectOneCleanFlight(log, 0.2);
  LogReader reader(log);
  LogStep step;
  int final_hold_steps = 0;
  while (reader.Next(&step)) {
    if (step.phase != Phase::kHoldFinal) continue;
    ++final_hold_steps;
    for (const LogContact& c : step.contacts)
      EXPECT_TRUE(c.a != "table" && c.b != "table") << "on the table at t = " << step.t_s << " s";
  }
  EXPECT_GT(final_hold_steps, 400);
}

// A planar task's slide: Box2D's pads do not carry a release and a catch at another grasp (the
// gelatin box's 2 cm slide ended where it began), so neither engine regrasps it; push does it.
TEST(TossStrategy, APlanarSlideIsNotRegrasped) {
  const Task task =
      ReadTask(kRoot / "scenes" / "tasks" / "planar" / "011_banana" / "slide-0.02.json");
  ASSERT_TRUE(task.planar);
  const TrialRecord r =
      RunToss(task, fs::temp_directory_path() / "ihm_toss_planar.jsonl", {}, "table_edge.json");
  ASSERT_TRUE(r.outcome);
  EXPECT_EQ(*r.outcome, Outcome::kInfeasible) << r.cause;
  EXPECT_NE(r.cause.find("planar task is not regrasped"), std::string::npos) << r.cause;
}

TEST(TossStrategy, FlipsAreNotTossedWithoutRegraspNorOverTheFlightLimit) {
  const Task flip = ReadTask(kSuite / "009_gelatin_box-flip-180.json");
  const TrialRecord no_regrasp =
      RunToss(flip, fs::temp_directory_path() / "ihm_toss_flip_off.jsonl", {{"regrasp", false}});
  ASSERT_TRUE(no_regrasp.outcome);
  EXPECT_EQ(*no_regrasp.outcome, Outcome::kInfeasible);
  EXPECT_NE(no_regrasp.cause.find("with regrasp off"), std::string::npos) << no_regrasp.cause;
  const TrialRecord too_long = RunToss(
      flip, fs::temp_directory_path() / "ihm_toss_flip_short.jsonl", {{"max_flight_s", 0.3}});
  ASSERT_TRUE(too_long.outcome);
  EXPECT_EQ(*too_long.outcome, Outcome::kInfeasible);
  EXPECT_NE(too_long.cause.find("in flight"), std::string::npos) << too_long.cause;
  EXPECT_THROW(TossStrategy::FromParams({{"regrasp", "yes"}}, "test"), InputError);
}

// Within the hardware's limits (docs/hardware.md). A regrasp in flight needs the pads to open their
// full stroke and close again, and the way round: far longer than a real arm's throw gives.
TEST(TossStrategy, WithinTheHardwaresLimitsAFlipIsInfeasibleWithTheFigures) {
  const Task flip = ReadTask(kSuite / "003_cracker_box-flip-180.json");
  const TrialRecord r =
      RunTossOnHardware(flip, fs::temp_directory_path() / "ihm_toss_hw_flip.jsonl", {},
                        ReadScene(kRoot / "scenes" / "open_air_franka.json"));
  ASSERT_TRUE(r.outcome);
  EXPECT_EQ(*r.outcome, Outcome::kInfeasible);
  EXPECT_NE(r.cause.find("its regrasp in flight needs"), std::string::npos) << r.cause;
  EXPECT_NE(r.cause.find("at the franka_hand's 100 mm/s"), std::string::npos) << r.cause;
  EXPECT_NE(r.cause.find("the franka_panda arm's 1.53 m/s throw gives 0.31 s"), std::string::npos)
      << r.cause;
}

// A YuMi's arm accelerates at 11 m/s²: too little over g to follow the falling object.
TEST(TossStrategy, WithinTheHardwaresLimitsAYuMiCannotFollowTheFall) {
  const TrialRecord r = RunTossOnHardware(ReadTask(kSuite / "009_gelatin_box-pivot-30.json"),
                                          fs::temp_directory_path() / "ihm_toss_hw_yumi.jsonl", {},
                                          ReadScene(kRoot / "scenes" / "open_air.json"));
  ASSERT_TRUE(r.outcome);
  EXPECT_EQ(*r.outcome, Outcome::kInfeasible);
  EXPECT_NE(r.cause.find("follow the object's fall"), std::string::npos) << r.cause;
  EXPECT_NE(r.cause.find("yumi_irb14000 arm accelerates it at 9.90 m/s^2"), std::string::npos)
      << r.cause;
}

// A Franka spins the cracker box's 30° within its arm's and fingers' limits: the throw at most
// 1.53 m/s, the pads opened a few millimetres and closed at 0.1 m/s; its 60° needs the hand to turn
// faster than the arm's 2.5 rad/s in the flight it can throw.
TEST(TossStrategy, WithinTheHardwaresLimitsAFrankaSpinsAThirtyDegreeTurnOnly) {
  const Scene franka = ReadScene(kRoot / "scenes" / "open_air_franka.json");
  const fs::path log = fs::temp_directory_path() / "ihm_toss_hw_franka.jsonl";
  const Task task = ReadTask(kSuite / "003_cracker_box-pivot-30.json");
  const TrialRecord r = RunTossOnHardware(task, log, {}, franka);
  ASSERT_TRUE(r.reached) << r.cause;
  EXPECT_EQ(*r.limits, "hardware");
  const double turned_deg =
      PivotStrategy::TurnAboutZ(task.initial.X_OH->inverse(), r.reached->X_OH->inverse()) * 180 /
      M_PI;
  // Thrown for the longest flight the arm gives (0.31 s) and caught as the pads reach the box.
  EXPECT_NEAR(turned_deg, -30.0, 5.0);
  EXPECT_NEAR(r.extra["strategy_report"].at("flight_s").get<double>(), 2 * 0.9 * 1.7 / 9.81,
              1e-9);  // 90 % of 1.7 m/s, up and down
  ExpectOneCleanFlight(log, 0.2);
  LogReader reader(log);
  LogStep step, previous;
  bool first = true;
  double fastest_m_s = 0.0, fastest_pads_m_s = 0.0;
  while (reader.Next(&step)) {
    if (!first) {
      const double dt = step.t_s - previous.t_s;
      fastest_m_s = std::max(fastest_m_s, (step.X_WB.at("hand0/palm").translation() -
                                           previous.X_WB.at("hand0/palm").translation())
                                                  .norm() /
                                              dt);
      // The way the drive moves them (a caught object may knock gripping pads apart).
      const double closing_m_s = (previous.grippers[0].width_m - step.grippers[0].width_m) / dt;
      fastest_pads_m_s = std::max(fastest_pads_m_s,
                                  previous.grippers[0].force_n > 0.0 ? closing_m_s : -closing_m_s);
    }
    previous = step;
    first = false;
  }
  EXPECT_LT(fastest_m_s, 1.7 * 1.05);
  EXPECT_LT(fastest_pads_m_s, 0.1 * 1.1);  // the released box nudges the opening pads a little
  const TrialRecord sixty =
      RunTossOnHardware(ReadTask(kSuite / "003_cracker_box-pivot-60.json"), log, {}, franka);
  ASSERT_TRUE(sixty.outcome);
  EXPECT_EQ(*sixty.outcome, Outcome::kInfeasible);
  EXPECT_NE(sixty.cause.find("the arm turns it at most 2.25 rad/s"), std::string::npos)
      << sixty.cause;
}

}  // namespace
// The toss plans with the scene's gravity, not Earth's: under half of it the same Franka throw
// flies twice as long, and with none there is nothing to bring the object back.
TEST(TossStrategy, PlansWithTheScenesGravity) {
  Scene half_g = ReadScene(kRoot / "scenes" / "open_air_franka.json");
  half_g.physics.gravity_W = Eigen::Vector3d(0, 0, -9.81 / 2);
  const Task task = ReadTask(kSuite / "003_cracker_box-pivot-30.json");
  const TrialRecord r =
      RunTossOnHardware(task, fs::temp_directory_path() / "ihm_toss_half_g.jsonl", {}, half_g);
  ASSERT_TRUE(r.reached) << r.cause;
  EXPECT_NEAR(r.extra["strategy_report"].at("flight_s").get<double>(), 2 * 0.9 * 1.7 / (9.81 / 2),
              1e-9);
  Scene no_g = half_g;
  no_g.physics.gravity_W.setZero();
  const TrialRecord none =
      RunTossOnHardware(task, fs::temp_directory_path() / "ihm_toss_no_g.jsonl", {}, no_g);
  ASSERT_TRUE(none.outcome);
  EXPECT_EQ(*none.outcome, Outcome::kInfeasible);
  EXPECT_NE(none.cause.find("needs gravity"), std::string::npos) << none.cause;
}

}  // namespace ihm::strategies
