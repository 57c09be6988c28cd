#include "sweep/sweep_runner.h"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <mutex>
#include <thread>

#include "core/gzip.h"
#include "core/input_error.h"
#include "core/task_assets.h"
#include "scoring/trial_scorer.h"
#include "sweep/checked_trial.h"
#include "sweep/results_file.h"

namespace ihm::sweep {
namespace {

using Clock = std::chrono::steady_clock;

std::string Duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = std::lround(seconds);
  char text[32];
  if (s >= 3600) {
    std::snprintf(text, sizeof text, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  } else {
    std::snprintf(text, sizeof text, "%ld:%02ld", s / 60, s % 60);
  }
  return text;
}

// Progress: done/total, trials per second, ETA, failures; a bar on a terminal, lines otherwise.
class Progress {
 public:
  Progress(const RunnerOptions& options, int total, int done) : options_(options), total_(total), done_(done) {}

  void TrialDone(bool failed) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++done_;
    ++ran_;
    failed_ += failed;
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    if (options_.progress_bar || done_ == total_ || elapsed - last_line_s_ >= 10.0) {
      Print(elapsed);
      last_line_s_ = elapsed;
    }
  }

  void Finish() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (options_.progress != nullptr && options_.progress_bar) std::fputc('\n', options_.progress);
  }

  int failed() const { return failed_; }

 private:
  void Print(double elapsed) {
    if (options_.progress == nullptr) return;
    const double rate = elapsed > 0 ? ran_ / elapsed : 0.0;
    const double eta = rate > 0 ? (total_ - done_) / rate : NAN;
    char stats[160];
    std::snprintf(stats, sizeof stats, "%d/%d trials  %.2f trials/s  ETA %s  failed %d", done_, total_, rate,
                  Duration(eta).c_str(), failed_);
    if (options_.progress_bar) {
      constexpr int kWidth = 30;
      const int filled = total_ > 0 ? kWidth * done_ / total_ : kWidth;
      std::string bar(static_cast<std::size_t>(filled), '=');
      bar.resize(kWidth, ' ');
      std::fprintf(options_.progress, "\r[%s] %s ", bar.c_str(), stats);
    } else {
      std::fprintf(options_.progress, "sweep: %s\n", stats);
    }
    std::fflush(options_.progress);
  }

  const RunnerOptions& options_;
  const int total_;
  int done_;
  int ran_ = 0;
  int failed_ = 0;
  double last_line_s_ = -1e9;
  Clock::time_point start_ = Clock::now();
  std::mutex mutex_;
};

TrialRecord FailedTrial(const PlannedTrial& p, const Task& task, const Scene& scene, const std::string& why) {
  TrialRecord r;
  r.task = task.name;
  r.scene = scene.file.generic_string();
  r.strategy_name = p.strategy.name;
  r.strategy_params = p.strategy.params;
  r.engine = EngineName(scene.engine);
  r.seed = p.options.seed;
  r.trial = p.options.trial;
  r.outcome = Outcome::kError;
  r.cause = why;
  return r;
}

}  // namespace

