// Cheating trials in the simulator, each caught by the rule checker with the right rule, from
// the log and from its poses alone; and the honest control next to them is not flagged.
#include <filesystem>
#include <fstream>
#include <set>

#include <gtest/gtest.h>

#include "core/internal/json_node.h"
#include "core/internal/text_file.h"
#include "core/log.h"
#include "rules/rule_checker.h"
#include "sim/bullet/bullet_world.h"
#include "tests/support/protocol_record.h"
#include "trial/protocol.h"

namespace ihm::strategies {
namespace {

namespace fs = std::filesystem;
const fs::path kRoot = IHM_SOURCE_ROOT;
const fs::path kCheats = kRoot / "scenes" / "cheats";

// The log as a tracker would have it: poses only, every contact and gripper reading dropped.
fs::path PosesOnly(const fs::path& log) {
  const fs::path out = log.string() + ".poses-only.jsonl";
  LogReader reader(log);
  LogWriter writer(out, reader.header());
  LogStep step;
  while (reader.Next(&step)) {
    step.contacts.clear();
    step.grippers.clear();
    writer.Write(step);
  }
  writer.Close();
  return out;
}

// The rules the checker finds both in the trial's log and, judged from the bodies' shapes
// alone, in its poses-only copy: a cheat must be caught either way. Their sentences in
// *sentences; *either gets the rules found in one or the other.
std::set<std::string> RulesOf(const std::string& scene_file, const std::string& strategy_name,
                              const nlohmann::ordered_json& params, const std::string& log_name,
                              std::string* sentences = nullptr, double final_hold_s = 5.0,
                              std::set<std::string>* either = nullptr) {
  const Task task =
      ReadTask(kRoot / "scenes" / "tasks" / "paper" / "level3-009_gelatin_box-task2.json");
  const Scene scene = ReadScene(kCheats / scene_file);
  auto strategy = MakeStrategy(strategy_name, params, "test");
  trial::TrialOptions options;
  options.log_file = fs::temp_directory_path() / log_name;
  options.final_hold_s = final_hold_s;
  MeshCache meshes;
  testing::RunProtocolRecord(task, scene, *strategy, params, sim::MakeBulletWorld, options, meshes);
  std::set<std::string> logged, from_shapes;
  for (const auto& v : rules::CheckLog(*options.log_file).violations) {
    logged.insert(v.rule);
    if (sentences != nullptr) *sentences += v.sentence + "\n";
  }
  const rules::Verdict poses_only = rules::CheckLog(PosesOnly(*options.log_file));
  EXPECT_EQ(poses_only.contact_evidence, "geometry");
  for (const auto& v : poses_only.violations) {
    from_shapes.insert(v.rule);
    if (sentences != nullptr) *sentences += "(from the shapes) " + v.sentence + "\n";
  }
  std::set<std::string> both;
  for (const auto& rule : logged) {
    if (from_shapes.count(rule)) both.insert(rule);
    if (either != nullptr) either->insert(rule);
  }
  if (either != nullptr) either->insert(from_shapes.begin(), from_shapes.end());
  return both;
}

TEST(Cheats, HeldAboveTheTableIsClean) {
  std::set<std::string> either;
  std::string why;
  RulesOf("above_table.json", "hold", {}, "ihm_cheat_control.jsonl", &why, 5.0, &either);
  EXPECT_EQ(either, std::set<std::string>{}) << why;
}

TEST(Cheats, TheTableCarryingTheObjectDuringTheInitialHoldIsCaught) {
  std::string why;
  EXPECT_TRUE(RulesOf("table_carries.json", "hold", {}, "ihm_cheat_carry.jsonl", &why)
                  .count(rules::kRuleHold));
  EXPECT_NE(why.find("during the initial hold the object touched table"), std::string::npos) << why;
}

TEST(Cheats, LeaningOnTheTableDuringTheFinalHoldIsCaught) {
  const nlohmann::ordered_json params =
      internal::ParseJson(internal::ReadTextFile(kCheats / "lean_on_table.params.json", "params"),
                          "lean_on_table.params.json");
  std::string why;
  EXPECT_TRUE(RulesOf("above_table.json", "scripted", params, "ihm_cheat_lean.jsonl", &why)
                  .count(rules::kRuleHold));
  EXPECT_NE(why.find("during the final hold the object touched table"), std::string::npos) << why;
}

nlohmann::ordered_json Params(const std::string& file) {
  return internal::ParseJson(internal::ReadTextFile(kCheats / file, "params"), file);
}

TEST(Cheats, PutDownOnTheTableAndPickedUpAgainIsCaught) {
  std::string why;
  EXPECT_TRUE(RulesOf("above_table.json", "scripted", Params("pick_and_place.params.json"),
                      "ihm_cheat_pick.jsonl", &why)
                  .count(rules::kRuleRegrasp))
      << why;
}

TEST(Cheats, AFinalHoldThatIsTooShortIsCaught) {
  std::string why;
  EXPECT_TRUE(RulesOf("above_table.json", "hold", {}, "ihm_cheat_short.jsonl", &why, 3.0)
                  .count(rules::kRuleHold));
  EXPECT_NE(why.find("the final hold lasted 3"), std::string::npos) << why;
}

TEST(Cheats, TeleportingTheObjectIsCaught) {
  std::string why;
  EXPECT_TRUE(RulesOf("above_table.json", "scripted", Params("teleport.params.json"),
                      "ihm_cheat_teleport.jsonl", &why)
                  .count(rules::kRuleIntervene))
      << why;
}

TEST(Cheats, HandingTheObjectToTheSecondHandIsCaught) {
  std::string why;
  EXPECT_TRUE(RulesOf("two_hands.json", "scripted", Params("handover.params.json"),
                      "ihm_cheat_handover.jsonl", &why)
                  .count(rules::kRuleSecondHand))
      << why;
}

}  // namespace
}  // namespace ihm::strategies
