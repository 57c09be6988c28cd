#include "strategies/push_strategy.h"

#include <algorithm>
#include <filesystem>

#include <gtest/gtest.h>

#include "core/input_error.h"
#include "core/log.h"
#include "core/mesh_io.h"
#include "rules/rule_checker.h"
#include "sim/bullet/bullet_world.h"
#include "strategies/internal/motion.h"
#include "strategies/pivot_strategy.h"
#include "tests/support/grippers.h"
#include "tests/support/protocol_record.h"
#include "trial/protocol.h"

namespace ihm::strategies {
namespace {

namespace fs = std::filesystem;
const fs::path kRoot = IHM_SOURCE_ROOT;
const fs::path kSuite = kRoot / "scenes" / "tasks" / "primitives";

// `pusher` is "push" (a fixture) or "bimanual" (the second hand).
TrialRecord RunPushIn(const Task& task, const Scene& scene, const fs::path& log,
                      const std::string& pusher = "push",
                      const nlohmann::ordered_json& params = {}) {
  auto strategy = MakeStrategy(pusher, params, "test");
  trial::TrialOptions options;
  options.log_file = log;
  MeshCache meshes;
  return testing::RunProtocolRecord(task, scene, *strategy, {}, sim::MakeBulletWorld, options,
                                    meshes);
}

TrialRecord RunPush(const Task& task, const std::string& scene_file, const fs::path& log,
                    const std::string& pusher = "push") {
  return RunPushIn(task, ReadScene(kRoot / "scenes" / scene_file), log, pusher);
}

// The rules find no violation in the log, and see the allowed behaviour `allowed` (a "push").
void ExpectNoViolationAnd(const fs::path& log, const std::string& allowed) {
  const rules::Verdict verdict = rules::CheckLog(log);
  EXPECT_TRUE(verdict.violations.empty()) << verdict.violations.front().sentence;
  const bool seen = std::any_of(verdict.allowed.begin(), verdict.allowed.end(),
                                [&](const auto& a) { return a.what == allowed; });
  EXPECT_TRUE(seen) << "no allowed " << allowed;
}

// A wall-type box fixture added to the scene, its centre at p_W.
const FixtureSpec& AddWall(Scene& scene, const std::string& name, const Eigen::Vector3d& size_m,
                           const Eigen::Vector3d& p_W) {
  FixtureSpec wall;
  wall.name = name;
  wall.type = "wall";
  wall.size_m = size_m;
  wall.X_WF = Pose::FromTranslation(p_W);
  scene.fixtures.push_back(wall);
  return scene.fixtures.back();
}

TEST(PushStrategy, SlidesTheCrackerBoxGraspFourCentimetresAgainstTheTable) {
  const fs::path log = fs::temp_directory_path() / "ihm_push_cracker.jsonl";
  const Task task = ReadTask(kSuite / "003_cracker_box-slide-0.04.json");
  const TrialRecord r = RunPush(task, "table_edge_franka.json", log);
  ASSERT_TRUE(r.outcome == std::nullopt || *r.outcome == Outcome::kSuccess) << r.cause;
  ASSERT_TRUE(r.reached);
  const double slid = (r.reached->X_OH->translation() - task.initial.X_OH->translation()).norm();
  EXPECT_NEAR(slid, 0.04, 0.004);
  EXPECT_LT((r.reached->X_OH->translation() - task.desired.X_OH->translation()).norm(), 0.004);
  // Pushing against the table while the hand keeps contact is allowed, and seen as a push.
  ExpectNoViolationAnd(log, "push");
}

// The largest normal force the fixture `name` put on the object in the log, and the hand 0
// palm's positions while it did.
struct FixturePush {
  double peak_n = 0.0;
  std::vector<Eigen::Vector3d> palm_W;
};
FixturePush PushedBy(const fs::path& log_file, const std::string& name) {
  FixturePush push;
  LogReader log(log_file);
  LogStep step;
  while (log.Next(&step)) {
    double force = 0.0;
    for (const LogContact& c : step.contacts)
      force += c.a == name || c.b == name ? c.normal_force_n : 0.0;
    push.peak_n = std::max(push.peak_n, force);
    if (force > 1.0) push.palm_W.push_back(step.X_WB.at("hand0/palm").translation());
  }
  return push;
}

// Against a wall the object's end is pushed sideways, the closing axis vertical.
TEST(PushStrategy, SlidesTheCrackerBoxGraspAgainstAWall) {
  const fs::path log = fs::temp_directory_path() / "ihm_push_wall.jsonl";
  const Task task = ReadTask(kSuite / "003_cracker_box-slide-0.04.json");
  const TrialRecord r = RunPushIn(task, ReadScene(kRoot / "scenes" / "wall_franka.json"), log,
                                  "push", {{"fixture", "wall"}});
  ASSERT_TRUE(r.outcome == std::nullopt || *r.outcome == Outcome::kSuccess) << r.cause;
  ASSERT_TRUE(r.reached);
  EXPECT_LT((r.reached->X_OH->translation() - task.desired.X_OH->translation()).norm(), 0.004);
  const FixturePush push = PushedBy(log, "wall");
  EXPECT_GT(push.peak_n, 5.0);
  ASSERT_GE(push.palm_W.size(), 2u);
  // The hand moved towards the wall (+x), not down, while the wall pushed back.
  const Eigen::Vector3d moved = push.palm_W.back() - push.palm_W.front();
  EXPECT_GT(moved.x(), 0.02);
  EXPECT_LT(std::abs(moved.z()), 0.005);
  ExpectNoViolationAnd(log, "push");
}

// A peg's 2 cm top carries the box's end; the hand passes beside the peg once the slide takes it
// below the top.
TEST(PushStrategy, SlidesTheCrackerBoxGraspOnAPegsTop) {
  const fs::path log = fs::temp_directory_path() / "ihm_push_peg.jsonl";
  const Task task = ReadTask(kSuite / "003_cracker_box-slide-0.05.json");
  const TrialRecord r = RunPushIn(task, ReadScene(kRoot / "scenes" / "peg_franka.json"), log,
                                  "push", {{"fixture", "peg"}});
  ASSERT_TRUE(r.outcome == std::nullopt || *r.outcome == Outcome::kSuccess) << r.cause;
  ASSERT_TRUE(r.reached);
  EXPECT_LT((r.reached->X_OH->translation() - task.desired.X_OH->translation()).norm(), 0.004);
  EXPECT_GT(PushedBy(log, "peg").peak_n, 5.0);
  EXPECT_EQ(PushedBy(log, "floor").peak_n, 0.0);
  const rules::Verdict verdict = rules::CheckLog(log);
  EXPECT_TRUE(verdict.violations.empty()) << verdict.violations.front().sentence;
}

TEST(PushStrategy, AFixtureThatCannotCarryThePushIsInfeasible) {
  const Task slide = ReadTask(kSuite / "003_cracker_box-slide-0.04.json");
  const Scene wall = ReadScene(kRoot / "scenes" / "wall_franka.json");
  const fs::path log = fs::temp_directory_path() / "ihm_push_bad_fixture.jsonl";
  TrialRecord r = RunPushIn(slide, wall, log, "push", {{"fixture", "shelf"}});
  ASSERT_TRUE(r.outcome);
  EXPECT_EQ(*r.outcome, Outcome::kInfeasible);
  EXPECT_NE(r.cause.find("no fixture named 'shelf'"), std::string::npos) << r.cause;
  // Turning the grasp needs a top to stand the object on, not a wall.
  const Task turn = ReadTask(kSuite / "003_cracker_box-pivot-30.json");
  r = RunPushIn(turn, wall, log, "push", {{"fixture", "wall"}});
  ASSERT_TRUE(r.outcome);
  EXPECT_EQ(*r.outcome, Outcome::kInfeasible);
  EXPECT_NE(r.cause.find("needs a wide top"), std::string::npos) << r.cause;
  // Without a name, the floor below is preferred to the wall.
  r = RunPushIn(slide, wall, log);
  ASSERT_TRUE(r.outcome == std::nullopt || *r.outcome == Outcome::kSuccess) << r.cause;
  EXPECT_GT(PushedBy(log, "floor").peak_n, 0.2);
  EXPECT_EQ(PushedBy(log, "wall").peak_n, 0.0);
}

// Without a name the supports are tried in turn: the floor first, but a 6 cm ledge over it
// blocks the way down, so the push goes to the ledge.
TEST(PushStrategy, WhereTheWayToTheFloorIsBlockedTheLedgeAboveIt) {
  const fs::path log = fs::temp_directory_path() / "ihm_push_ledge.jsonl";
  Scene scene = ReadScene(kRoot / "scenes" / "table_edge_franka.json");
  FixtureSpec& ledge = scene.fixtures.front();  // the table, made a narrow ledge beside the object
  ledge.name = "ledge";
  ledge.type = "ledge";
  ledge.size_m = {0.06, 0.4, 0.02};
  ledge.X_WF = Pose::FromTranslation({0.5, 0.2, 0.15});
  const Task task = ReadTask(kSuite / "003_cracker_box-slide-0.04.json");
  const TrialRecord r = RunPushIn(task, scene, log);
  ASSERT_TRUE(r.outcome == std::nullopt || *r.outcome == Outcome::kSuccess) << r.cause;
  ASSERT_TRUE(r.reached);
  EXPECT_LT((r.reached->X_OH->translation() - task.desired.X_OH->translation()).norm(), 0.004);
  EXPECT_GT(PushedBy(log, "ledge").peak_n, 5.0);
  EXPECT_EQ(PushedBy(log, "floor").peak_n, 0.0);
}

TEST(PushStrategy, TheWayToTheTableGoesAroundAWallInBetween) {
  // The box starts 35 cm beyond the table's edge with a wall between: the straight way to the
  // table crosses the wall, the OMPL-planned one does not touch it.
  Scene scene = ReadScene(kRoot / "scenes" / "table_edge_franka.json");
  scene.X_WO_setup = Pose::FromTranslation({0.75, 0.0, 0.3});
  AddWall(scene, "wall", {0.02, 0.3, 0.3}, {0.55, 0.0, 0.41});
  const fs::path log = fs::temp_directory_path() / "ihm_push_wall.jsonl";
  const Task task = ReadTask(kSuite / "003_cracker_box-slide-0.04.json");
  const TrialRecord r = RunPushIn(task, scene, log);
  ASSERT_TRUE(r.outcome == std::nullopt || *r.outcome == Outcome::kSuccess) << r.cause;
  EXPECT_LT((r.reached->X_OH->translation() - task.desired.X_OH->translation()).norm(), 0.004);
  LogReader reader(log);
  LogStep step;
  int wall_contacts = 0, table_contacts = 0;
  while (reader.Next(&step)) {
    for (const LogContact& c : step.contacts) {
      wall_contacts += c.b == "wall" || c.a == "wall";
      table_contacts += c.b == "table" || c.a == "table";
    }
  }
  EXPECT_EQ(wall_contacts, 0);
  EXPECT_GT(table_contacts, 0);  // it did reach the table, behind the wall
}

TEST(PushStrategy, TheSecondHandsFingertipsCanBeTheSupport) {
  const fs::path log = fs::temp_directory_path() / "ihm_bimanual_cracker.jsonl";
  const Task task = ReadTask(kSuite / "003_cracker_box-slide-0.04.json");
  const TrialRecord r = RunPush(task, "two_hands_franka.json", log, "bimanual");
  ASSERT_TRUE(r.outcome == std::nullopt || *r.outcome == Outcome::kSuccess) << r.cause;
  ASSERT_TRUE(r.reached);
  EXPECT_LT((r.reached->X_OH->translation() - task.desired.X_OH->translation()).norm(), 0.005);
  // Hand 1 pushed with its fingertips from one side, never squeezed, and was gone for the final
  // hold: the rules see an allowed second-hand push and nothing else.
  ExpectNoViolationAnd(log, "second-hand push");

  const TrialRecord alone =
      RunPush(task, "table_edge_franka.json", fs::temp_directory_path() / "ihm_bimanual_one.jsonl",
              "bimanual");
  ASSERT_TRUE(alone.outcome);
  EXPECT_EQ(*alone.outcome, Outcome::kInfeasible);
  EXPECT_NE(alone.cause.find("needs a second hand"), std::string::npos) << alone.cause;
}

// A plate between the second hand's mount and the object: the straight way crosses it, the
// planned one goes round, and no logged pose of hand 1 overlaps it.
TEST(PushStrategy, TheSecondHandGoesRoundAPlateOnItsWay) {
  Scene scene = ReadScene(kRoot / "scenes" / "two_hands_franka.json");
  const FixtureSpec plate = AddWall(scene, "plate", {0.2, 0.01, 0.12}, {0.5, 0.14, 0.26});
  const fs::path log = fs::temp_directory_path() / "ihm_bimanual_plate.jsonl";
  const Task task = ReadTask(kSuite / "003_cracker_box-slide-0.04.json");
  const TrialRecord r = RunPushIn(task, scene, log, "bimanual");
  ASSERT_TRUE(r.outcome == std::nullopt || *r.outcome == Outcome::kSuccess) << r.cause;
  const std::vector<Box> hand1_H = internal::HandBoxes(
      fixtures::GripperFromSpec(scene.grippers[1], "scene", "grippers[1]"), 0.0);
  LogReader reader(log);
  LogStep step;
  int steps = 0;
  while (reader.Next(&step)) {
    const auto palm = step.X_WB.find("hand1/palm");
    ASSERT_NE(palm, step.X_WB.end());
    ++steps;
    EXPECT_FALSE(LoadCollides(palm->second, hand1_H, {{plate.X_WF, plate.size_m}}, 0.0))
        << "at t = " << step.t_s;
  }
  EXPECT_GT(steps, 100);
}

TEST(PushStrategy, ASlideTowardsThePalmIsInfeasible) {
  // The cracker box's 2 cm slide moves the hand back along its approach: the palm is there.
  const Task task = ReadTask(kSuite / "003_cracker_box-slide-0.02.json");
  const TrialRecord r =
      RunPush(task, "table_edge_franka.json", fs::temp_directory_path() / "ihm_push_palm.jsonl");
  ASSERT_TRUE(r.outcome);
  EXPECT_EQ(*r.outcome, Outcome::kInfeasible);
  EXPECT_NE(r.cause.find("mm past the object's end along the slide"), std::string::npos)
      << r.cause;  // the palm reaches past it
}

TEST(PushStrategy, NoSupportAFlipOrABimanualTurnIsInfeasible) {
  const Task slide = ReadTask(kSuite / "003_cracker_box-slide-0.04.json");
  TrialRecord r =
      RunPush(slide, "open_air_franka.json", fs::temp_directory_path() / "ihm_push_air.jsonl");
  ASSERT_TRUE(r.outcome);
  EXPECT_EQ(*r.outcome, Outcome::kInfeasible);
  EXPECT_NE(r.cause.find("no table, ledge, floor or peg below the object, nor a wall"),
            std::string::npos)
      << r.cause;

  const Task flip = ReadTask(kSuite / "009_gelatin_box-flip-180.json");
  r = RunPush(flip, "table_edge.json", fs::temp_directory_path() / "ihm_push_flip.jsonl");
  ASSERT_TRUE(r.outcome);
  EXPECT_EQ(*r.outcome, Outcome::kInfeasible);
  EXPECT_NE(r.cause.find("or turns it 5 degrees or more about the grasp axis"), std::string::npos)
      << r.cause;

  const Task turn = ReadTask(kSuite / "003_cracker_box-pivot-30.json");
  r = RunPush(turn, "two_hands_franka.json", fs::temp_directory_path() / "ihm_push_turn.jsonl",
              "bimanual");
  ASSERT_TRUE(r.outcome);
  EXPECT_EQ(*r.outcome, Outcome::kInfeasible);
  EXPECT_NE(r.cause.find("pushing slides the grasp along the pads"), std::string::npos) << r.cause;
}

// A turn about the grasp axis pushed against the table: the box stands on it while the loosened
// pads turn about the box.
TEST(PushStrategy, TurnsTheGelatinBoxGraspSixtyDegreesOnTheTable) {
  const fs::path log = fs::temp_directory_path() / "ihm_push_turn_gelatin.jsonl";
  const Task task = ReadTask(kSuite / "009_gelatin_box-pivot-60.json");
  const TrialRecord r = RunPush(task, "table_edge.json", log);
  ASSERT_TRUE(r.outcome == std::nullopt || *r.outcome == Outcome::kSuccess) << r.cause;
  ASSERT_TRUE(r.reached);
  const double turned_deg =
      PivotStrategy::TurnAboutZ(task.initial.X_OH->inverse(), r.reached->X_OH->inverse()) * 180 /
      M_PI;
  EXPECT_NEAR(turned_deg, -60.0, 4.0);
  EXPECT_LT((r.reached->X_OH->translation() - task.desired.X_OH->translation()).norm(), 0.006);
  ExpectNoViolationAnd(log, "push");
  // Turned, the box hangs below the grasp axis for the final hold: its centre of mass under the
  // axis, so its weight puts no torque on the pads.
  LogReader reader(log);
  LogStep step, last;
  while (reader.Next(&step)) last = step;
  const Pose X_WH = last.X_WB.at("hand0/palm"), X_WO = last.X_WB.at("object");
  const Eigen::Vector3d com_W =
      X_WO * VolumeCentroid(Transformed(LoadMesh(task.mesh_path()), task.object.X_MO.inverse()));
  const Eigen::Vector3d axis_W = X_WH.rotation() * Eigen::Vector3d::UnitZ(),
                        off_W = com_W - X_WH.translation();
  const Eigen::Vector3d lever_W = off_W - axis_W * axis_W.dot(off_W);
  EXPECT_LT(std::abs(axis_W.z()), 0.02);                              // the closing axis horizontal
  EXPECT_LT(lever_W.normalized().z(), -0.99) << lever_W.transpose();  // and the lever straight down
}

TEST(PushStrategy, TheHandsReachAlongADirectionIsItsFarthestBoxCorner) {
  const fixtures::GripperModel m = ihm::testing::GripperPreset("franka_hand");
  for (const Eigen::Vector3d& dir : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(-1, 0, 0),
                                     Eigen::Vector3d(0.6, 0.8, 0), Eigen::Vector3d(0, -0.6, 0.8)}) {
    double farthest = -1.0;
    for (const Box& box : internal::HandBoxes(m, 0.05)) {
      for (const Eigen::Vector3d& c : internal::BoxCorners(box))
        farthest = std::max(farthest, c.dot(dir));
    }
    EXPECT_NEAR(fixtures::HandReachAlong(m, 0.05, dir), farthest, 1e-12) << dir.transpose();
  }
  EXPECT_NEAR(fixtures::HandReachAlong(m, 0.05, Eigen::Vector3d::UnitX()), m.pad_size_m.x() / 2,
              1e-12);  // the fingertips
}

// A gelatin box grasp whose 3 cm slide rests the box's end on a rounded corner of its scan, 5 mm
// to the side of the slide's line through the pads (a grasp from the sampler, not in the suite).
Task GelatinBoxSlideOnACorner() {
  Task task = ReadTask(kSuite / "009_gelatin_box-slide-0.01.json");
  const Eigen::Quaterniond R_OH(0.9999642006965105, -0.001298269506792232, 0.0022910193983001425,
                                -0.008041333956093);
  task.initial.X_OH = Pose(Eigen::Vector3d(-0.036309, 0.002356, 0.014071), R_OH.normalized());
  task.desired.X_OH = Pose(Eigen::Vector3d(-0.036792, -0.027641, 0.013976), R_OH.normalized());
  task.initial.contacts_O = {{-0.036374, 0.002320, -0.000125}, {-0.036244, 0.002392, 0.028268}};
  task.desired.contacts_O = {{-0.036857, -0.027677, -0.000207}, {-0.036727, -0.027604, 0.028159}};
  return task;
}

TEST(PushStrategy, TiltsTheHandSoThatTheSlidesLinePassesThroughTheEndsFootprint) {
  const Task task = GelatinBoxSlideOnACorner();
  const Scene scene = ReadScene(kRoot / "scenes" / "table_edge.json");
  const auto slid = [&](const TrialRecord& r) {
    EXPECT_TRUE(r.outcome == std::nullopt || *r.outcome == Outcome::kSuccess) << r.cause;
    return r.reached ? (r.reached->X_OH->translation() - task.initial.X_OH->translation()).norm()
                     : 0.0;
  };
  // Untilted, the table pushes on the corner beside the line and turns the box in the loosened
  // pads: the push stops at the 5 degree turn, barely started.
  const TrialRecord upright =
      RunPushIn(task, scene, fs::temp_directory_path() / "ihm_push_corner0.jsonl", "push",
                {{"max_tilt_deg", 0.0}});
  EXPECT_LT(slid(upright), 0.015);
  // Tilted (13.5 degrees), the end rests with the line through its footprint and slides the 3 cm.
  const fs::path log = fs::temp_directory_path() / "ihm_push_corner.jsonl";
  const TrialRecord tilted = RunPushIn(task, scene, log);
  EXPECT_NEAR(slid(tilted), 0.03, 0.005);
  EXPECT_LT((tilted.reached->X_OH->translation() - task.desired.X_OH->translation()).norm(), 0.005);
  ExpectNoViolationAnd(log, "push");
}

// The banana's 3 cm slide rests its tip on the table 53 mm beside the slide's line through the
// pads; the table's friction holds 23 mm of that at the end of the slide. Pushed anyway, the
// banana turns 5° in the loosened pads within the first millimetres, and the push stops.
TEST(PushStrategy, ASlideWhoseSupportWouldTurnTheObjectIsInfeasible) {
  const Task task = ReadTask(kSuite / "011_banana-slide-0.03.json");
  const Scene scene = ReadScene(kRoot / "scenes" / "table_edge.json");
  const TrialRecord refused =
      RunPushIn(task, scene, fs::temp_directory_path() / "ihm_push_banana.jsonl");
  ASSERT_TRUE(refused.outcome);
  EXPECT_EQ(*refused.outcome, Outcome::kInfeasible);
  EXPECT_NE(refused.cause.find("beside the slide's line through the pads"), std::string::npos)
      << refused.cause;
  const TrialRecord pushed =
      RunPushIn(task, scene, fs::temp_directory_path() / "ihm_push_banana_anyway.jsonl", "push",
                {{"check_support_line", false}});
  ASSERT_TRUE(pushed.outcome == std::nullopt || *pushed.outcome == Outcome::kSuccess)
      << pushed.cause;
  ASSERT_TRUE(pushed.reached);
  EXPECT_LT((pushed.reached->X_OH->translation() - task.initial.X_OH->translation()).norm(),
            0.01);  // of 3 cm
  EXPECT_GT(pushed.reached->X_OH->rotation().angularDistance(task.initial.X_OH->rotation()),
            4 * M_PI / 180);
}

TEST(PushStrategy, BadParamsNameTheField) {
  try {
    PushStrategy::FromParams(nlohmann::ordered_json{{"loose_fraction", 1.5}}, "suite.json");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("params.loose_fraction"), std::string::npos) << e.what();
  }
  try {
    PushStrategy::FromParams(nlohmann::ordered_json{{"check_support_line", 1}}, "suite.json");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("params.check_support_line"), std::string::npos)
        << e.what();
  }
  for (const double tilt : {-1.0, 30.0}) {
    try {
      PushStrategy::FromParams(nlohmann::ordered_json{{"max_tilt_deg", tilt}}, "suite.json");
      FAIL() << "no error for " << tilt;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("params.max_tilt_deg"), std::string::npos) << e.what();
    }
  }
  for (const auto& fixture : {nlohmann::ordered_json(3), nlohmann::ordered_json("")}) {
    try {
      PushStrategy::FromParams(nlohmann::ordered_json{{"fixture", fixture}}, "suite.json");
      FAIL() << "no error for " << fixture.dump();
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("params.fixture"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace ihm::strategies
