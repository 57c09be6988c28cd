#include "scoring/trial_scorer.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>

#include <gtest/gtest.h>

#include "core/trial.h"
#include "tests/support/expect_input_error.h"

namespace ihm::scoring {
namespace {

namespace fs = std::filesystem;

const fs::path kTasks = fs::path(IHM_SOURCE_ROOT) / "scenes" / "tasks" / "paper";
const fs::path kExample = fs::path(IHM_SOURCE_ROOT) / "data" / "examples" / "real-robot";

TrialRecord Record(const std::string& json) { return ParseTrialLine(json, "test"); }

// Eq. 1–3 written out independently of the library.
TEST(TrialScorer, LevelIMetricsMatchTheFormulas) {
  const Task task = ReadTask(kTasks / "level1-013_apple-i1-d1.json");
  TrialRecord r = Record(R"({"format": "ihmbench.trial/1", "task": "paper/level1/013_apple-i1-d1",
      "reached": {"hand_pose": {"position": [0.1011, 0.0462, 0.0171], "orientation_wxyz": [0.9825, -0.0391, 0.1765, -0.0420]}}})");
  TrialScorer scorer;
  scorer.Score(task, &r, kExample);
  const Eigen::Vector3d s_d = task.desired.X_OH->translation(),
                        s_i = task.initial.X_OH->translation();
  const Eigen::Vector3d s_r(0.1011, 0.0462, 0.0171);
  const auto qd = task.desired.X_OH->quat_wxyz();
  const double n = std::sqrt(0.9825 * 0.9825 + 0.0391 * 0.0391 + 0.1765 * 0.1765 + 0.0420 * 0.0420);
  const double qr[4] = {0.9825 / n, -0.0391 / n, 0.1765 / n, -0.0420 / n};
  double minus = 0, plus = 0;
  for (int k = 0; k < 4; ++k) {
    minus += (qd[k] - qr[k]) * (qd[k] - qr[k]);
    plus += (qd[k] + qr[k]) * (qd[k] + qr[k]);
  }
  EXPECT_NEAR(*r.metrics->err_pos_m, (s_d - s_r).norm(), 1e-12);
  EXPECT_NEAR(*r.metrics->err_pos_pct, 100 * (s_d - s_r).norm() / (s_d - s_i).norm(), 1e-9);
  EXPECT_NEAR(*r.metrics->err_or_pct, 100 * std::sqrt(std::min(minus, plus)) / std::sqrt(2.0),
              1e-9);
  EXPECT_FALSE(r.metrics->g_euc_m.has_value());
  EXPECT_NE(r.notes.at("g_euc_m").find("Level I"), std::string::npos);
  EXPECT_NEAR(*r.metrics->g_min_m, 436.2e-6, 0.1e-6);  // apple, from the YCB data's README
}

// The scorer marks the setup; the outcome is the judge's (trial/judge.h, its tests).
TEST(TrialScorer, SetupAboveTenPercentIsMarkedDiscarded) {
  const Task task = ReadTask(kTasks / "level3-009_gelatin_box-task2.json");
  // ‖s_d − s_i‖ = √(5² + 1²) cm; 6 mm off the initial position is 11.8 %.
  TrialRecord r =
      Record(R"({"format": "ihmbench.trial/1", "task": "paper/level3/009_gelatin_box-task2",
      "setup": {"hand_pose": {"position": [-0.014, -0.03, -0.00115], "orientation_wxyz": [1, 0, 0, 0]}}})");
  TrialScorer scorer;
  scorer.Score(task, &r, kExample);
  EXPECT_NEAR(*r.setup.errors->err_pos_pct, 100 * 0.006 / std::hypot(0.05, 0.01), 1e-9);
  EXPECT_TRUE(*r.setup.discarded);
  EXPECT_FALSE(r.outcome);

  // A recorded answer stays as it was; the setup is still marked discarded.
  TrialRecord infeasible =
      Record(R"({"format": "ihmbench.trial/1", "task": "paper/level3/009_gelatin_box-task2",
      "setup": {"hand_pose": {"position": [-0.014, -0.03, -0.00115], "orientation_wxyz": [1, 0, 0, 0]}},
      "outcome": "infeasible", "cause": "pivot turns the grasp about its axis"})");
  scorer.Score(task, &infeasible, kExample);
  EXPECT_TRUE(*infeasible.setup.discarded);
  EXPECT_EQ(*infeasible.outcome, Outcome::kInfeasible);
  EXPECT_EQ(infeasible.cause, "pivot turns the grasp about its axis");
}

