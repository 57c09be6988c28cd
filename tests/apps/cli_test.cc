// Golden-behaviour tests of the ihmbench binary: exit codes, one-line errors, what it prints.
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/browser.h"
#include "tests/support/cli_runner.h"

namespace {

namespace fs = std::filesystem;

const fs::path kRoot = IHM_SOURCE_ROOT;

using ihm::testing::Chromium;
using ihm::testing::CountLines;
using ihm::testing::ExpectBadInput;
using ihm::testing::OpenInChromium;
using ihm::testing::ReadAll;
using ihm::testing::Replace;
using ihm::testing::Result;
using ihm::testing::RunIhmbench;
using ihm::testing::ViewerDrewWithoutError;

fs::path BrokenDir() { return ihm::testing::FreshDir("ihm_cli_broken"); }

std::string ShippedTask() {
  return ReadAll(kRoot / "scenes" / "tasks" / "paper" / "level3-009_gelatin_box-task2.json");
}

TEST(Cli, ValidatesAllShippedTasks) {
  const Result r = RunIhmbench("tasks validate scenes/tasks/paper");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("validated 108 task files: 108 ok, 0 invalid"), std::string::npos) << r.out;
  EXPECT_TRUE(r.err.empty()) << r.err;
}

TEST(Cli, ListsTheShippedTasks) {
  const Result r = RunIhmbench("tasks list");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("paper/level3/033_spatula-task2"), std::string::npos);
  EXPECT_NE(r.out.find("primitives/009_gelatin_box/pivot-30"), std::string::npos);
  // 108 of the paper, 4 adapted and their 4 Level II versions, 48 primitives, 39 planar
  EXPECT_NE(r.out.find("203 tasks"), std::string::npos);
}

