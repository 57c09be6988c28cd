// Cheating trials in the simulator, each caught by the rule checker with the right rule; and the
// honest control next to them is not flagged.
#include <filesystem>
#include <fstream>
#include <set>

#include <gtest/gtest.h>

#include "core/internal/json_node.h"
#include "core/internal/text_file.h"
#include "rules/rule_checker.h"
#include "sim/bullet/bullet_world.h"
#include "tests/support/protocol_record.h"
#include "trial/protocol.h"

namespace ihm::strategies {
namespace {

namespace fs = std::filesystem;
const fs::path kRoot = IHM_SOURCE_ROOT;
const fs::path kCheats = kRoot / "scenes" / "cheats";

// The violations' rules, and their sentences in *sentences.
std::set<std::string> RulesOf(const std::string& scene_file, const std::string& strategy_name,
                              const nlohmann::ordered_json& params, const std::string& log_name,
                              std::string* sentences = nullptr, double final_hold_s = 5.0) {
  const Task task =
      ReadTask(kRoot / "scenes" / "tasks" / "paper" / "level3-009_gelatin_box-task2.json");
  const Scene scene = ReadScene(kCheats / scene_file);
  auto strategy = MakeStrategy(strategy_name, params, "test");
  trial::TrialOptions options;
  options.log_file = fs::temp_directory_path() / log_name;
  options.final_hold_s = final_hold_s;
  MeshCache meshes;
  testing::RunProtocolRecord(task, scene, *strategy, params, sim::MakeBulletWorld, options, meshes);
  std::set<std::string> rules;
  for (const auto& v : rules::CheckLog(*options.log_file).violations) {
    rules.insert(v.rule);
    if (sentences != nullptr) *sentences += v.sentence + "\n";
  }
  return rules;
}

TEST(Cheats, HeldAboveTheTableIsClean) {
  EXPECT_EQ(RulesOf("above_table.json", "hold", {}, "ihm_cheat_control.jsonl"),
            std::set<std::string>{});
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
