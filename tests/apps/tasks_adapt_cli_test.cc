// `ihmbench tasks adapt`: the shipped adapted tasks are its output, and its bad input.
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/cli_runner.h"

namespace ihm::testing {
namespace {

namespace fs = std::filesystem;
const fs::path kRoot = IHM_SOURCE_ROOT;

// A task file's text with its object mesh path made absolute (the same mesh from any folder).
std::string WithAbsoluteMesh(const fs::path& file) {
  const std::string text = ReadAll(file);
  const std::regex mesh_line("\"mesh\": \"([^\"]+)\"");
  std::smatch m;
  if (!std::regex_search(text, m, mesh_line)) return text;
  const fs::path mesh = (fs::absolute(file).parent_path() / m[1].str()).lexically_normal();
  return m.prefix().str() + "\"mesh\": \"" + mesh.string() + "\"" + m.suffix().str();
}

std::set<std::string> FileNames(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.insert(entry.path().filename());
  return names;
}

TEST(TasksAdapt, TheShippedAdaptedTasksAreTheCommandsOutput) {
  for (const std::string gripper : {"yumi_smart_gripper", "franka_hand", "robotiq_2f85"}) {
    const fs::path out = FreshDir("ihm_adapt_" + gripper);
    const Result r =
        RunIhmbench("tasks adapt --gripper " + gripper + " --out '" + out.string() + "'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("of 100 tasks to the " + gripper), std::string::npos) << r.out;
    const fs::path shipped = kRoot / "scenes" / "tasks" / "adapted" / gripper;
    ASSERT_EQ(FileNames(out), FileNames(shipped)) << gripper;
    for (const std::string& name : FileNames(out)) {
      const std::string made =
          name.ends_with(".json") ? WithAbsoluteMesh(out / name) : ReadAll(out / name);
      const std::string kept =
          name.ends_with(".json") ? WithAbsoluteMesh(shipped / name) : ReadAll(shipped / name);
      EXPECT_EQ(made, kept) << gripper << "/" << name
                            << ": regenerate with `ihmbench tasks adapt --gripper " << gripper
                            << "`";
    }
  }
}

// A user's own Level I task (a palm 5 cm above the gelatin box turned 30° about the box's thin
// axis): adapted to a YuMi pinch that keeps T, and written with its Level II version.
TEST(TasksAdapt, AUsersOwnTaskFileIsAdaptedWithItsLevelIIVersion) {
  const fs::path dir = FreshDir("ihm_adapt_own");
  const std::string mesh = (kRoot / "data" / "ycb" / "009_gelatin_box" / "textured.obj").string();
  std::ofstream(dir / "turn.json") << R"({"format": "ihmbench.task/1", "name": "mine/turn",
      "level": 1, "object": {"id": "009_gelatin_box", "mesh": ")"
                                   << mesh << R"(", "mass_kg": 0.097, "friction": 0.5},
      "initial": {"hand_pose": {"position": [0, 0, 0.05], "orientation_wxyz": [1, 0, 0, 0]}},
      "desired": {"hand_pose": {"position": [0, 0, 0.05],
                                "orientation_wxyz": [0.9659258, 0, 0, 0.2588190]}}})";
  const fs::path out = dir / "out";
  const Result r = RunIhmbench("tasks adapt --gripper yumi_smart_gripper --tasks '" +
                               (dir / "turn.json").string() + "' --out '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("adapted 1 of 1 tasks"), std::string::npos) << r.out;
  const std::string level1 = ReadAll(out / "turn.json");
  EXPECT_NE(level1.find("\"adapted/yumi_smart_gripper/mine/turn\""), std::string::npos) << level1;
  EXPECT_NE(level1.find("\"from\": \"mine/turn\""), std::string::npos) << level1;
  const std::string level2 = ReadAll(out / "turn-level2.json");
  EXPECT_NE(level2.find("\"level\": 2"), std::string::npos) << level2;
  EXPECT_NE(level2.find("\"around_contacts\""), std::string::npos) << level2;
  const Result validated = RunIhmbench("tasks validate '" + out.string() + "'");
  EXPECT_EQ(validated.exit_code, 0) << validated.out << validated.err;
  const Result empty = RunIhmbench("tasks adapt --gripper yumi_smart_gripper --tasks '" +
                                   FreshDir("ihm_adapt_none").string() + "'");
  EXPECT_EQ(empty.exit_code, 2);
  EXPECT_NE(empty.err.find("holds no task file"), std::string::npos) << empty.err;
}

TEST(TasksAdapt, BadInputIsOneLineAndExitTwo) {
  const Result unknown = RunIhmbench("tasks adapt --gripper allegro");
  EXPECT_EQ(unknown.exit_code, 2);
  const Result none = RunIhmbench("tasks adapt --gripper franka_hand --tasks 'paper/level9/*'");
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("matches no shipped task"), std::string::npos) << none.err;
  const Result level3 =
      RunIhmbench("tasks adapt --gripper franka_hand --tasks 'paper/level3/009_gelatin_box-task2'");
  EXPECT_EQ(level3.exit_code, 2);
  EXPECT_NE(level3.err.find("adapt takes Level I tasks"), std::string::npos) << level3.err;
}

}  // namespace
}  // namespace ihm::testing
