// The hardware's limits as a user meets them on the command line: the demo's trials audited
// against the robots' figures, and a scene's bad limits answered as bad input.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/cli_runner.h"

namespace {

namespace fs = std::filesystem;
using ihm::testing::ExpectBadInput;
using ihm::testing::Result;
using ihm::testing::RunIhmbench;

// Every strategy's trial of the demo's suite, once each, stays within its robots' published
// limits, as the logs show them to the audit (`ihmbench check`): the palm's speed, acceleration
// and turn rate, the pads' rate and the reach.
TEST(HardwareCli, EveryDemoTrialStaysWithinItsHardware) {
  const fs::path out = fs::temp_directory_path() / "ihm_cli_hardware";
  fs::remove_all(out);
  const Result sweep = RunIhmbench(
      "sweep scenes/suites/demo.json --trials 1 --logs --jobs 2 --out '" + out.string() + "'");
  ASSERT_EQ(sweep.exit_code, 0) << sweep.err;
  const Result check = RunIhmbench("check --json '" + (out / "logs").string() + "'/*.jsonl.gz");
  ASSERT_NE(check.exit_code, 2) << check.err;
  std::istringstream lines(check.out);
  std::string line;
  int audited = 0;
  while (std::getline(lines, line)) {
    const auto verdict = nlohmann::json::parse(line);
    const auto& hardware = verdict.at("hardware");
    ASSERT_FALSE(hardware.contains("unaudited")) << line;
    EXPECT_EQ(hardware.at("limits"), "hardware");
    ++audited;
    for (const auto& over : hardware.at("over")) {
      const std::string limit = over.at("limit");
      ADD_FAILURE() << verdict.at("log").get<std::string>() << ": hand " << over.at("hand") << " "
                    << limit << " " << over.at("measured") << " over " << over.at("allowed")
                    << " at " << over.at("t_s") << " s";
    }
  }
  EXPECT_EQ(audited, 114);  // 19 task-scene pairs × 6 strategies
}

// A scene whose arm or limits are wrong: exit 2, one line naming the file, the field, the value.
TEST(HardwareCli, BadLimitsInASceneAreBadInput) {
  const fs::path dir = fs::temp_directory_path() / "ihm_cli_bad_limits";
  fs::create_directories(dir);
  const auto scene = [&](const std::string& name, const std::string& gripper) {
    const fs::path file = dir / name;
    std::ofstream(file)
        << R"({"format": "ihmbench.scene/1", "name": "x", "engine": "bullet", "grippers": [)"
        << gripper << "]}";
    return "run --task primitives/009_gelatin_box/pivot-30 --strategy hold --out '" +
           (dir / "r.jsonl").string() + "' --scene '" + file.string() + "'";
  };
  ExpectBadInput(scene("unknown_arm.json",
                       R"({"name": "hand0", "preset": "yumi_smart_gripper", "arm": "kuka_iiwa"})"),
                 "field 'grippers[0].arm.preset': unknown arm preset \"kuka_iiwa\"");
  ExpectBadInput(
      scene("negative.json",
            R"({"name": "hand0", "preset": "yumi_smart_gripper", "arm": {"speed_m_s": -1.5}})"),
      "field 'grippers[0].arm.speed_m_s': must be > 0, got -1.5");
  ExpectBadInput(
      scene("zero_fingers.json",
            R"({"name": "hand0", "preset": "yumi_smart_gripper", "finger_speed_m_s": 0})"),
      "field 'grippers[0].finger_speed_m_s': must be > 0, got 0");
  ExpectBadInput(scene("far_base.json", R"({"name": "hand0", "preset": "yumi_smart_gripper",
      "arm": {"base_pose": {"position": [-1.0, 0.0, 0.3], "orientation_wxyz": [1, 0, 0, 0]}}})"),
                 "field 'grippers[0].arm.base_pose': the hand starts");
}

}  // namespace
