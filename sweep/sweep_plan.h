#pragma once
// A sweep's trials in their canonical order: entries × tasks (by name) × strategy configs ×
// variations × trial index. Each trial has an id (a hash of everything that defines it), so a
// resumed or sharded sweep knows which trials it has and a merge puts them back in order.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/scene.h"
#include "core/task.h"
#include "sweep/suite.h"
#include "trial/protocol.h"

namespace ihm::sweep {

// --vary KEY=LO:HI:N (N values evenly spaced from LO to HI) or KEY=V. Keys: friction (the
// object's), mass_scale (times the object's mass), pad_friction (every gripper's pads),
// grip_force_n, setup_noise_m, setup_noise_rad, params.NAME (a numeric strategy parameter).
struct Variation {
  std::string key;
  std::vector<double> values;
  std::string text;  // as given, for the manifest
};
// Throws InputError naming "--vary" and the text.
Variation ParseVariation(const std::string& text);

// The most trials one sweep plans (over all its shards) and the most combinations its --vary
// grid makes: each planned trial holds its key in memory, about a kilobyte.
inline constexpr int kMaxSweepTrials = 1000000;
inline constexpr int kMaxVariationCombinations = 10000;

struct SweepOptions {
  std::vector<std::string> strategies;  // only these (by name); empty: the suite's
  std::optional<int> trials;            // overrides the suite's
  std::vector<Variation> vary;
  std::optional<Engine> engine;  // overrides every scene's (--engine); part of each trial's key
  int shard_index = 0;           // --shard K/N runs the trials whose index % N == K
  int shard_count = 1;
};
// "K/N" with 0 <= K < N; throws InputError naming "--shard".
void ParseShard(const std::string& text, SweepOptions* options);

struct PlannedTrial {
  int index = 0;   // canonical position in the whole sweep
  std::string id;  // 16 hex digits of the SHA-256 of `key`
  nlohmann::ordered_json key;
  int task = 0;             // into SweepPlan::tasks (already varied)
  int scene = 0;            // into SweepPlan::scenes (already varied)
  StrategyConfig strategy;  // params already varied
  std::map<std::string, double> vary;
  trial::TrialOptions options;  // seed, trial, noise, grip; log_file left to the runner
};

struct InputFile {
  std::string role;  // suite, task, scene, mesh
  std::filesystem::path file;
  std::string sha256;
};

struct SweepPlan {
  std::vector<Task> tasks;           // one per (task, variation of its object)
  std::vector<Scene> scenes;         // one per (scene, variation of its grippers)
  std::vector<PlannedTrial> trials;  // this shard's, in canonical order
  int total_trials = 0;              // the whole sweep's, at most kMaxSweepTrials
  std::string sweep_id;              // SHA-256 over every trial key of the whole sweep
  std::vector<InputFile> inputs;
};

// Expands the suite over the task index (name → task). Trial records name a scene under
// `data_root` by its path relative to it ("scenes/open_air.json"), any other by its absolute path,
// so that a resumed, sharded or merged sweep writes the same records. Throws InputError for a
// pattern that matches no task, an unknown strategy or variation key, a scene that does not load.
SweepPlan MakePlan(const Suite& suite, const SweepOptions& options,
                   const std::map<std::string, Task>& task_index,
                   const std::filesystem::path& data_root);

}  // namespace ihm::sweep
