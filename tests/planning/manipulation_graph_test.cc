#include "planning/manipulation_graph.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "core/input_error.h"
#include "core/trial.h"
#include "planning/dmg_task.h"
#include "scoring/trial_scorer.h"
#include "tests/support/grippers.h"
#include "tests/support/mesh_shapes.h"

namespace ihm::planning {
namespace {

const std::filesystem::path kRoot = IHM_SOURCE_ROOT;

fixtures::GripperModel Yumi() { return testing::GripperPreset("yumi_smart_gripper"); }

// A box of the given size centred on the origin, its faces in 2 mm-ish squares.
TriangleMesh Box(const Eigen::Vector3d& size) {
  TriangleMesh box = testing::GridBox(1.0, 24);
  for (auto& v : box.vertices) v = (v - Eigen::Vector3d::Constant(0.5)).cwiseProduct(size);
  return box;
}

// A pinch across the box's z faces at (x, y), the hand's x axis at `heading` about +z.
GraspSpec PinchZ(double x, double y, double heading_rad, double half_thickness) {
  GraspSpec g;
  g.X_OH = Pose(Eigen::Vector3d(x, y, 0.0),
                Eigen::Quaterniond(Eigen::AngleAxisd(heading_rad, Eigen::Vector3d::UnitZ())));
  g.contacts_O = {Eigen::Vector3d(x, y, -half_thickness), Eigen::Vector3d(x, y, half_thickness)};
  return g;
}

double AngleBetween(const Pose& a, const Pose& b) {
  return Eigen::AngleAxisd(a.rotation().inverse() * b.rotation()).angle();
}

// 5 × 4 × 2 cm: from its centre the YuMi's palm (3.5 cm behind the pads) clears it at every angle.
TEST(ManipulationGraph, RotatesNinetyDegreesAboutTheGraspAxisOnABox) {
  const ManipulationGraph graph = ManipulationGraph::Build(Box({0.05, 0.04, 0.02}), Yumi());
  const InHandPlan plan = graph.Plan(PinchZ(0, 0, 0, 0.01), PinchZ(0, 0, M_PI / 2, 0.01));
  ASSERT_TRUE(plan.found) << plan.reason;
  ASSERT_EQ(plan.steps.size(), 1u);
  EXPECT_EQ(plan.steps[0].kind, InHandStep::Kind::kRotate);
  EXPECT_NEAR(plan.steps[0].angle_rad, M_PI / 2, 1e-9);
  EXPECT_LT(AngleBetween(plan.X_OH_final, *PinchZ(0, 0, M_PI / 2, 0.01).X_OH), 1e-6);
  EXPECT_LT(plan.X_OH_final.translation().norm(), 1e-3);
}

// A desired hand that leans 3° off the face (as a robot's recorded pose leans off a scan's face)
// is reached exactly, angle and lean; one that leans 10° is not: the pads stay on the face.
TEST(ManipulationGraph, TheLastMoveFollowsASmallLeanOfTheDesiredHandOnly) {
  const ManipulationGraph graph = ManipulationGraph::Build(Box({0.05, 0.04, 0.02}), Yumi());
  for (const double lean_deg : {3.0, 10.0}) {
    GraspSpec desired = PinchZ(0, 0, M_PI / 3, 0.01);
    desired.X_OH =
        Pose(desired.X_OH->translation(),
             desired.X_OH->rotation() * Eigen::Quaterniond(Eigen::AngleAxisd(
                                            lean_deg * M_PI / 180.0, Eigen::Vector3d::UnitX())));
    const InHandPlan plan = graph.Plan(PinchZ(0, 0, 0, 0.01), desired);
    ASSERT_TRUE(plan.found) << plan.reason;
    const double off = AngleBetween(plan.X_OH_final, *desired.X_OH);
    if (lean_deg < 5.0) {
      EXPECT_LT(off, 1e-9) << lean_deg;
    } else {
      EXPECT_NEAR(off, lean_deg * M_PI / 180.0, 1e-3) << lean_deg;
    }
  }
}

// 8 × 4 × 2 cm, the hand's x along y: its palm is beyond the 2 cm half-width wherever it slides.
TEST(ManipulationGraph, SlidesTheContactAcrossAFace) {
  const ManipulationGraph graph = ManipulationGraph::Build(Box({0.08, 0.04, 0.02}), Yumi());
  const InHandPlan plan =
      graph.Plan(PinchZ(-0.015, 0, M_PI / 2, 0.01), PinchZ(0.015, 0, M_PI / 2, 0.01));
  ASSERT_TRUE(plan.found) << plan.reason;
  ASSERT_EQ(plan.steps.size(), 1u);
  EXPECT_EQ(plan.steps[0].kind, InHandStep::Kind::kTranslate);
  EXPECT_NEAR(plan.steps[0].displacement_O.x(), 0.03, 1e-3);
  EXPECT_NEAR(plan.steps[0].displacement_O.y(), 0.0, 1e-3);
  EXPECT_NEAR(plan.contacts_final_O[0].z(), -0.01, 1e-6);  // finger 1 stays on the bottom face
  EXPECT_NEAR(plan.contacts_final_O[1].z(), 0.01, 1e-6);
  EXPECT_LT((plan.X_OH_final.translation() - Eigen::Vector3d(0.015, 0, 0)).norm(), 1e-3);
}

// The palm must not sit over the box: at x = −2.5 cm the hand can point along +x (its palm
// beyond the −x edge), at x = +2.5 cm along −x; along ±y it clears anywhere. So the hand turns
// through ±y on the way, and a half turn in all.
TEST(ManipulationGraph, TurnsWhereTheHandClearsTheObjectAndSlidesWhereItMust) {
  const ManipulationGraph graph = ManipulationGraph::Build(Box({0.08, 0.04, 0.02}), Yumi());
  const InHandPlan plan = graph.Plan(PinchZ(-0.025, 0, 0.0, 0.01), PinchZ(0.025, 0, M_PI, 0.01));
  ASSERT_TRUE(plan.found) << plan.reason;
  double turned = 0.0, slid = 0.0;
  for (const InHandStep& step : plan.steps) {
    turned += step.angle_rad;
    slid += step.displacement_O.x();
  }
  EXPECT_NEAR(std::abs(turned), M_PI, 1e-6);
  EXPECT_NEAR(slid, 0.05, 2e-3);
  EXPECT_LT(AngleBetween(plan.X_OH_final, *PinchZ(0.025, 0, M_PI, 0.01).X_OH), 1e-6);
  // Pointing along −x from the start would put the palm on the box: no plan may start that way.
  const InHandPlan blocked =
      graph.Plan(PinchZ(-0.025, 0, M_PI, 0.01), PinchZ(0.025, 0, M_PI, 0.01));
  EXPECT_FALSE(blocked.found);
  EXPECT_NE(blocked.reason.find("the palm meets the object"), std::string::npos) << blocked.reason;
}

TEST(ManipulationGraph, CrossingAnEdgeIsImpossibleForAPinchThatStaysOnItsFaces) {
  const ManipulationGraph graph = ManipulationGraph::Build(Box({0.05, 0.04, 0.02}), Yumi());
  // Across y (4 cm) instead of across z: finger 1 on the −y face.
  GraspSpec across_y;
  across_y.X_OH = Pose(Eigen::Vector3d::Zero(),
                       Eigen::Quaterniond(Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitX())));
  across_y.contacts_O = {Eigen::Vector3d(0, -0.02, 0), Eigen::Vector3d(0, 0.02, 0)};
  const InHandPlan plan = graph.Plan(PinchZ(0, 0, 0, 0.01), across_y);
  EXPECT_FALSE(plan.found);
  EXPECT_NE(plan.reason.find("cannot cross an edge"), std::string::npos) << plan.reason;
}

TEST(ManipulationGraph, TheIdentityIsAnEmptyPlan) {
  const ManipulationGraph graph = ManipulationGraph::Build(Box({0.05, 0.04, 0.02}), Yumi());
  const InHandPlan plan =
      graph.Plan(PinchZ(0.005, 0.003, 0.3, 0.01), PinchZ(0.005, 0.003, 0.3, 0.01));
  ASSERT_TRUE(plan.found) << plan.reason;
  EXPECT_TRUE(plan.steps.empty());
  EXPECT_LT(AngleBetween(plan.X_OH_final, *PinchZ(0.005, 0.003, 0.3, 0.01).X_OH), 1e-9);
}

// Level II: a goal of discs round two points across the box's z faces, 3 cm along x from the
// start. The plan ends with both pads in the discs (to the graph's resolution: a quarter area),
// the closing axis still across z; the hand's heading there is the planner's choice.
RegionGoal DiscsAcrossZ(double x, double radius_m) {
  RegionGoal region;
  region.centres_O = {Eigen::Vector3d(x, 0, -0.01), Eigen::Vector3d(x, 0, 0.01)};
  region.radius_m = radius_m;
  return region;
}

TEST(ManipulationGraph, ARegionGoalEndsWithBothPadsInTheRegion) {
  const ManipulationGraph graph = ManipulationGraph::Build(Box({0.05, 0.04, 0.02}), Yumi());
  const RegionGoal region = DiscsAcrossZ(0.015, 0.005);
  const InHandPlan plan = graph.PlanToRegion(PinchZ(-0.015, 0, M_PI, 0.01), region);
  ASSERT_TRUE(plan.found) << plan.reason;
  ASSERT_FALSE(plan.steps.empty());
  for (const auto& contact : plan.contacts_final_O)
    EXPECT_LE(region.Outside(contact), graph.options().area_size_m / 4) << contact.transpose();
  EXPECT_NEAR(plan.X_OH_final.translation().x(), 0.015, 0.005);
  EXPECT_GT(std::abs((plan.X_OH_final.rotation() * Eigen::Vector3d::UnitZ()).z()), 0.999);
  EXPECT_EQ(plan.steps.back().kind, InHandStep::Kind::kTranslate);  // no turn to a set heading
}

TEST(ManipulationGraph, ARegionTheStartLiesInIsAnEmptyPlan) {
  const ManipulationGraph graph = ManipulationGraph::Build(Box({0.05, 0.04, 0.02}), Yumi());
  const InHandPlan plan = graph.PlanToRegion(PinchZ(0.01, 0, 0.3, 0.01), DiscsAcrossZ(0.01, 0.01));
  ASSERT_TRUE(plan.found) << plan.reason;
  EXPECT_TRUE(plan.steps.empty());
}

// A region on the ±y faces: a pinch across z cannot cross the edge to it.
TEST(ManipulationGraph, ARegionNoWalkReachesHasNoPlanAndSaysHowFar) {
  const ManipulationGraph graph = ManipulationGraph::Build(Box({0.05, 0.04, 0.02}), Yumi());
  RegionGoal across_y;
  across_y.centres_O = {Eigen::Vector3d(0, -0.02, 0), Eigen::Vector3d(0, 0.02, 0)};
  across_y.radius_m = 0.005;
  const InHandPlan plan = graph.PlanToRegion(PinchZ(0, 0, 0, 0.01), across_y);
  EXPECT_FALSE(plan.found);
  EXPECT_NE(plan.reason.find("reaches the desired region"), std::string::npos) << plan.reason;
  EXPECT_NE(plan.reason.find("mm outside it"), std::string::npos) << plan.reason;
}

// A region given as the box's own triangles (the +x third of both z faces): RegionGoalOf takes
// the task's face indices on the graph's mesh.
TEST(ManipulationGraph, ARegionOfFacesIsReachedOnThoseFaces) {
  const TriangleMesh box = Box({0.05, 0.04, 0.02});
  const ManipulationGraph graph = ManipulationGraph::Build(box, Yumi());
  Task task;
  task.file = "region-faces.json";
  task.desired.contact_region = ContactRegion{};
  for (int f = 0; f < static_cast<int>(box.faces.size()); ++f) {
    const auto& face = box.faces[f];
    const Eigen::Vector3d c =
        (box.vertices[face[0]] + box.vertices[face[1]] + box.vertices[face[2]]) / 3;
    if (c.x() > 0.01 && std::abs(c.z()) > 0.0099) task.desired.contact_region->faces.push_back(f);
  }
  const RegionGoal region = RegionGoalOf(task, task.desired, graph.mesh());
  const InHandPlan plan = graph.PlanToRegion(PinchZ(-0.015, 0, M_PI, 0.01), region);
  ASSERT_TRUE(plan.found) << plan.reason;
  for (const auto& contact : plan.contacts_final_O) {
    EXPECT_LT(region.Outside(contact), 1e-6) << contact.transpose();
    EXPECT_GT(contact.x(), 0.01);
  }
  task.desired.contact_region->faces.push_back(static_cast<int>(box.faces.size()));
  EXPECT_THROW(RegionGoalOf(task, task.desired, graph.mesh()), InputError);
}

TEST(ManipulationGraph, AGraspWiderThanTheStrokeHasNoPlanAndSaysWhy) {
  // 6 cm thick: beyond the YuMi's 50 mm.
  const ManipulationGraph graph = ManipulationGraph::Build(Box({0.05, 0.04, 0.06}), Yumi());
  const InHandPlan plan = graph.Plan(PinchZ(0, 0, 0, 0.03), PinchZ(0, 0, 1.0, 0.03));
  EXPECT_FALSE(plan.found);
  EXPECT_NE(plan.reason.find("stroke"), std::string::npos) << plan.reason;
}

TEST(ManipulationGraph, ASavedGraphReadsBackToTheSamePlansAndOnlyForItsMesh) {
  const ManipulationGraph graph = ManipulationGraph::Build(Box({0.08, 0.04, 0.02}), Yumi());
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("dmg-test-" + std::to_string(::getpid()) + ".json");
  graph.Save(file);
  const ManipulationGraph loaded = ManipulationGraph::Load(file, Box({0.08, 0.04, 0.02}));
  const InHandPlan a = graph.Plan(PinchZ(-0.025, 0, 0.0, 0.01), PinchZ(0.025, 0, M_PI, 0.01));
  const InHandPlan b = loaded.Plan(PinchZ(-0.025, 0, 0.0, 0.01), PinchZ(0.025, 0, M_PI, 0.01));
  ASSERT_TRUE(a.found) << a.reason;
  ASSERT_EQ(a.steps.size(), b.steps.size());
  for (std::size_t i = 0; i < a.steps.size(); ++i) {
    EXPECT_EQ(a.steps[i].angle_rad, b.steps[i].angle_rad);
    EXPECT_EQ(a.steps[i].displacement_O, b.steps[i].displacement_O);
  }
  EXPECT_THROW(ManipulationGraph::Load(file, Box({0.08, 0.04, 0.021})), InputError);
  std::ofstream(file) << "{\"format\": \"ihmbench.dmg/1\", \"areas\": [";  // cut short
  EXPECT_THROW(ManipulationGraph::Load(file, Box({0.08, 0.04, 0.02})), InputError);
  std::filesystem::remove(file);
}

// The paper's four Level III tasks (its Table III): planned, then scored like a trial.
// The paper's figures: err_pos (m) and err_or (%).
struct TableIII {
  const char* file;
  double err_pos_m;
  double err_or_pct;
};
class PaperTask : public ::testing::TestWithParam<TableIII> {};

TEST_P(PaperTask, PlansAtOrBelowThePapersErrorsAndWithinACentimetreOfTheDesiredRegion) {
  const auto [file, paper_err_pos_m, paper_err_or_pct] = GetParam();
  const Task task = ReadTask(kRoot / "scenes" / "tasks" / "paper" / file);
  const GraphOptions options;
  const TaskPlan result = PlanTask(task, ChooseGripper(task, "auto", options, "test"), options, "");
  ASSERT_TRUE(result.plan.found) << result.plan.reason;
  EXPECT_FALSE(result.plan.steps.empty());
  TrialRecord record;
  record.task = task.name;
  record.setup.X_OH = task.initial.X_OH;
  record.reached = TrialReached{};
  record.reached->X_OH = result.plan.X_OH_final;
  record.reached->contacts = {
      {"hand0/finger_left", std::nullopt, std::nullopt, {result.plan.contacts_final_O[0]}},
      {"hand0/finger_right", std::nullopt, std::nullopt, {result.plan.contacts_final_O[1]}}};
  scoring::TrialScorer scorer;
  scorer.Score(task, &record, kRoot);
  ASSERT_TRUE(record.metrics && record.metrics->err_pos_m && record.metrics->g_euc_m);
  EXPECT_LE(*record.metrics->err_pos_m, paper_err_pos_m);
  EXPECT_LE(*record.metrics->g_euc_m, 0.01);
  // The last move lays the pads on H_d's closing axis and turns to its angle, not a graph step.
  EXPECT_LE(*record.metrics->err_or_pct, paper_err_or_pct);
}

INSTANTIATE_TEST_SUITE_P(
    TableIII, PaperTask,
    ::testing::Values(TableIII{"level3-009_gelatin_box-task2.json", 0.00505, 0.016},
                      TableIII{"level3-003_cracker_box-task1.json", 0.00267, 0.044},
                      TableIII{"level3-033_spatula-task2.json", 0.00513, 0.023},
                      TableIII{"level3-010_potted_meat_can-task4.json", 0.00610, 0.049}));

}  // namespace
}  // namespace ihm::planning