TEST(TrialScorer, LevelIIIContactErrorOnAFlatFace) {
  const Task task = ReadTask(kTasks / "level3-009_gelatin_box-task2.json");
  TrialScorer scorer;
  // Contacts at the desired points: inside the 1 cm discs, so both errors are 0.
  TrialRecord on =
      Record(R"({"format": "ihmbench.trial/1", "task": "paper/level3/009_gelatin_box-task2",
      "reached": {"contacts": [{"link": "f1", "points": [[0.03, -0.02, -0.016]]}, {"link": "f2", "points": [[0.03, -0.02, 0.0137]]}]}})");
  scorer.Score(task, &on, kExample);
  EXPECT_EQ(*on.metrics->g_euc_m, 0.0);
  EXPECT_EQ(*on.metrics->g_geo_m, 0.0);
  EXPECT_EQ(on.metrics->geodesic, "heat");
  // 2.5 cm along the flat bottom face: 1.5 cm beyond the disc's rim, up to the vertex spacing.
  TrialRecord off =
      Record(R"({"format": "ihmbench.trial/1", "task": "paper/level3/009_gelatin_box-task2",
      "reached": {"contacts": [{"link": "f1", "points": [[0.03, 0.005, -0.016]]}]}})");
  scorer.Score(task, &off, kExample);
  EXPECT_NEAR(*off.metrics->g_euc_m, 0.015, 0.0025);
  EXPECT_GE(*off.metrics->g_geo_m, *off.metrics->g_euc_m - 1e-12);
  EXPECT_NEAR(*off.metrics->g_geo_m, *off.metrics->g_euc_m, 0.001);  // a flat face: nearly straight
  // The exact method agrees with the default.
  TrialScorer exact({GeodesicMethod::kExact});
  TrialRecord again = off;
  exact.Score(task, &again, kExample);
  EXPECT_NEAR(*again.metrics->g_geo_m, *off.metrics->g_geo_m, 1e-9);
  EXPECT_EQ(again.metrics->geodesic, "exact");
}

TEST(TrialScorer, FingerPadMeshTouchingTheFace) {
  const Task task = ReadTask(kTasks / "level3-009_gelatin_box-task2.json");
  TrialScorer scorer;
  std::vector<TrialRecord> records = ReadTrials(kExample / "trials.jsonl");
  TrialRecord& r = records[2];  // finger_left is a pad mesh under the box at the desired contact
  scorer.Score(task, &r, kExample);
  EXPECT_EQ(r.notes.count("reached.contacts"), 0u);
  EXPECT_EQ(*r.metrics->g_euc_m, 0.0);
  // Lowered 5 mm, the pad no longer touches: its link is named in the notes.
  r.reached->contacts[0].X_OL =
      Pose(r.reached->contacts[0].X_OL->translation() - Eigen::Vector3d(0, 0, 0.005),
           r.reached->contacts[0].X_OL->rotation());
  scorer.Score(task, &r, kExample);
  EXPECT_NE(r.notes.at("reached.contacts").find("finger_left does not touch"), std::string::npos);
  // A point given in the wrong frame (the mesh frame, 2 cm off here) is flagged.
  r.reached->contacts[1].points_O = {Eigen::Vector3d(0.0293, -0.0205, 0.0139) +
                                     Eigen::Vector3d(0, 0, 0.02)};
  scorer.Score(task, &r, kExample);
  EXPECT_NE(r.notes.at("reached.contacts").find("finger_right: a contact point lies"),
            std::string::npos)
      << r.notes.at("reached.contacts");
}

TEST(TrialScorer, MissingLinkMeshIsBadInput) {
  const Task task = ReadTask(kTasks / "level3-009_gelatin_box-task2.json");
  TrialRecord r =
      Record(R"({"format": "ihmbench.trial/1", "task": "paper/level3/009_gelatin_box-task2",
      "reached": {"contacts": [{"link": "f1", "mesh": "no_such_finger.stl", "pose_in_object": {"position": [0, 0, 0], "orientation_wxyz": [1, 0, 0, 0]}}]}})");
  TrialScorer scorer;
  const std::string message = ihm::testing::InputErrorOf([&] { scorer.Score(task, &r, kExample); });
  EXPECT_NE(message.find("no_such_finger.stl"), std::string::npos) << message;
}

