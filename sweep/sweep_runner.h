#pragma once
// Runs a sweep plan into a folder: the trials not yet in its trials.jsonl, in worker processes
// that each own their world, mesh cache and scorer; then results.jsonl in canonical order.
#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

#include "core/trial.h"
#include "sweep/sweep_plan.h"

namespace ihm::sweep {

// A trial's worker still running it after this long is killed and the trial recorded as an
// error: a trial of the shipped suites takes seconds, the slowest (dmg's planning) under a minute.
inline constexpr double kDefaultTrialLimit_s = 600.0;

struct RunnerOptions {
  int jobs = 1;
  double trial_limit_s = kDefaultTrialLimit_s;  // wall-clock, per trial
  bool keep_logs = false;                       // logs/<id>.jsonl.gz per trial
  std::FILE* progress = nullptr;                // where progress goes (nullptr: nowhere)
  bool progress_bar = false;  // a redrawn bar (a terminal) rather than plain lines
};

// Trials counted by outcome, printed in Outcome's order without the zeros: "5 success, 1 dropped,
// 2 infeasible". A sweep's progress and summary say what happened, not only how much "failed".
struct OutcomeTally {
  std::array<int, kOutcomeCount> count{};
  void Add(Outcome outcome) { ++count[static_cast<std::size_t>(outcome)]; }
  std::string Text() const;  // "none" when nothing was counted
};

struct SweepSummary {
  int shard_trials = 0;  // this folder's share of the sweep
  int already_done = 0;  // found in trials.jsonl
  int ran = 0;
  OutcomeTally outcomes;  // of the trials run
  int torn_line = 0;      // the line number of a torn last line that was cut off, 0 if none
  double wall_s = 0.0;
  double trials_s = 0.0;  // the trials' own time (simulate, check, score), summed over workers
  double machinery_s =
      0.0;  // the sweep's: reading what is done, records, syncs, logs, results.jsonl
};

// `out_dir` must hold the sweep's manifest.json already. Throws InputError for a malformed
// trials.jsonl; a trial's own failure is recorded as its outcome and the sweep goes on, as does a
// trial past options.trial_limit_s (an error) and one whose worker died (an error, which a later
// RunSweep on the folder runs once more: it may have been killed from outside).
SweepSummary RunSweep(const SweepPlan& plan, const std::filesystem::path& out_dir,
                      const RunnerOptions& options);

// Writes results.jsonl: the records of `plan` (every trial of the whole sweep, or of a shard) in
// canonical order, taken from the given trials.jsonl files. Throws InputError listing how many are
// missing when some are.
void WriteCanonicalResults(const SweepPlan& plan,
                           const std::vector<std::filesystem::path>& trial_files,
                           const std::filesystem::path& results_file);

}  // namespace ihm::sweep
