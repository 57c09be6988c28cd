#pragma once
// A sweep folder's manifest.json (ihmbench.sweep/1): what the sweep was asked (suite, options),
// the hashes of every input it read, and its id. --resume and merge rebuild the plan from it and
// refuse when an input changed.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "sweep/sweep_plan.h"
#include "sweep/sweep_runner.h"

namespace ihm::sweep {

inline constexpr const char* kManifestFormat = "ihmbench.sweep/1";

struct Manifest {
  std::string sweep_id;
  std::filesystem::path suite_file;  // absolute
  std::vector<std::string> strategies;
  std::optional<int> trials;
  std::optional<std::string> engine;  // --engine, when given
  std::vector<std::string> vary;      // as given
  int shard_index = 0;
  int shard_count = 1;
  bool keep_logs = false;
  double trial_limit_s = kDefaultTrialLimit_s;
  int total_trials = 0;  // the whole sweep's
  int shard_trials = 0;  // this folder's
  std::vector<InputFile> inputs;
};

Manifest MakeManifest(const SweepPlan& plan, const std::filesystem::path& suite_file,
                      const SweepOptions& options, const std::vector<std::string>& vary_texts,
                      const RunnerOptions& runner);
void WriteManifest(const Manifest& manifest, const std::filesystem::path& file);
// Throws InputError naming the file and field.
Manifest ReadManifest(const std::filesystem::path& file);
// The options the manifest was made with.
SweepOptions OptionsOf(const Manifest& manifest);
// Throws InputError naming the input that changed since `manifest` was written.
void CheckSameInputs(const Manifest& manifest, const SweepPlan& plan, const std::string& where);

}  // namespace ihm::sweep