TEST(TrialScorer, PercentIsNullWhenTheTaskDoesNotMoveTheHand) {
  Task task = ReadTask(kTasks / "level1-013_apple-i1-d1.json");
  task.desired.X_OH = Pose(task.initial.X_OH->translation(), task.desired.X_OH->rotation());
  TrialRecord r = Record(R"({"format": "ihmbench.trial/1", "task": "paper/level1/013_apple-i1-d1",
      "reached": {"hand_pose": {"position": [0.06, 0.04, 0.05], "orientation_wxyz": [1, 0, 0, 0]}}})");
  TrialScorer scorer;
  scorer.Score(task, &r, kExample);
  EXPECT_TRUE(r.metrics->err_pos_m.has_value());
  EXPECT_FALSE(r.metrics->err_pos_pct.has_value());
  EXPECT_NE(r.notes.at("err_pos_pct").find("s_d = s_i"), std::string::npos);
  EXPECT_NE(TrialToJsonLine(r).find("\"err_pos_pct\":null"), std::string::npos);
}

}  // namespace
}  // namespace ihm::scoring

namespace ihm::scoring {
namespace {

// The paper's Table III lists G_min (cm) for its four Level III objects: 0.013, 0.057, 0.034,
// 0.004.
TEST(GMin, MatchesThePapersTableIII) {
  const std::pair<const char*, double> expected[] = {
      {"level3-009_gelatin_box-task2.json", 0.013},
      {"level3-003_cracker_box-task1.json", 0.057},
      {"level3-033_spatula-task2.json", 0.034},
      {"level3-010_potted_meat_can-task4.json", 0.004}};
  TrialScorer scorer;
  for (const auto& [file, g_min_cm] : expected) {
    const Task task = ReadTask(kTasks / file);
    // Within 10 µm: the table gives three decimals (the gelatin box, 0.0135 cm, reads as
    // truncated).
    EXPECT_NEAR(scorer.Object(task).g_min_m() * 100, g_min_cm, 0.001) << file;
  }
}

}  // namespace
}  // namespace ihm::scoring

