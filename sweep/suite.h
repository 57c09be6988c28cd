#pragma once
// An ihmbench.suite/1 file: which tasks, in which scenes, with which strategy configurations, how
// many trials. docs/sweeps.md has the format; scenes/suites/ ships examples.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace ihm::sweep {

inline constexpr const char* kSuiteFormat = "ihmbench.suite/1";

struct StrategyConfig {
  std::string name;
  nlohmann::ordered_json params = nlohmann::ordered_json::object();
};

struct SuiteEntry {
  std::vector<std::string> task_globs;  // shell patterns over task names ("paper/level3/*")
  std::filesystem::path scene_file;     // resolved against the suite file
  std::vector<StrategyConfig> strategies;
};

struct Suite {
  std::string name;
  std::filesystem::path file;
  std::vector<std::filesystem::path>
      task_paths;  // files or folders of tasks; empty: the shipped ones
  int trials = 5;
  long long seed = 0;
  double setup_noise_m = 0.0;
  double setup_noise_rad = 0.0;
  std::vector<SuiteEntry> entries;
};

// Throws InputError naming the file and field.
Suite ReadSuite(const std::filesystem::path& file);

}  // namespace ihm::sweep
