// Sweep throughput: trials per second with 1 and 2 worker threads on the smoke suite's pattern
// (hold and pivot on two YuMi tasks, 4 trials each: 16 trials of 10–15 s simulated), and the
// sweep machinery's own work per trial (reading what is done, records and their fsync,
// results.jsonl) as a share of a trial's time, with and without kept gzip logs.
//   build/release/bin/sweep_bench
#include <filesystem>
#include <map>

#include <benchmark/benchmark.h>

#include "core/task.h"
#include "sweep/suite.h"
#include "sweep/sweep_plan.h"
#include "sweep/sweep_runner.h"

namespace {

namespace fs = std::filesystem;
using namespace ihm;

const fs::path kRoot = IHM_SOURCE_ROOT;

sweep::SweepPlan Plan() {
  std::map<std::string, Task> index;
  for (const char* name : {"009_gelatin_box-pivot-30", "011_banana-pivot-30"}) {
    Task task = ReadTask(kRoot / "scenes" / "tasks" / "primitives" / (std::string(name) + ".json"));
    index.emplace(task.name, task);
  }
  sweep::Suite suite = sweep::ReadSuite(kRoot / "scenes" / "suites" / "smoke.json");
  sweep::SweepOptions options;
  options.trials = 4;
  return sweep::MakePlan(suite, options, index, kRoot);
}

void Run(benchmark::State& state, bool keep_logs) {
  const sweep::SweepPlan plan = Plan();
  const fs::path out = fs::temp_directory_path() / "ihm_sweep_bench";
  sweep::RunnerOptions options;
  options.jobs = static_cast<int>(state.range(0));
  options.keep_logs = keep_logs;
  double trials = 0, trials_s = 0, machinery_s = 0;
  for (auto _ : state) {
    state.PauseTiming();
    fs::remove_all(out);
    fs::create_directories(out);
    state.ResumeTiming();
    const sweep::SweepSummary s = sweep::RunSweep(plan, out, options);
    trials += s.ran;
    trials_s += s.trials_s;
    machinery_s += s.machinery_s;
  }
  state.counters["trials_per_s"] = benchmark::Counter(trials, benchmark::Counter::kIsRate);
  state.counters["machinery_pct"] = 100.0 * machinery_s / trials_s;
  state.counters["ms_per_trial"] = 1e3 * machinery_s / trials;
}

void BM_Sweep(benchmark::State& state) { Run(state, false); }
BENCHMARK(BM_Sweep)->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

void BM_SweepKeepingLogs(benchmark::State& state) { Run(state, true); }
BENCHMARK(BM_SweepKeepingLogs)->Arg(2)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