namespace ihm::scoring {
namespace {

// A Level II task targets the region only: pose errors are null with the reason, G is scored.
TEST(TrialScorer, LevelIITaskScoresContactsOnly) {
  Task task = ReadTask(kTasks / "level3-009_gelatin_box-task2.json");
  task.level = 2;
  task.name = "test/level2/gelatin";
  task.initial.X_OH.reset();
  task.desired.X_OH.reset();
  TrialRecord r = Record(R"({"format": "ihmbench.trial/1", "task": "test/level2/gelatin",
      "reached": {"hand_pose": {"position": [0.03, -0.02, 0], "orientation_wxyz": [1, 0, 0, 0]},
                  "contacts": [{"link": "f1", "points": [[0.03, -0.02, -0.016]]}]}})");
  TrialScorer scorer;
  scorer.Score(task, &r, kExample);
  EXPECT_FALSE(r.metrics->err_pos_m.has_value());
  EXPECT_NE(r.notes.at("err_pos_m").find("Level II"), std::string::npos);
  EXPECT_EQ(*r.metrics->g_euc_m, 0.0);
  EXPECT_EQ(*r.metrics->g_geo_m, 0.0);
}

// A Level II trial's progress is of the region error: 1 − G_euc(reached) / G_euc(setup), both
// against C_d; none when the setup already touched C_d (nothing to do).
TEST(TrialScorer, LevelIIProgressIsOfTheRegionError) {
  Task task = ReadTask(kTasks / "level2-009_gelatin_box-task2.json");
  const auto record = [](const char* setup_point, const char* reached_point) {
    return Record(std::string(R"({"format": "ihmbench.trial/1",
        "task": "paper/level2/009_gelatin_box-task2",
        "setup": {"hand_pose": {"position": [-0.02, -0.03, 0], "orientation_wxyz": [1, 0, 0, 0]},
                  "contacts": [{"link": "f1", "points": [)") +
                  setup_point + R"(]}]},
        "reached": {"hand_pose": {"position": [0.03, -0.02, 0], "orientation_wxyz": [1, 0, 0, 0]},
                    "contacts": [{"link": "f1", "points": [)" +
                  reached_point + "]}]}}");
  };
  TrialScorer scorer;
  // Set up on C_i's contact, reached C_d's contact: all the way.
  TrialRecord done = record("[-0.02, -0.03, -0.016]", "[0.03, -0.02, -0.016]");
  scorer.Score(task, &done, kExample);
  ASSERT_TRUE(done.metrics->progress.has_value());
  EXPECT_NEAR(*done.metrics->progress, 1.0, 1e-9);
  // Reached where it was set up: none of the way, as far as G says.
  TrialRecord still = record("[-0.02, -0.03, -0.016]", "[-0.02, -0.03, -0.016]");
  scorer.Score(task, &still, kExample);
  ASSERT_TRUE(still.metrics->progress.has_value());
  EXPECT_NEAR(*still.metrics->progress, 0.0, 1e-9);
  EXPECT_GT(*still.metrics->g_euc_m, 0.03);
  // Set up inside C_d already: no progress to measure.
  TrialRecord there = record("[0.03, -0.02, -0.016]", "[0.03, -0.02, -0.016]");
  scorer.Score(task, &there, kExample);
  EXPECT_FALSE(there.metrics->progress.has_value());
}

// The same region given as the object's faces and as a mesh of those faces (in the mesh frame M)
// yields the same error; the mesh form reaches at most a touch tolerance further.
TEST(TrialScorer, RegionAsMeshMatchesRegionAsFaces) {
  const Task base = ReadTask(kTasks / "level3-009_gelatin_box-task2.json");
  TrialScorer scorer;
  const ObjectModel& object = scorer.Object(base);
  const Eigen::Vector3d centre_O = base.desired.contacts_O[0];
  std::vector<int> faces;
  for (int f = 0; f < static_cast<int>(object.mesh().faces.size()); ++f) {
    const auto& face = object.mesh().faces[f];
    if ((object.mesh().vertices[face[0]] - centre_O).norm() < 0.008) faces.push_back(f);
  }
  ASSERT_GT(faces.size(), 20u);
  // Write those faces as an OBJ in the mesh file's frame.
  const fs::path dir = fs::temp_directory_path() / "ihm_region_mesh_test";
  fs::create_directories(dir);
  std::ofstream obj(dir / "region.obj");
  for (int f : faces) {
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d p_M =
          base.object.X_MO * object.mesh().vertices[object.mesh().faces[f][k]];
      obj << "v " << std::setprecision(17) << p_M.x() << " " << p_M.y() << " " << p_M.z() << "\n";
    }
  }
  for (std::size_t i = 0; i < faces.size(); ++i)
    obj << "f " << 3 * i + 1 << " " << 3 * i + 2 << " " << 3 * i + 3 << "\n";
  obj.close();

  Task by_faces = base, by_mesh = base;
  by_faces.name = "test/faces";
  by_faces.desired.contact_region = ContactRegion{ContactRegion::Kind::kFaces, {}, faces, 0.0};
  by_mesh.name = "test/mesh";
  by_mesh.file = dir / "task.json";
  by_mesh.object.mesh = fs::absolute(base.mesh_path());
  by_mesh.desired.contact_region = ContactRegion{ContactRegion::Kind::kMesh, "region.obj", {}, 0.0};
  const std::string reached = R"({"format": "ihmbench.trial/1", "task": "x",
      "reached": {"contacts": [{"link": "f1", "points": [[0.03, 0.005, -0.016]]}]}})";
  TrialRecord a = Record(reached), b = Record(reached);
  scorer.Score(by_faces, &a, kExample);
  scorer.Score(by_mesh, &b, kExample);
  EXPECT_GT(*a.metrics->g_euc_m, 0.01);
  EXPECT_LE(*b.metrics->g_euc_m, *a.metrics->g_euc_m + 1e-12);
  EXPECT_NEAR(*b.metrics->g_euc_m, *a.metrics->g_euc_m, 0.0025);  // within about one vertex spacing
  EXPECT_NEAR(*b.metrics->g_geo_m, *a.metrics->g_geo_m, 0.0025);
}

}  // namespace
}  // namespace ihm::scoring