SweepSummary RunSweep(const SweepPlan& plan, const std::filesystem::path& out_dir, const RunnerOptions& options) {
  const auto started = Clock::now();
  SweepSummary summary;
  summary.shard_trials = static_cast<int>(plan.trials.size());
  const std::filesystem::path trials_file = out_dir / "trials.jsonl";
  const auto done = ReadCompletedTrials(trials_file, &summary.torn_line);
  std::vector<const PlannedTrial*> pending;
  for (const auto& p : plan.trials) {
    if (done.count(p.id)) {
      ++summary.already_done;
    } else {
      pending.push_back(&p);
    }
  }
  const std::filesystem::path logs_dir = out_dir / (options.keep_logs ? "logs" : "tmp");
  std::filesystem::create_directories(logs_dir);
  ResultsAppender appender(trials_file);
  Progress progress(options, summary.shard_trials, summary.already_done);

  std::atomic<std::size_t> next{0};
  std::atomic<long long> trial_ns{0}, machinery_ns{0};
  const double setup_s = std::chrono::duration<double>(Clock::now() - started).count();
  std::mutex error_mutex;
  std::exception_ptr fatal;
  auto worker = [&] {
    MeshCache meshes;
    scoring::TrialScorer scorer;
    while (true) {
      const std::size_t i = next++;
      if (i >= pending.size()) return;
      const PlannedTrial& p = *pending[i];
      const Task& task = plan.tasks[static_cast<std::size_t>(p.task)];
      const Scene& scene = plan.scenes[static_cast<std::size_t>(p.scene)];
      const auto trial_start = Clock::now();
      strategies::TrialOptions trial_options = p.options;
      const std::filesystem::path log = logs_dir / (p.id + ".jsonl");
      trial_options.log_file = log;
      TrialRecord record;
      try {
        record = RunCheckedTrial(task, scene, p.strategy.name, p.strategy.params, trial_options, meshes, scorer);
      } catch (const std::exception& e) {
        // A trial that cannot run is a result, with its reason; the sweep goes on.
        record = FailedTrial(p, task, scene, e.what());
      }
      const auto trial_end = Clock::now();
      trial_ns += std::chrono::duration_cast<std::chrono::nanoseconds>(trial_end - trial_start).count();
      nlohmann::ordered_json vary = nlohmann::ordered_json::object();
      for (const auto& [key, value] : p.vary) vary[key] = value;
      record.extra["sweep"] = {{"id", p.id}, {"index", p.index}, {"vary", vary}};
      try {
        std::error_code ec;
        if (options.keep_logs && std::filesystem::exists(log, ec)) {
          // Compressed aside and renamed, before the record: a record means its log is whole.
          const std::filesystem::path gz = log.string() + ".gz";
          GzipFile(log, gz.string() + ".tmp");
          std::filesystem::rename(gz.string() + ".tmp", gz);
        }
        std::filesystem::remove(log, ec);
        appender.Append(TrialToJsonLine(record));
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!fatal) fatal = std::current_exception();
        next = pending.size();  // a results file that cannot be written stops every worker
        return;
      }
      const bool failed = record.outcome == Outcome::kError || record.outcome == Outcome::kInfeasible;
      progress.TrialDone(failed);
      machinery_ns += std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - trial_end).count();
    }
  };
  const int jobs = std::max(1, std::min<int>(options.jobs, static_cast<int>(std::max<std::size_t>(1, pending.size()))));
  std::vector<std::thread> threads;
  for (int j = 1; j < jobs; ++j) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
  progress.Finish();
  if (fatal) std::rethrow_exception(fatal);
  std::error_code ec;
  if (!options.keep_logs) std::filesystem::remove_all(logs_dir, ec);

  summary.ran = static_cast<int>(pending.size());
  summary.failed = progress.failed();
  summary.trials_s = static_cast<double>(trial_ns.load()) * 1e-9;
  const auto results_start = Clock::now();
  WriteCanonicalResults(plan, {trials_file}, out_dir / "results.jsonl");
  const auto finished = Clock::now();
  summary.wall_s = std::chrono::duration<double>(finished - started).count();
  summary.machinery_s = static_cast<double>(machinery_ns.load()) * 1e-9 + setup_s +
                        std::chrono::duration<double>(finished - results_start).count();
  return summary;
}

void WriteCanonicalResults(const SweepPlan& plan, const std::vector<std::filesystem::path>& trial_files,
                           const std::filesystem::path& results_file) {
  std::map<std::string, std::string> lines;
  for (const auto& file : trial_files) {
    for (auto& [id, line] : ReadCompletedTrials(file)) lines.emplace(id, std::move(line));
  }
  std::string out;
  int missing = 0;
  for (const auto& p : plan.trials) {
    const auto it = lines.find(p.id);
    if (it == lines.end()) {
      ++missing;
      continue;
    }
    out += it->second + "\n";
  }
  if (missing > 0) {
    throw InputError(results_file.string(), "", std::to_string(missing) + " of the sweep's " +
                                                    std::to_string(plan.trials.size()) + " trials have no record yet");
  }
  const std::filesystem::path temporary = results_file.string() + ".tmp";
  {
    std::ofstream f(temporary, std::ios::binary);
    f << out;
    if (!f) throw InputError(temporary.string(), "", "cannot write");
  }
  std::filesystem::rename(temporary, results_file);
}

}  // namespace ihm::sweep
