// ihmbench sweep / merge: the suite expanded into trials and run into a folder (sweep/), shards
// combined. Thin: option checks, the task index, the manifest, printing.
#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "apps/commands.h"
#include "apps/paths.h"
#include "apps/task_index.h"
#include "core/input_error.h"
#include "sweep/manifest.h"
#include "sweep/suite.h"
#include "sweep/sweep_plan.h"
#include "sweep/sweep_runner.h"

namespace ihm::apps {
namespace {

namespace fs = std::filesystem;

std::map<std::string, Task> TaskIndexOf(const sweep::Suite& suite) {
  std::vector<std::string> paths;
  for (const auto& p : suite.task_paths) paths.push_back(p.string());
  if (paths.empty()) paths.push_back((DataRoot() / "scenes" / "tasks").string());
  return LoadTaskIndex(paths);
}

sweep::SweepPlan PlanOf(const sweep::Manifest& manifest, const sweep::SweepOptions& options,
                        const std::string& where) {
  const sweep::Suite suite = sweep::ReadSuite(manifest.suite_file);
  sweep::SweepPlan plan = sweep::MakePlan(suite, options, TaskIndexOf(suite), DataRoot());
  sweep::CheckSameInputs(manifest, plan, where);
  return plan;
}

// A new sweep (or merge) writes only into a folder of its own: new, or empty. A folder holding a
// sweep is continued with --resume; one holding anything else (a user's trials.jsonl, say) is
// not touched, since a sweep cuts a torn last line of its trials.jsonl.
void RequireEmptyFolder(const fs::path& out) {
  std::error_code ec;
  if (fs::exists(out / "manifest.json", ec)) {
    throw InputError(out.string(), "",
                     "already holds a sweep: continue it with --resume " + out.string() +
                         ", or write to another folder");
  }
  if (fs::exists(out, ec) && !fs::is_directory(out, ec))
    throw InputError("--out", "", out.string() + " is a file, not a folder");
  if (fs::is_directory(out, ec) && !fs::is_empty(out, ec)) {
    throw InputError(out.string(), "",
                     "holds files that are not a sweep's (" +
                         fs::directory_iterator(out)->path().filename().string() +
                         ", ...): name a new or empty folder");
  }
}

int Run(const sweep::SweepPlan& plan, const fs::path& out, sweep::RunnerOptions runner) {
  runner.progress = stderr;
  runner.progress_bar = ::isatty(STDERR_FILENO) != 0;
  const sweep::SweepSummary s = sweep::RunSweep(plan, out, runner);
  if (s.torn_line > 0) {
    std::printf(
        "%s:%d: the last line was torn (a sweep killed while writing it); cut off and that trial "
        "run again\n",
        (out / "trials.jsonl").string().c_str(), s.torn_line);
  }
  std::printf(
      "sweep: %d trials (%d already done, %d run: %s) in %.1f s with %d jobs, %.2f trials/s\n",
      s.shard_trials, s.already_done, s.ran, s.outcomes.Text().c_str(), s.wall_s, runner.jobs,
      s.ran / std::max(1e-9, s.wall_s));
  if (s.ran > 0) {
    std::printf(
        "sweep: a trial took %.3f s on average; the sweep's own work %.2f ms per trial (%.3f %% of "
        "a trial)\n",
        s.trials_s / s.ran, 1e3 * s.machinery_s / s.ran,
        100.0 * s.machinery_s / std::max(1e-9, s.trials_s));
  }
  std::printf("wrote %s (in canonical order; trials.jsonl holds them as they finished)\n",
              (out / "results.jsonl").string().c_str());
  return 0;
}

}  // namespace

int RunSweepCommand(const SweepCommandOptions& options) {
  if (options.jobs < 1 || options.jobs > 256)
    throw InputError("--jobs", "", "expected 1 to 256, got " + std::to_string(options.jobs));
  if (!options.resume_dir.empty()) {
    // A resumed sweep is the sweep its manifest describes: flags that would change it are refused.
    const std::vector<std::pair<const char*, bool>> fixed = {
        {"a suite file", !options.suite_file.empty()},
        {"--out", !options.out_dir.empty()},
        {"--strategies", !options.strategies.empty()},
        {"--trials", options.trials.has_value()},
        {"--vary", !options.vary.empty()},
        {"--shard", !options.shard.empty()},
        {"--logs", options.logs},
        {"--engine", !options.engine.empty()},
        {"--trial-limit-s", options.trial_limit_s.has_value()}};
    for (const auto& [flag, given] : fixed) {
      if (given)
        throw InputError(
            "--resume", "",
            std::string(flag) + " is not taken with --resume: the sweep's manifest.json fixes it");
    }
    const fs::path out = options.resume_dir;
    const fs::path manifest_file = out / "manifest.json";
    std::error_code ec;
    if (!fs::is_regular_file(manifest_file, ec))
      throw InputError(out.string(), "", "holds no sweep (no manifest.json)");
    const sweep::Manifest manifest = sweep::ReadManifest(manifest_file);
    const sweep::SweepPlan plan =
        PlanOf(manifest, sweep::OptionsOf(manifest), manifest_file.string());
    sweep::RunnerOptions runner;
    runner.jobs = options.jobs;
    runner.keep_logs = manifest.keep_logs;
    runner.trial_limit_s = manifest.trial_limit_s;
    return Run(plan, out, runner);
  }
  if (options.suite_file.empty())
    throw InputError("sweep", "", "name a suite file, or --resume DIR");
  if (options.out_dir.empty()) throw InputError("--out", "", "name the folder the sweep writes");
  sweep::SweepOptions sweep_options;
  sweep_options.strategies = options.strategies;
  if (options.trials) {
    if (*options.trials < 1) throw InputError("--trials", "", "must be >= 1");
    sweep_options.trials = options.trials;
  }
  for (const auto& v : options.vary) sweep_options.vary.push_back(sweep::ParseVariation(v));
  if (!options.shard.empty()) sweep::ParseShard(options.shard, &sweep_options);
  if (!options.engine.empty())
    sweep_options.engine = ParseEngineName(options.engine, "--engine", "");

  const fs::path out = options.out_dir;
  RequireEmptyFolder(out);
  const sweep::Suite suite = sweep::ReadSuite(options.suite_file);
  const sweep::SweepPlan plan =
      sweep::MakePlan(suite, sweep_options, TaskIndexOf(suite), DataRoot());
  MakeOutputFolder(out, "--out");
  sweep::RunnerOptions runner;
  runner.jobs = options.jobs;
  runner.keep_logs = options.logs;
  runner.trial_limit_s = options.trial_limit_s.value_or(sweep::kDefaultTrialLimit_s);
  sweep::WriteManifest(
      sweep::MakeManifest(plan, options.suite_file, sweep_options, options.vary, runner),
      out / "manifest.json");
  std::printf("sweep %s: %d trials", plan.sweep_id.substr(0, 12).c_str(),
              static_cast<int>(plan.trials.size()));
  if (sweep_options.shard_count > 1) {
    std::printf(" (shard %d/%d of %d)", sweep_options.shard_index, sweep_options.shard_count,
                plan.total_trials);
  }
  std::printf(" into %s\n", out.string().c_str());
  std::fflush(stdout);
  return Run(plan, out, runner);
}

int RunMerge(const MergeCommandOptions& options) {
  if (options.shard_dirs.empty()) throw InputError("merge", "", "name the shards' folders");
  std::vector<sweep::Manifest> manifests;
  std::vector<fs::path> trial_files;
  std::vector<int> seen;
  for (const auto& dir : options.shard_dirs) {
    const fs::path file = fs::path(dir) / "manifest.json";
    std::error_code ec;
    if (!fs::is_regular_file(file, ec))
      throw InputError(dir, "", "holds no sweep (no manifest.json)");
    manifests.push_back(sweep::ReadManifest(file));
    const sweep::Manifest& m = manifests.back();
    if (m.sweep_id != manifests.front().sweep_id) {
      throw InputError(file.string(), "sweep_id",
                       "belongs to another sweep than " + options.shard_dirs.front());
    }
    if (m.shard_count != manifests.front().shard_count) {
      throw InputError(file.string(), "shard",
                       "is one of " + std::to_string(m.shard_count) + " shards, " +
                           options.shard_dirs.front() + " one of " +
                           std::to_string(manifests.front().shard_count));
    }
    for (int k : seen) {
      if (k == m.shard_index)
        throw InputError(file.string(), "shard", "shard " + std::to_string(k) + " is given twice");
    }
    seen.push_back(m.shard_index);
    trial_files.push_back(fs::path(dir) / "trials.jsonl");
  }
  const int n = manifests.front().shard_count;
  if (static_cast<int>(seen.size()) != n) {
    std::string missing;
    for (int k = 0; k < n; ++k) {
      if (std::find(seen.begin(), seen.end(), k) == seen.end())
        missing += (missing.empty() ? "" : ", ") + std::to_string(k);
    }
    throw InputError("merge", "", "missing shard(s) " + missing + " of the " + std::to_string(n));
  }
  // The whole sweep's plan, from the first shard's manifest without its shard.
  sweep::SweepOptions whole = sweep::OptionsOf(manifests.front());
  whole.shard_index = 0;
  whole.shard_count = 1;
  const sweep::SweepPlan plan =
      PlanOf(manifests.front(), whole, options.shard_dirs.front() + "/manifest.json");
  const fs::path out = options.out_dir;
  RequireEmptyFolder(out);
  MakeOutputFolder(out, "--out");
  sweep::WriteCanonicalResults(plan, trial_files, out / "results.jsonl");
  fs::copy_file(out / "results.jsonl", out / "trials.jsonl", fs::copy_options::overwrite_existing);
  sweep::Manifest merged = manifests.front();
  merged.shard_index = 0;
  merged.shard_count = 1;
  merged.shard_trials = plan.total_trials;
  sweep::WriteManifest(merged, out / "manifest.json");
  int logs = 0;
  for (const auto& dir : options.shard_dirs) {
    std::error_code ec;
    if (!fs::is_directory(fs::path(dir) / "logs", ec)) continue;
    fs::create_directories(out / "logs");
    for (const auto& entry : fs::directory_iterator(fs::path(dir) / "logs")) {
      if (entry.path().extension() != ".gz") continue;
      fs::copy_file(entry.path(), out / "logs" / entry.path().filename(),
                    fs::copy_options::overwrite_existing);
      ++logs;
    }
  }
  std::printf("merged %d shards of sweep %s: %d trials into %s", n,
              plan.sweep_id.substr(0, 12).c_str(), plan.total_trials,
              (out / "results.jsonl").string().c_str());
  if (logs > 0) std::printf(" and %d logs into %s", logs, (out / "logs").string().c_str());
  std::printf("\n");
  return 0;
}

}  // namespace ihm::apps