// A pile of broken files: each gets exit 2 and exactly one line naming file and problem.
TEST(Cli, EveryBrokenTaskFileGetsExitTwoAndOneLine) {
  const fs::path dir = BrokenDir();
  const std::string good =
      Replace(ShippedTask(), "../../../data/ycb/", (kRoot / "data" / "ycb").string() + "/");
  struct Case {
    const char* file;
    std::string text;
    const char* expected;
  };
  std::ofstream(dir / "empty.obj") << "v 0 0 0\n";
  const std::vector<Case> cases = {
      {"bad_json.json", good.substr(0, 100), "not valid JSON"},
      {"empty_file.json", "", "not valid JSON"},
      {"binary.json", std::string("\x00\xff\xfe garbage", 12), "not valid JSON"},
      {"missing_field.json", Replace(good, "\"mass_kg\": 0.097,", ""),
       "field 'object.mass_kg': missing"},
      {"mistyped.json", Replace(good, "\"friction\": 0.5", "\"friction\": [0.5]"),
       "field 'object.friction': expected a number"},
      {"nonunit.json",
       Replace(good, "\"orientation_wxyz\": [\n        1.0,",
               "\"orientation_wxyz\": [\n        3.0,"),
       "not a unit quaternion"},
      {"nan.json", Replace(good, "\"mass_kg\": 0.097", "\"mass_kg\": NaN"), "not valid JSON"},
      {"level.json", Replace(good, "\"level\": 3", "\"level\": 0"),
       "field 'level': unknown level 0"},
      {"version.json", Replace(good, "ihmbench.task/1", "ihmbench.task/7"),
       "field 'format': unsupported version \"7\""},
      {"missing_mesh.json",
       Replace(good, "009_gelatin_box/textured.obj", "009_gelatin_box/nothing.obj"),
       "field 'object.mesh'"},
      {"empty_mesh.json",
       Replace(good, (kRoot / "data" / "ycb" / "009_gelatin_box" / "textured.obj").string(),
               "empty.obj"),
       "field 'object.mesh': \"empty.obj\""},
  };
  for (const Case& c : cases) {
    std::ofstream(dir / c.file, std::ios::binary) << c.text;
    const Result r = RunIhmbench("tasks validate '" + (dir / c.file).string() + "'");
    EXPECT_EQ(r.exit_code, 2) << c.file << ": " << r.err;
    EXPECT_EQ(CountLines(r.err), 1) << c.file << ": " << r.err;
    EXPECT_NE(r.err.find(c.file), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << c.file << ": " << r.err;
  }
  // All at once: one line per broken file, and the good one is still checked.
  std::ofstream(dir / "good.json") << good;
  const Result all = RunIhmbench("tasks validate '" + dir.string() + "'");
  EXPECT_EQ(all.exit_code, 2);
  EXPECT_EQ(CountLines(all.err), static_cast<int>(cases.size())) << all.err;
  EXPECT_NE(all.out.find("1 ok, " + std::to_string(cases.size()) + " invalid"), std::string::npos)
      << all.out;
}

TEST(Cli, BadFlagsAndPathsGetExitTwoAndOneLine) {
  for (const char* args :
       {"tasks validate --bogus x", "frobnicate", "", "tasks validate /no/such/task.json",
        "tasks import-paper data/paper/hand_poses.csv --euler xyz",
        "tasks import-paper /no/such.csv",
        "tasks import-paper data/paper/hand_poses.csv --region-radius -1"}) {
    const Result r = RunIhmbench(args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
    EXPECT_EQ(CountLines(r.err), 1) << args << ": " << r.err;
  }
}

TEST(Cli, HelpExitsZero) {
  const Result r = RunIhmbench("--help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("tasks"), std::string::npos);
  EXPECT_NE(r.out.find("demo"), std::string::npos);
}

TEST(Cli, ImportPaperWritesTheShippedTasksAgain) {
  const fs::path top = fs::temp_directory_path() / "ihm_cli_import";
  const fs::path out = top / "scenes" / "tasks" / "paper";
  fs::remove_all(top);
  // Mesh paths are written relative to --out, so mirror the repository's layout.
  fs::create_directories(out);
  fs::create_directory_symlink(kRoot / "data", top / "data");
  const Result r = RunIhmbench(
      "tasks import-paper data/paper/hand_poses.csv data/paper/level3_contacts.csv --out '" +
      out.string() + "' --ycb '" + (out / "../../../data/ycb").lexically_normal().string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("wrote 100 Level I, 4 Level II and 4 Level III tasks"), std::string::npos);
  EXPECT_NE(r.out.find("data slip"), std::string::npos);
  int files = 0;
  for (const auto& entry : fs::directory_iterator(out)) {
    ++files;
    EXPECT_EQ(ReadAll(entry.path()),
              ReadAll(kRoot / "scenes" / "tasks" / "paper" / entry.path().filename()))
        << entry.path();
  }
  EXPECT_EQ(files, 108);
}

TEST(Cli, ScoresTheRealRobotExampleAndReports) {
  const fs::path out = fs::temp_directory_path() / "ihm_cli_score";
  fs::remove_all(out);
  fs::create_directories(out);
  const Result score = RunIhmbench("score --trials data/examples/real-robot/trials.jsonl --out '" +
                                   (out / "scored.jsonl").string() + "'");
  ASSERT_EQ(score.exit_code, 0) << score.err;
  EXPECT_NE(score.out.find("scored 6 trials (1 discarded"), std::string::npos) << score.out;
  const std::string scored = ReadAll(out / "scored.jsonl");
  EXPECT_EQ(CountLines(scored), 6);
  EXPECT_NE(scored.find("\"g_geo_m\":"), std::string::npos);
  const Result report = RunIhmbench("report '" + (out / "scored.jsonl").string() + "' --out '" +
                                    (out / "report").string() + "'");
  ASSERT_EQ(report.exit_code, 0) << report.err;
  EXPECT_TRUE(fs::exists(out / "report" / "index.html"));
}

// A number that is not finite, or a variation no object or gripper can have, is bad input: a
// NaN setup noise wrote records the sweep's own reader then refused for good (issue 34).
TEST(Cli, NonFiniteNumbersAndImpossibleVariationsAreBadInput) {
  const std::string out = (fs::temp_directory_path() / "ihm_cli_nonfinite").string();
  const std::string run =
      "run --task primitives/009_gelatin_box/pivot-30 --scene scenes/open_air.json --out '" + out +
      ".jsonl' ";
  ExpectBadInput(run + "--setup-noise-m nan",
                 "--setup-noise-m: Value nan is not a finite non-negative number");
  ExpectBadInput(run + "--setup-noise-rad inf", "--setup-noise-rad");
  ExpectBadInput(run + "--initial-hold-s -inf", "--initial-hold-s");
  ExpectBadInput(run + "--setup-noise-m 1000",
                 "setup_noise_m: a setup error of");  // the hand thrown out of reach
  const std::string sweep = "sweep scenes/suites/demo.json --trials 1 --out '" + out + "' --vary ";
  ExpectBadInput(sweep + "mass_scale=-1", "mass_scale must be positive, got -1");
  ExpectBadInput(sweep + "grip_force_n=0", "grip_force_n must be positive");
  ExpectBadInput(sweep + "friction=-0.5:0.5:3", "friction must be non-negative, got -0.5");
  EXPECT_FALSE(fs::exists(out + ".jsonl"));
  EXPECT_FALSE(fs::exists(out));
}

TEST(Cli, ScoreNamesTheLineOfABadTrial) {
  const fs::path dir = BrokenDir();
  std::ofstream(dir / "trials.jsonl")
      << R"({"format": "ihmbench.trial/1", "task": "paper/level1/013_apple-i1-d1"})"
      << "\n"
      << R"({"format": "ihmbench.trial/1", "task": "paper/level9/nothing"})"
      << "\n";
  const Result r = RunIhmbench("score --trials '" + (dir / "trials.jsonl").string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(CountLines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("trials.jsonl:2: field 'task': no task named \"paper/level9/nothing\""),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir / "trials.scored.jsonl"));  // nothing half-written
  for (const char* args :
       {"score", "score --trials /no/such.jsonl", "report", "score --trials x --geodesic fast"}) {
    ExpectBadInput(args);
  }
}

// A user's own object: a 10 cm box as OBJ, a Level II task with a face region, trials given as
// points; G against the unfolded-box closed form.
TEST(Cli, ScoresATaskOnANewMesh) {
  const fs::path dir = BrokenDir();
  std::ofstream obj(dir / "box.obj");
  // The box [0, 0.1]^3 with 1 cm squares on every face (via the grid helper's layout, written out).
  const int n = 10;
  std::map<std::array<int, 3>, int> id;
  std::vector<std::array<int, 3>> faces;
  auto vertex = [&](std::array<int, 3> g) {
    const auto [it, inserted] = id.try_emplace(g, static_cast<int>(id.size()) + 1);
    if (inserted) obj << "v " << g[0] * 0.01 << " " << g[1] * 0.01 << " " << g[2] * 0.01 << "\n";
    return it->second;
  };
  // (origin, u, v) per face with u × v outward, in grid units.
  const std::array<std::array<std::array<int, 3>, 3>, 6> sides = {
      {{{{0, 0, 0}, {0, 1, 0}, {1, 0, 0}}},
       {{{0, 0, n}, {1, 0, 0}, {0, 1, 0}}},
       {{{0, 0, 0}, {1, 0, 0}, {0, 0, 1}}},
       {{{0, n, 0}, {0, 0, 1}, {1, 0, 0}}},
       {{{0, 0, 0}, {0, 0, 1}, {0, 1, 0}}},
       {{{n, 0, 0}, {0, 1, 0}, {0, 0, 1}}}}};
  int top_face_at_centre = -1;
  for (const auto& [o, u, v] : sides) {
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        auto at = [&](int a, int b) {
          return vertex(
              {o[0] + u[0] * a + v[0] * b, o[1] + u[1] * a + v[1] * b, o[2] + u[2] * a + v[2] * b});
        };
        const int p00 = at(i, j), p10 = at(i + 1, j), p11 = at(i + 1, j + 1), p01 = at(i, j + 1);
        if (o[2] == n && i == 2 && j == 4) top_face_at_centre = static_cast<int>(faces.size());
        faces.push_back({p00, p10, p11});
        faces.push_back({p00, p11, p01});
      }
    }
  }
  for (const auto& f : faces) obj << "f " << f[0] << " " << f[1] << " " << f[2] << "\n";
  obj.close();
  // Region: the two triangles of the top-face square [2, 3] × [4, 5] cm.
  std::ofstream(dir / "box_task.json")
      << R"({"format": "ihmbench.task/1", "name": "mine/box-level2", "level": 2,
    "object": {"id": "my_box", "mesh": "box.obj", "mass_kg": 0.2, "friction": 0.5},
    "initial": {"contact_region": {"faces": [0]}},
    "desired": {"contact_region": {"faces": [)"
      << top_face_at_centre << ", " << top_face_at_centre + 1 << R"(]}}})";
  // Reached: the right face at (10, 4, 6) cm. Nearest region vertex (3, 4, 10) cm: Euclidean
  // √(7² + 4²) cm; over the edge, unfolded, 7 + 4 = 11 cm.
  std::ofstream(dir / "box_trials.jsonl")
      << R"({"format": "ihmbench.trial/1", "task": "mine/box-level2", "reached": {"contacts": [{"link": "finger", "points": [[0.1, 0.04, 0.06]]}]}})"
      << "\n";
  const Result r = RunIhmbench("score --trials '" + (dir / "box_trials.jsonl").string() +
                               "' --tasks '" + (dir / "box_task.json").string() + "' --out '" +
                               (dir / "scored.jsonl").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string scored = ReadAll(dir / "scored.jsonl");
  auto number_after = [&](const std::string& key) {
    const auto pos = scored.find("\"" + key + "\":");
    return pos == std::string::npos ? -1.0 : std::stod(scored.substr(pos + key.size() + 3));
  };
  EXPECT_NEAR(number_after("g_euc_m"), std::hypot(0.07, 0.04), 1e-6) << scored;
  EXPECT_NEAR(number_after("g_geo_m"), 0.11, 1e-6) << scored;
  EXPECT_NEAR(number_after("g_min_m"), 0.01, 1e-6) << scored;  // assimp reads floats
}

// A clean log: 5 s holds (the final one 5.1 s) around 0.1 s of manipulation, every 10 ms.
std::string CleanLog() {
  std::string text =
      R"({"format": "ihmbench.log/1", "task": "t", "engine": "test", "dt_s": 0.01, "hold_s": 5.0, "bodies": [)"
      R"({"name": "object", "role": "object"}, {"name": "hand0/palm", "role": "hand", "hand": 0},)"
      R"({"name": "hand0/finger_left", "role": "hand", "hand": 0}, {"name": "hand0/finger_right", "role": "hand", "hand": 0},)"
      R"({"name": "table", "role": "fixture"}]})"
      "\n";
  int step = 0;
  for (const auto& [phase, count] : std::vector<std::pair<std::string, int>>{
           {"setup", 1}, {"hold_initial", 500}, {"execute", 10}, {"hold_final", 510}}) {
    for (int i = 0; i < count; ++i, ++step) {
      text +=
          R"({"t": )" + std::to_string(step * 0.01) + R"(, "phase": ")" + phase +
          R"(", "poses": {"object": {"position": [0.5, 0, 0.3], "orientation_wxyz": [1, 0, 0, 0]}, )"
          R"("hand0/palm": {"position": [0.5, 0, 0.38], "orientation_wxyz": [1, 0, 0, 0]}}, "grippers": [], )"
          R"("contacts": [{"a": "object", "b": "hand0/finger_left", "point": [0.5, -0.015, 0.3], "normal": [0, 1, 0], "normal_force_n": 5}, )"
          R"({"a": "object", "b": "hand0/finger_right", "point": [0.5, 0.015, 0.3], "normal": [0, -1, 0], "normal_force_n": 5}]})"
          "\n";
    }
  }
  return text;
}

TEST(Cli, CheckExitCodesCleanViolationMalformedTruncated) {
  const fs::path dir = BrokenDir();
  const std::string clean = CleanLog();
  std::ofstream(dir / "clean.jsonl") << clean;
  Result r = RunIhmbench("check '" + (dir / "clean.jsonl").string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("success"), std::string::npos) << r.out;

  // The normative example is two steps long: both holds are missing or short.
  r = RunIhmbench("check tests/data/formats/log.example.jsonl");
  EXPECT_EQ(r.exit_code, 3) << r.out;
  EXPECT_NE(r.out.find("R-hold"), std::string::npos);

  // A torn last line is reported, and the lines before it still count.
  std::ofstream(dir / "torn.jsonl") << clean.substr(0, clean.size() - 40);
  r = RunIhmbench("check '" + (dir / "torn.jsonl").string() + "'");
  EXPECT_NE(r.out.find("is cut short"), std::string::npos) << r.out;
  EXPECT_EQ(r.exit_code, 0) << r.out;

  // A bad line in the middle is malformed: exit 2, one line with its number; others still checked.
  std::string bad = clean;
  bad.insert(bad.find('\n', bad.find('\n') + 1) + 1,
             "{\"t\": 0.005, \"phase\": \"hold_initial\", \"contacts\": [{\"a\": \"ghost\"}]}\n");
  std::ofstream(dir / "bad.jsonl") << bad;
  r = RunIhmbench("check '" + (dir / "bad.jsonl").string() + "' '" +
                  (dir / "clean.jsonl").string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(CountLines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("bad.jsonl:3: field 'contacts[0]"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("clean.jsonl: success"), std::string::npos) << r.out;

  // A poses-only recording (the clean log with every contact taken out): undecided, exit 4.
  std::istringstream lines(clean);
  std::ofstream poses_only(dir / "poses_only.jsonl");
  for (std::string line; std::getline(lines, line);) {
    auto j = nlohmann::ordered_json::parse(line);
    if (j.contains("contacts")) j["contacts"] = nlohmann::ordered_json::array();
    poses_only << j.dump() << "\n";
  }
  poses_only.close();
  r = RunIhmbench("check '" + (dir / "poses_only.jsonl").string() + "'");
  EXPECT_EQ(r.exit_code, 4) << r.out << r.err;
  EXPECT_NE(r.out.find("undecided by the rule set paper-2020"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("undecided: R-regrasp: the log records no contacts"), std::string::npos)
      << r.out;

  r = RunIhmbench("check --json tests/data/formats/log.example.jsonl");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.out.find("\"outcome\":\"violation\""), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"rule\":\"R-hold\""), std::string::npos) << r.out;
}

TEST(Cli, RunsATrialInBulletChecksAndScoresIt) {
  const fs::path dir = BrokenDir();
  const Result r = RunIhmbench(
      "run --task scenes/tasks/paper/level3-009_gelatin_box-task2.json --scene "
      "scenes/open_air.json "
      "--strategy hold --log '" +
      (dir / "trial.jsonl").string() + "' --out '" + (dir / "results.jsonl").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("trial 0: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("away: 0 % of the way"), std::string::npos)
      << r.out;  // hold: a success that went nowhere
  const std::string results = ReadAll(dir / "results.jsonl");
  EXPECT_EQ(CountLines(results), 1);
  EXPECT_NE(results.find("\"engine\":\"bullet\""), std::string::npos);
  EXPECT_NE(results.find("\"g_euc_m\":"), std::string::npos);
  // The log it wrote checks as a log from any source would.
  const Result check = RunIhmbench("check '" + (dir / "trial.jsonl").string() + "'");
  EXPECT_NE(check.exit_code, 2) << check.err;
  for (const char* args : {"run --task scenes/tasks/paper/level3-009_gelatin_box-task2.json "
                           "--scene scenes/open_air.json --strategy teleport",
                           "run --task scenes/tasks/paper/level3-009_gelatin_box-task2.json "
                           "--scene scenes/open_air.json --strategy scripted --params '{bad'",
                           "run --task scenes/tasks/paper/level3-009_gelatin_box-task2.json "
                           "--scene scenes/nowhere.json"}) {
    ExpectBadInput(args);
  }
}

TEST(Cli, RendersLogsIntoVideosAndStills) {
  const fs::path dir = BrokenDir();
  const std::string dir_s = dir.string();
  // A hand-written log (two steps, only the palm's pose): the task is found by its name, the hand
  // drawn from the fallback, the R-hold violation framed in red.
  Result r = RunIhmbench("render tests/data/formats/log.example.jsonl --out '" + dir_s +
                         "/example.mp4' --sheet '" + dir_s + "/example.png' --size 320x240");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("frames at 30 fps, 320x240"), std::string::npos) << r.out;
  EXPECT_GT(fs::file_size(dir / "example.mp4"), 1000u);
  EXPECT_GT(fs::file_size(dir / "example.png"), 1000u);

  // A torn last line: rendered up to it, and said so.
  const std::string example = ReadAll(kRoot / "tests" / "data" / "formats" / "log.example.jsonl");
  std::ofstream(dir / "torn.jsonl") << example.substr(0, example.size() - 30);
  r = RunIhmbench("render '" + dir_s + "/torn.jsonl' --out '" + dir_s + "/torn.png' --at 0");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("cut short"), std::string::npos) << r.err;

  // A trial rendered as it runs, its log checked and its video written beside the results.
  r = RunIhmbench(
      "run --task paper/level3/009_gelatin_box-task2 --scene scenes/open_air.json --initial-hold-s "
      "0.5 "
      "--final-hold-s 0.5 --out '" +
      dir_s + "/results.jsonl' --video '" + dir_s + "/trial.mp4'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("wrote " + dir_s + "/trial.mp4"), std::string::npos) << r.out;
  EXPECT_EQ(CountLines(ReadAll(dir / "results.jsonl")), 1);

  for (const std::string& args :
       {std::string("--out '") + dir_s + "/x.avi'", "--out '" + dir_s + "/x.mp4' --size 641x480",
        "--out '" + dir_s + "/x.mp4' --size big", "--out '" + dir_s + "/x.mp4' --camera nowhere",
        "--out '" + dir_s + "/x.mp4' --gl-platform x11", "--out '" + dir_s + "/x.mp4' --fps 0",
        "--out '" + dir_s + "/x.mp4' --at 1", "--out '" + dir_s + "/x.png' --task no/such/task"}) {
    ExpectBadInput("render tests/data/formats/log.example.jsonl " + args);
  }
  // A log whose mesh is gone and whose task is unknown: the file and field, exit 2.
  std::string moved = Replace(example, "\"name\": \"object\", \"role\": \"object\"",
                              "\"name\": \"object\", \"role\": \"object\", \"shape\": [{\"mesh\": "
                              "\"/gone/textured.obj\"}]");
  moved = Replace(moved, "paper/level3/009_gelatin_box-task2", "elsewhere/task");
  std::ofstream(dir / "moved.jsonl") << moved;
  r = RunIhmbench("render '" + dir_s + "/moved.jsonl' --out '" + dir_s + "/moved.png'");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("moved.jsonl: field 'bodies[0].shape[0].mesh'"), std::string::npos) << r.err;

  // Forcing the GPU platform where there is none: exit 1, what failed and what to install.
  r = RunIhmbench("render tests/data/formats/log.example.jsonl --out '" + dir_s +
                  "/gpu.png' --gl-platform device");
  if (r.exit_code != 0) {
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_EQ(CountLines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("EGL device platform"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("install"), std::string::npos) << r.err;
  }
}

TEST(Cli, TheSameRunInTwoProcessesWritesTheSameLog) {
  const fs::path dir = fs::temp_directory_path() / "ihm_cli_determinism";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string run =
      "run --task paper/level3/009_gelatin_box-task2 --scene scenes/table_edge.json --strategy "
      "scripted "
      "--params '{\"keyframes\": [{\"t_s\": 1.0, \"translate_m\": [0, 0, 0.03], \"rotate_deg\": "
      "[0, 0, 20]}]}' "
      "--setup-noise-m 0.001 --seed 7 --initial-hold-s 1 --final-hold-s 1";
  for (const char* k : {"a", "b"}) {
    const Result r = RunIhmbench(run + " --log '" + (dir / k).string() + ".jsonl' --out '" +
                                 (dir / k).string() + ".results.jsonl'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const std::string a = ReadAll(dir / "a.jsonl");
  EXPECT_GT(a.size(), 10000u);
  EXPECT_EQ(a, ReadAll(dir / "b.jsonl"));
}

TEST(Cli, AGraspWiderThanTheStrokeIsABadInput) {
  // The gelatin box is 28 mm thick where the task pinches it; this YuMi opens to 20 mm only.
  const fs::path scene = BrokenDir() / "narrow_gripper.json";
  std::ofstream(scene) << Replace(ReadAll(kRoot / "scenes" / "open_air.json"),
                                  R"("preset": "yumi_smart_gripper")",
                                  R"("preset": "yumi_smart_gripper", "max_width_m": 0.02)");
  const Result r =
      RunIhmbench("run --task paper/level3/009_gelatin_box-task2 --scene '" + scene.string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(CountLines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("field 'initial.hand_pose': the grasp is "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("opens to 20.0 mm"), std::string::npos) << r.err;
}

// A hand-written scene: a Robotiq 2F-85 at 2 ms steps, opening on the potted meat can and then
// closing on nothing. Its fingers press 10 mm into each other at their sliders' soft limit,
// which is the hand's own affair: the trial is a drop the rules see, not a diverged `error`.
TEST(Cli, AHandClosingOnNothingAtCoarseStepsIsNoDivergence) {
  const fs::path scene = fs::temp_directory_path() / "ihm_cli_robotiq_2ms.json";
  std::ofstream(scene)
      << R"({"format": "ihmbench.scene/1", "name": "corner_robotiq", "engine": "bullet",
  "object_pose": {"position": [0.4, 0.1, 0.35], "orientation_wxyz": [0.9659, 0.0, 0.0, 0.2588]},
  "physics": {"dt_s": 0.002, "solver_iterations": 15, "gravity_m_s2": [0.0, 0.0, -9.81]},
  "grippers": [{"name": "hand0", "preset": "robotiq_2f85"}],
  "fixtures": [
    {"name": "corner", "type": "corner", "size_m": [0.3, 0.3, 0.2],
     "pose": {"position": [0.4, 0.1, 0.0], "orientation_wxyz": [1.0, 0.0, 0.0, 0.0]}, "friction": 0.7},
    {"name": "floor", "type": "floor", "size_m": [4.0, 4.0, 0.02],
     "pose": {"position": [0.0, 0.0, -0.01], "orientation_wxyz": [1.0, 0.0, 0.0, 0.0]}, "friction": 0.8}]})";
  const Result r = RunIhmbench(
      "run --task primitives/010_potted_meat_can/pivot-30 --scene '" + scene.string() +
      R"(' --strategy scripted --params '{"keyframes": [{"t_s": 0.2, "grip_force_n": 0}, {"t_s": 1.0, "grip_force_n": 100}, {"t_s": 4.0, "grip_force_n": 100}]}')");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.find("error"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("trial 0: "), std::string::npos) << r.out;
}

TEST(Cli, ObjectsReportsTheCollisionGeometry) {
  const Result r = RunIhmbench("objects --json --samples 20000");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(CountLines(r.out), 12);
  EXPECT_NE(r.out.find("{\"object\":\"009_gelatin_box\",\"faces\":16384,\"hulls\":6,"),
            std::string::npos)
      << r.out;
  // The shipped hulls (ihmbench objects --generate-hulls) stay within 3 mm of the scans.
  std::istringstream lines(r.out);
  for (std::string line; std::getline(lines, line);) {
    const std::string id = line.substr(11, line.find('"', 11) - 11);
    const auto at = line.find("\"hausdorff_m\":");
    ASSERT_NE(at, std::string::npos) << line;
    const double hausdorff_mm = std::stod(line.substr(at + 14)) * 1000;
    EXPECT_LT(hausdorff_mm, 3.0) << id;
  }
}

TEST(Cli, GenerateWritesTheShippedPrimitiveSuiteAgain) {
  const fs::path out = fs::temp_directory_path() / "ihm_cli_primitives";
  fs::remove_all(out);
  const Result r = RunIhmbench("tasks generate --out '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("wrote 48 tasks"), std::string::npos) << r.out;
  const fs::path shipped = kRoot / "scenes" / "tasks" / "primitives";
  int compared = 0;
  for (const auto& entry : fs::directory_iterator(shipped)) {
    if (entry.path().extension() != ".json") continue;
    // The mesh paths differ with the folder; from the mass on, the files match byte for byte.
    const std::string mine = ReadAll(out / entry.path().filename());
    ASSERT_NE(mine.find("\"mass_kg\""), std::string::npos) << entry.path();
    const auto strip_mesh = [](const std::string& text) {
      return text.substr(text.find("\"mass_kg\""));
    };
    EXPECT_EQ(strip_mesh(mine), strip_mesh(ReadAll(entry.path()))) << entry.path();
    ++compared;
  }
  EXPECT_EQ(compared, 48);
}

TEST(Cli, GenerateWithPushableSlidesWritesSlidesAPushMakes) {
  // The shipped gelatin box's 3 cm slide goes towards the fingertips, which reach past the box:
  // push answers infeasible. Asked for pushable slides, the command writes one it can make.
  const fs::path out = fs::temp_directory_path() / "ihm_cli_pushable";
  fs::remove_all(out);
  const Result r = RunIhmbench(
      "tasks generate --objects 009_gelatin_box --pushable-slides --out '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const fs::path slide = out / "009_gelatin_box-slide-0.03.json";
  ASSERT_TRUE(fs::exists(slide)) << r.out;
  EXPECT_NE(ReadAll(slide).find("--pushable-slides"), std::string::npos);
  const auto push = [&](const fs::path& task, const std::string& results) {
    return RunIhmbench("run --task '" + task.string() +
                       "' --scene scenes/table_edge.json --strategy push --out '" +
                       (out / results).string() + "'");
  };
  const Result shipped =
      push(kRoot / "scenes" / "tasks" / "primitives" / "009_gelatin_box-slide-0.03.json",
           "shipped.jsonl");
  EXPECT_NE(shipped.out.find("infeasible"), std::string::npos) << shipped.out;
  const Result pushable = push(slide, "pushable.jsonl");
  ASSERT_EQ(pushable.exit_code, 0) << pushable.err;
  EXPECT_NE(pushable.out.find("trial 0: success"), std::string::npos) << pushable.out;
  const std::string results = ReadAll(out / "pushable.jsonl");
  const auto at = results.find("\"err_pos_m\":", results.find("\"metrics\""));
  ASSERT_NE(at, std::string::npos) << results;
  EXPECT_LT(std::stod(results.substr(at + 12)), 0.005)
      << results;  // within 5 mm of the desired grasp
}

TEST(Cli, TasksPlanarWritesTheShippedPlanarTasksAgain) {
  const fs::path out = fs::temp_directory_path() / "ihm_cli_planar";
  fs::remove_all(out);
  std::string tasks;
  for (const auto& entry : fs::directory_iterator(kRoot / "scenes" / "tasks" / "primitives")) {
    const std::string name = entry.path().filename().string();
    if ((name.find("-pivot-") != std::string::npos || name.find("-slide-") != std::string::npos) &&
        name != "011_banana-slide-0.04.json") {
      tasks += " '" + entry.path().string() + "'";
    }
  }
  const Result r = RunIhmbench("tasks planar --out '" + out.string() + "' --task" + tasks);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  int compared = 0;
  for (const auto& entry :
       fs::recursive_directory_iterator(kRoot / "scenes" / "tasks" / "planar")) {
    if (entry.path().extension() != ".json") continue;
    const fs::path mine =
        out / entry.path().lexically_relative(kRoot / "scenes" / "tasks" / "planar");
    const auto from_mass = [](const std::string& text) {
      return text.substr(std::min(text.size(), text.find("\"mass_kg\"")));
    };
    EXPECT_EQ(from_mass(ReadAll(mine)), from_mass(ReadAll(entry.path()))) << entry.path();
    ++compared;
  }
  EXPECT_EQ(compared, 39);
  // Changes that leave the pad plane have no planar version; nothing is written for them.
  fs::remove_all(out);
  for (const char* task :
       {"primitives/011_banana/slide-0.04", "primitives/009_gelatin_box/flip-180"}) {
    ExpectBadInput("tasks planar --out '" + out.string() + "' --task " + task, "desired.hand_pose");
  }
  EXPECT_FALSE(fs::exists(out));
}

TEST(Cli, RunsPlanarTasksInBox2dAndInBullet) {
  const fs::path dir = BrokenDir();
  const std::string log = (dir / "planar.jsonl").string();
  Result r = RunIhmbench(
      "run --task planar/009_gelatin_box/pivot-30 --scene scenes/planar/open_air.json --strategy "
      "pivot --log '" +
      log + "' --out '" + (dir / "box2d.jsonl").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("trial 0: success"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("% of the way)"), std::string::npos)
      << r.out;  // how far from H_i toward H_d
  const std::string box2d = ReadAll(dir / "box2d.jsonl");
  EXPECT_NE(box2d.find("\"engine\":\"box2d\""), std::string::npos);
  const auto record = nlohmann::json::parse(box2d);
  EXPECT_LT(record["metrics"]["err_or_pct"].get<double>(), 5.0);  // a 30 degree pivot made
  // Its log checks clean, as a Bullet log does.
  EXPECT_EQ(RunIhmbench("check '" + log + "'").exit_code, 0);
  // The same task in Bullet, from the same scene.
  r = RunIhmbench(
      "run --task planar/009_gelatin_box/pivot-30 --scene scenes/planar/open_air.json --engine "
      "bullet --strategy pivot --out '" +
      (dir / "bullet.jsonl").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(ReadAll(dir / "bullet.jsonl").find("\"engine\":\"bullet\""), std::string::npos);
  // A push against the table and a bimanual push, in the plane.
  r = RunIhmbench(
      "run --task planar/033_spatula/slide-0.03 --scene scenes/planar/table_edge.json --strategy "
      "push --out '" +
      (dir / "push.jsonl").string() + "'");
  EXPECT_NE(r.out.find("trial 0: success, err_pos 0."), std::string::npos) << r.out << r.err;
  r = RunIhmbench(
      "run --task planar/033_spatula/slide-0.03 --scene scenes/planar/two_hands_franka.json "
      "--strategy bimanual --out '" +
      (dir / "bimanual.jsonl").string() + "'");
  EXPECT_NE(r.out.find("trial 0: success, err_pos 0."), std::string::npos) << r.out << r.err;

  // A task that is not planar, a task whose change leaves its plane, an unknown engine.
  std::string text =
      ReadAll(kRoot / "scenes" / "tasks" / "primitives" / "009_gelatin_box-flip-180.json");
  text.insert(text.rfind('}'), ", \"planar\": true");
  const size_t mesh = text.find("../../../data");
  text.replace(mesh, 13, (kRoot / "data").string());
  std::ofstream(dir / "flip.json") << text;
  for (const auto& [args, field] : std::vector<std::pair<std::string, std::string>>{
           {"run --task primitives/009_gelatin_box/pivot-30 --scene scenes/planar/open_air.json",
            "'planar'"},
           {"run --task '" + (dir / "flip.json").string() + "' --scene scenes/planar/open_air.json",
            "'planar'"},
           {"run --task planar/009_gelatin_box/pivot-30 --scene scenes/open_air.json --engine ode",
            "--engine"}}) {
    ExpectBadInput(args + " --out '" + (dir / "bad.jsonl").string() + "'", field);
  }
}

TEST(Cli, PlansLevelThreeTasksOnTheManipulationGraph) {
  const fs::path dir = BrokenDir();
  const std::string cache = (dir / "cache").string();
  // The paper's task: planned, its graph cached, then read back for the same plan.
  Result r = RunIhmbench("plan --task paper/level3/009_gelatin_box-task2 --cache '" + cache + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("built in"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("planned errors: err_pos"), std::string::npos) << r.out;
  const std::string first_plan = r.out.substr(r.out.find("moves"));
  r = RunIhmbench("plan --task paper/level3/009_gelatin_box-task2 --cache '" + cache + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("read from the cache"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.substr(r.out.find("moves")), first_plan);

  // A hand-written task: a half turn and 5 cm across the gelatin box. The palm clears the box
  // only with the fingers pointing inwards from an edge, so the turn must pass through −y.
  const std::string task =
      R"({"format": "ihmbench.task/1", "name": "handwritten/gelatin-half-turn", "level": 3,
    "object": {"id": "009_gelatin_box", "mesh": ")" +
      (kRoot / "data/ycb/009_gelatin_box/textured.obj").string() + R"(",
               "mass_kg": 0.097, "friction": 0.5,
               "X_MO": {"position": [-0.022766, -0.008271, 0.015015], "orientation_wxyz": [1, 0, 0, 0]}},
    "initial": {"hand_pose": {"position": [0.025, 0.015, -0.00115], "orientation_wxyz": [0, 0, 0, 1]},
                "contacts": [[0.025, 0.015, -0.016], [0.025, 0.015, 0.0137]],
                "contact_region": {"around_contacts": {"radius_m": 0.01}}},
    "desired": {"hand_pose": {"position": [-0.025, 0.015, -0.00115], "orientation_wxyz": [1, 0, 0, 0]},
                "contacts": [[-0.025, 0.015, -0.016], [-0.025, 0.015, 0.0137]],
                "contact_region": {"around_contacts": {"radius_m": 0.01}}}})";
  std::ofstream(dir / "half-turn.json") << task;
  r = RunIhmbench("plan --task '" + (dir / "half-turn.json").string() + "' --no-cache --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto plan = nlohmann::json::parse(r.out);
  EXPECT_TRUE(plan["found"].get<bool>());
  double turned_deg = 0.0;
  for (const auto& step : plan["steps"]) {
    if (step["move"] == "rotate") turned_deg += step["angle_deg"].get<double>();
  }
  EXPECT_NEAR(turned_deg, 180.0, 1.0);
  EXPECT_LT(plan["metrics"]["err_pos_m"].get<double>(), 0.003);
  EXPECT_LT(plan["metrics"]["g_euc_m"].get<double>(), 0.01);

  // No plan is an outcome (exit 3, the reason said); bad input is exit 2 with one line.
  r = RunIhmbench("plan --task paper/level3/003_cracker_box-task1 --gripper yumi --no-cache");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.out.find("no plan: the initial grasp is no pinch"), std::string::npos) << r.out;
  for (const char* args :
       {"plan --task nowhere.json", "plan --task paper/level3/003_cracker_box-task1 --gripper claw",
        "plan --task paper/level3/003_cracker_box-task1 --area-size-m 0"}) {
    ExpectBadInput(args);
  }
}

TEST(Cli, RunsTheDmgStrategyAndReportsItsMoves) {
  const fs::path dir = BrokenDir();
  const Result r = RunIhmbench(
      "run --task paper/level3/009_gelatin_box-task2 --scene scenes/table_edge.json --strategy dmg "
      "--params '{\"cache_dir\": \"" +
      (dir / "cache").string() + "\"}' --out '" + (dir / "results.jsonl").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto record = nlohmann::json::parse(ReadAll(dir / "results.jsonl"));
  EXPECT_EQ(record["outcome"], "success") << record.dump();
  EXPECT_GT(record["times"]["offline_s"].get<double>(), 0.0);
  EXPECT_FALSE(record["strategy_report"]["executed"].empty()) << record.dump();
  EXPECT_LT(record["metrics"]["err_pos_m"].get<double>(), 0.015) << record.dump();
  // The potted meat can's plan slides to 1 cm from the can's end: beyond what a table allows the
  // Franka's palm, within what the second hand's narrower fingertips do.
  const Result can = RunIhmbench(
      "run --task paper/level3/010_potted_meat_can-task4 --scene scenes/two_hands_franka.json "
      "--strategy dmg --params '{\"cache_dir\": \"\"}' --out '" +
      (dir / "can.jsonl").string() + "'");
  ASSERT_EQ(can.exit_code, 0) << can.err;
  const auto can_record = nlohmann::json::parse(ReadAll(dir / "can.jsonl"));
  EXPECT_EQ(can_record["outcome"], "success") << can_record.dump();
  // Each executed move says what it was seen to do: the can slid most of its 5.5 cm.
  const std::string first_move = can_record["strategy_report"]["executed"][0];
  const std::string by = " cm by bimanual, observed ";
  ASSERT_TRUE(first_move.starts_with("translate 5.") && first_move.find(by) != std::string::npos)
      << can_record.dump();
  EXPECT_GT(std::stod(first_move.substr(first_move.find(by) + by.size())), 3.0) << first_move;
  EXPECT_LT(can_record["metrics"]["err_pos_m"].get<double>(), 0.015) << can_record.dump();

  // Level II: the region alone; planned to it, pushed and turned there, the region error shrinks.
  const Result region = RunIhmbench(
      "run --task paper/level2/009_gelatin_box-task2 --scene scenes/table_edge.json --strategy dmg "
      "--params '{\"cache_dir\": \"\"}' --out '" +
      (dir / "region.jsonl").string() + "'");
  ASSERT_EQ(region.exit_code, 0) << region.err;
  const auto region_record = nlohmann::json::parse(ReadAll(dir / "region.jsonl"));
  EXPECT_EQ(region_record["outcome"], "success") << region_record.dump();
  EXPECT_TRUE(region_record["metrics"]["err_pos_m"].is_null());
  EXPECT_LT(region_record["metrics"]["g_euc_m"].get<double>(), 0.01) << region_record.dump();
  EXPECT_GT(region_record["metrics"]["progress"].get<double>(), 0.5) << region_record.dump();

  // No in-hand plan (a flip: the fingers swap faces, which no walk on the surface does): an
  // infeasible trial, not an error.
  const Result none = RunIhmbench(
      "run --task primitives/009_gelatin_box/flip-180 --scene scenes/table_edge.json --strategy "
      "dmg "
      "--params '{\"cache_dir\": \"\"}' --out '" +
      (dir / "none.jsonl").string() + "'");
  ASSERT_EQ(none.exit_code, 0) << none.err;
  const auto infeasible = nlohmann::json::parse(ReadAll(dir / "none.jsonl"));
  EXPECT_EQ(infeasible["outcome"], "infeasible") << infeasible.dump();
  EXPECT_NE(infeasible["cause"].get<std::string>().find("no in-hand plan"), std::string::npos)
      << infeasible.dump();
  ExpectBadInput(
      "run --task paper/level3/009_gelatin_box-task2 --scene scenes/table_edge.json --strategy dmg "
      "--params '{\"angle_steps\": 2.5}'");
}

TEST(Cli, DemoRunsOnTheShippedData) {
  const fs::path out = fs::temp_directory_path() / "ihm_cli_demo";
  fs::remove_all(out);
  const Result r = RunIhmbench("demo --out '" + out.string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("Validated 203 task files"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("570 trials (0 already done, 570 run"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1053 trials (0 already done, 1053 run"), std::string::npos)
      << r.out;  // the planar suite
  EXPECT_TRUE(fs::exists(out / "planar-report" / "index.html"));
  EXPECT_TRUE(fs::exists(out / "videos" / "planar-pivot.mp4"));
  for (const char* task : {"009_gelatin_box-task2", "003_cracker_box-task1", "033_spatula-task2",
                           "010_potted_meat_can-task4"}) {
    EXPECT_NE(r.out.find(std::string("paper/level3/") + task + ": "), std::string::npos) << task;
  }
  // Each of the four planned, with its planned errors.
  std::size_t planned = 0;
  for (std::size_t at = r.out.find("planned errors:"); at != std::string::npos;
       at = r.out.find("planned errors:", at + 1))
    ++planned;
  EXPECT_EQ(planned, 4u) << r.out;
  EXPECT_EQ(CountLines(ReadAll(out / "tasks.csv")), 204);  // a header and 203 tasks
  EXPECT_EQ(CountLines(ReadAll(out / "sweep" / "results.jsonl")), 570);
  EXPECT_TRUE(fs::exists(out / "report" / "index.html"));
  EXPECT_TRUE(fs::exists(out / "real-robot-report" / "index.html"));
  for (const char* strategy : {"hold", "pivot", "push", "bimanual", "toss", "auto"}) {
    EXPECT_GT(fs::file_size(out / "videos" / (std::string(strategy) + ".mp4")), 10000u) << strategy;
    EXPECT_TRUE(fs::exists(out / "videos" / (std::string(strategy) + ".png"))) << strategy;
  }
  // The pages it writes open in a browser: a viewer per strategy, the report.
  ASSERT_FALSE(Chromium().empty()) << "no chromium: scripts/install-deps.sh installs it";
  for (const char* strategy : {"pivot", "toss"}) {
    const std::string dom = OpenInChromium(out / "videos" / (std::string(strategy) + ".html"), "");
    EXPECT_TRUE(ViewerDrewWithoutError(dom)) << strategy << ": " << dom.substr(0, 3000);
  }
  EXPECT_NE(OpenInChromium(out / "report" / "index.html", "").find("Strategies × task kinds"),
            std::string::npos);
  // The paper's benchmark: 7 strategies × 16 tasks × 5 trials, its tables beside the paper's.
  EXPECT_EQ(CountLines(ReadAll(out / "paper-sweep" / "results.jsonl")), 560);
  const std::string paper = ReadAll(out / "paper-report" / "level1.html") +
                            ReadAll(out / "paper-report" / "level2.html") +
                            ReadAll(out / "paper-report" / "level3.html");
  EXPECT_NE(paper.find("The paper's Table II"), std::string::npos);
  EXPECT_NE(paper.find("The paper's Table III"), std::string::npos);
  EXPECT_NE(paper.find("Level II"), std::string::npos);
  EXPECT_TRUE(fs::exists(out / "paper-report" / "table3-level3.tex"));
}

}  // namespace
