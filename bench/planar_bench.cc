// The planar mode's speed: one full planar trial (setup, 5 s holds, the strategy, the log, the
// rule check, the metrics) in Box2D and the same task in Bullet, side by side in one run; the same
// Box2D trial judged as a sweep runs it against its world stepped bare (the protocol and the
// strategy, nothing recorded); and the shipped planar suite (scenes/suites/planar.json, 1,053
// trials) swept on two workers.
//   build/release/bin/planar_bench
#include <chrono>
#include <filesystem>
#include <map>

#include <benchmark/benchmark.h>

#include "core/scene.h"
#include "core/task.h"
#include "scoring/trial_scorer.h"
#include "strategies/strategy.h"
#include "sweep/suite.h"
#include "sweep/sweep_plan.h"
#include "sweep/sweep_runner.h"
#include "trial/judged_trial.h"
#include "trial/protocol.h"

namespace {

namespace fs = std::filesystem;
using namespace ihm;

const fs::path kRoot = IHM_SOURCE_ROOT;

struct Case {
  const char* task;  // under scenes/tasks/planar
  const char* strategy;
  const char* scene;  // under scenes/ (Bullet) and scenes/planar/ (Box2D)
};
const Case kCases[] = {
    {"009_gelatin_box/pivot-30", "pivot", "open_air.json"},
    {"033_spatula/slide-0.03", "push", "table_edge.json"},
    {"011_banana/slide-0.02", "bimanual", "two_hands_franka.json"},
};

double TrialSeconds(const Task& task, const Scene& scene, const Case& c, MeshCache& meshes,
                    const sim::WorldMaker& worlds, scoring::TrialScorer& scorer) {
  trial::TrialOptions options;
  options.log_file = fs::temp_directory_path() / "ihm_planar_bench.jsonl";
  const auto start = std::chrono::steady_clock::now();
  const TrialRecord record = trial::RunJudgedTrial(
      task, scene, c.strategy, nlohmann::ordered_json::object(), options, meshes, worlds, scorer);
  benchmark::DoNotOptimize(record);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void BM_PlanarTrialBox2dAgainstBullet(benchmark::State& state) {
  const Case& c = kCases[state.range(0)];
  const Task task =
      ReadTask(kRoot / "scenes" / "tasks" / "planar" / (std::string(c.task) + ".json"));
  const Scene box2d = ReadScene(kRoot / "scenes" / "planar" / c.scene);
  const Scene bullet = ReadScene(kRoot / "scenes" / c.scene);
  MeshCache meshes;
  const sim::WorldMaker worlds;
  scoring::TrialScorer scorer;
  // Meshes, hulls, the scorer's precompute and Bullet's object shapes, once.
  TrialSeconds(task, box2d, c, meshes, worlds, scorer);
  TrialSeconds(task, bullet, c, meshes, worlds, scorer);
  double box2d_s = 0, bullet_s = 0;
  for (auto _ : state) {
    box2d_s += TrialSeconds(task, box2d, c, meshes, worlds, scorer);
    bullet_s += TrialSeconds(task, bullet, c, meshes, worlds, scorer);
  }
  const double n = static_cast<double>(state.iterations());
  state.SetLabel(std::string(c.task) + " " + c.strategy);
  state.counters["box2d_ms"] = 1e3 * box2d_s / n;
  state.counters["bullet_ms"] = 1e3 * bullet_s / n;
  state.counters["speedup"] = bullet_s / box2d_s;
}
BENCHMARK(BM_PlanarTrialBox2dAgainstBullet)
    ->DenseRange(0, 2)
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(3);

// The judged trial as a sweep runs it (its log kept in memory for the rules, then the metrics)
// against the protocol alone, nothing logged, checked or scored: what the pipeline adds to Box2D
// stepping the trial. Target: judged / bare ≤ 1.5.
void BM_PlanarTrialJudgedAgainstBare(benchmark::State& state) {
  const Case& c = kCases[state.range(0)];
  const Task task =
      ReadTask(kRoot / "scenes" / "tasks" / "planar" / (std::string(c.task) + ".json"));
  const Scene box2d = ReadScene(kRoot / "scenes" / "planar" / c.scene);
  MeshCache meshes;
  const sim::WorldMaker worlds;
  scoring::TrialScorer scorer;
  const trial::TrialOptions options;  // no log file, as a sweep without --logs
  const auto judged = [&] {
    const auto start = std::chrono::steady_clock::now();
    const TrialRecord record =
        trial::RunJudgedTrial(task, box2d, c.strategy, {}, options, meshes, worlds, scorer);
    benchmark::DoNotOptimize(record);
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  const auto bare = [&] {
    const auto start = std::chrono::steady_clock::now();
    auto strategy = strategies::MakeStrategy(c.strategy, {}, "bench");
    const trial::ProtocolRun run = trial::RunProtocol(
        task, box2d, *strategy, {},
        [&](const sim::WorldSpec& spec) { return worlds.Make(box2d.engine, spec); }, options,
        meshes, nullptr);
    benchmark::DoNotOptimize(run);
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  judged();  // meshes, hulls and the scorer's precompute, once
  double judged_s = 0, bare_s = 0;
  for (auto _ : state) {
    judged_s += judged();
    bare_s += bare();
  }
  const double n = static_cast<double>(state.iterations());
  state.SetLabel(std::string(c.task) + " " + c.strategy);
  state.counters["judged_ms"] = 1e3 * judged_s / n;
  state.counters["bare_ms"] = 1e3 * bare_s / n;
  state.counters["judged_over_bare"] = judged_s / bare_s;
}
BENCHMARK(BM_PlanarTrialJudgedAgainstBare)
    ->DenseRange(0, 2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(5);

void BM_PlanarSuite(benchmark::State& state) {
  std::map<std::string, Task> index;
  for (const auto& entry :
       fs::recursive_directory_iterator(kRoot / "scenes" / "tasks" / "planar")) {
    if (entry.path().extension() != ".json") continue;
    Task task = ReadTask(entry.path());
    index.emplace(task.name, task);
  }
  const sweep::Suite suite = sweep::ReadSuite(kRoot / "scenes" / "suites" / "planar.json");
  const sweep::SweepPlan plan = sweep::MakePlan(suite, sweep::SweepOptions{}, index, kRoot);
  const fs::path out = fs::temp_directory_path() / "ihm_planar_suite_bench";
  sweep::RunnerOptions options;
  options.jobs = static_cast<int>(state.range(0));
  double trials = 0;
  for (auto _ : state) {
    state.PauseTiming();
    fs::remove_all(out);
    fs::create_directories(out);
    state.ResumeTiming();
    trials += sweep::RunSweep(plan, out, options).ran;
  }
  state.counters["trials"] = trials / static_cast<double>(state.iterations());
  state.counters["trials_per_s"] = benchmark::Counter(trials, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PlanarSuite)->Arg(2)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
