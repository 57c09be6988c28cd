#include "sweep/suite.h"

#include "core/input_error.h"
#include "core/internal/json_node.h"
#include "core/trial.h"

namespace ihm::sweep {
namespace {

using internal::Json;
using internal::JsonNode;

StrategyConfig ParseStrategy(const JsonNode& node) {
  StrategyConfig config;
  if (node.json().is_string()) {
    config.name = node.NonEmptyString();
    return config;
  }
  node.ExpectKeys({"name", "params"});
  config.name = node.At("name").NonEmptyString();
  if (const auto params = node.Find("params")) {
    if (!params->json().is_object()) params->Fail("expected a JSON object of strategy parameters");
    config.params = params->json();
  }
  return config;
}

}  // namespace

Suite ReadSuite(const std::filesystem::path& file) {
  const Json doc = internal::ReadJsonFile(file);
  internal::CheckFormat(doc, "ihmbench.suite", 1, file.string());
  const JsonNode root(doc, file.string());
  root.ExpectKeys({"format", "name", "task_paths", "trials", "seed", "setup_noise_m",
                   "setup_noise_rad", "entries"});
  Suite suite;
  suite.file = file;
  suite.name = root.At("name").NonEmptyString();
  const std::filesystem::path dir = file.parent_path();
  if (const auto paths = root.Find("task_paths")) {
    for (const auto& p : paths->Elements())
      suite.task_paths.push_back(
          std::filesystem::absolute(dir / p.NonEmptyString()).lexically_normal());
  }
  if (const auto trials = root.Find("trials")) {
    suite.trials = trials->Int();
    if (suite.trials < 1 || suite.trials > kMaxTrialsPerCase) {
      trials->Fail("must be 1.." + std::to_string(kMaxTrialsPerCase) + ", got " +
                   std::to_string(suite.trials));
    }
  }
  if (const auto seed = root.Find("seed")) {
    suite.seed = seed->Int();
    if (suite.seed < 0) seed->Fail("must be >= 0, got " + seed->json().dump());
  }
  if (const auto noise = root.Find("setup_noise_m"))
    suite.setup_noise_m = noise->NonNegativeNumber();
  if (const auto noise = root.Find("setup_noise_rad"))
    suite.setup_noise_rad = noise->NonNegativeNumber();
  const auto entries = root.At("entries").Elements();
  if (entries.empty()) root.At("entries").Fail("a suite needs at least one entry");
  for (const auto& e : entries) {
    SuiteEntry entry;
    e.ExpectKeys({"tasks", "scene", "strategies"});
    for (const auto& glob : e.At("tasks").Elements())
      entry.task_globs.push_back(glob.NonEmptyString());
    if (entry.task_globs.empty()) e.At("tasks").Fail("list at least one task name or pattern");
    entry.scene_file =
        std::filesystem::absolute(dir / e.At("scene").NonEmptyString()).lexically_normal();
    if (const auto strategies = e.Find("strategies")) {
      for (const auto& s : strategies->Elements()) entry.strategies.push_back(ParseStrategy(s));
    }
    suite.entries.push_back(std::move(entry));
  }
  return suite;
}

}  // namespace ihm::sweep
