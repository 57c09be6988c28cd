#include "rules/rule_set.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "tests/support/expect_input_error.h"

namespace ihm::rules {
namespace {

namespace fs = std::filesystem;

fs::path Write(const std::string& name, const std::string& text) {
  const fs::path file = fs::temp_directory_path() / name;
  std::ofstream(file) << text;
  return file;
}

TEST(RuleSet, ThePapersIsBuiltIn) {
  const RuleConfig paper = ReadRuleSet("paper-2020");
  EXPECT_EQ(paper.name, "paper-2020");
  EXPECT_EQ(paper.hold_s, 5.0);
}

TEST(RuleSet, AFileNamesItselfAndChangesWhatItLists) {
  const fs::path file =
      Write("ihm_rules_lab.json",
            R"({"format": "ihmbench.rules/1", "name": "lab-3s", "hold_s": 3, "min_jump_m": 0.01})");
  const RuleConfig lab = ReadRuleSet(file.string());
  EXPECT_EQ(lab.name, "lab-3s");
  EXPECT_EQ(lab.hold_s, 3.0);
  EXPECT_EQ(lab.min_jump_m, 0.01);
  EXPECT_EQ(lab.contact_force_n, RuleConfig{}.contact_force_n);  // the rest as the paper's
}

TEST(RuleSet, BadFilesAreOneLineNamingTheField) {
  const std::pair<const char*, const char*> cases[] = {
      {R"({"format": "ihmbench.rules/1", "name": "x", "hold_time": 3})", "hold_time"},
      {R"({"format": "ihmbench.rules/1", "name": "x", "hold_s": 0})", "hold_s"},
      {R"({"format": "ihmbench.rules/1", "name": "x", "squeeze_normal_cos": 2})",
       "squeeze_normal_cos"},
      {R"({"format": "ihmbench.rules/1", "hold_s": 3})", "name"},
      {R"({"format": "ihmbench.rules/1", "name": "paper-2020", "hold_s": 1})", "built-in"},
      {R"({"format": "ihmbench.task/1", "name": "x"})", "format"},
  };
  for (const auto& [text, word] : cases) {
    const fs::path file = Write("ihm_rules_bad.json", text);
    const std::string error = testing::InputErrorOf([&] { ReadRuleSet(file.string()); });
    EXPECT_NE(error.find(word), std::string::npos) << text << " -> " << error;
    EXPECT_NE(error.find(file.string()), std::string::npos) << error;
  }
}

}  // namespace
}  // namespace ihm::rules
