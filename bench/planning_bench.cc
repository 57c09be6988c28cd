// The Level III planner on the paper's four tasks (its Table III): the offline graph build
// (mesh loaded and transformed beforehand, as the cache key needs it anyway), reading a cached
// graph, and the in-hand search.
//   build/release/bin/planning_bench
#include <filesystem>

#include <benchmark/benchmark.h>

#include "bench/paper_tasks.h"
#include "core/mesh_io.h"
#include "core/task.h"
#include "planning/dmg_task.h"
#include "planning/manipulation_graph.h"

namespace {

namespace fs = std::filesystem;
using namespace ihm;
using namespace ihm::planning;

TriangleMesh MeshO(const Task& task) {
  return Transformed(LoadMesh(task.mesh_path()), task.object.X_MO.inverse());
}

void BM_GraphBuild(benchmark::State& state) {
  const Task task = bench::Level3Task(static_cast<int>(state.range(0)));
  const GraphOptions options;
  const ChosenGripper gripper = ChooseGripper(task, "auto", options, "bench");
  const TriangleMesh mesh = MeshO(task);
  int areas = 0, nodes = 0;
  for (auto _ : state) {
    const ManipulationGraph graph = ManipulationGraph::Build(mesh, gripper.gripper, options);
    areas = static_cast<int>(graph.areas().size());
    nodes = graph.node_count();
    benchmark::DoNotOptimize(areas);
  }
  state.SetLabel(task.name + " " + gripper.gripper.preset);
  state.counters["areas"] = areas;
  state.counters["nodes"] = nodes;
}
BENCHMARK(BM_GraphBuild)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

// What a run with a warm cache pays: the mesh loaded, its hash checked, the graph read back.
void BM_GraphFromCache(benchmark::State& state) {
  const Task task = bench::Level3Task(static_cast<int>(state.range(0)));
  const GraphOptions options;
  const ChosenGripper gripper = ChooseGripper(task, "auto", options, "bench");
  const fs::path cache = fs::temp_directory_path() / "ihmbench-planning-bench";
  GraphForTask(task, gripper.gripper, options, cache);  // warm it
  for (auto _ : state) {
    const CachedGraph cached = GraphForTask(task, gripper.gripper, options, cache);
    if (!cached.from_cache) state.SkipWithError("the cache was not used");
  }
  state.SetLabel(task.name);
}
BENCHMARK(BM_GraphFromCache)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

void BM_Plan(benchmark::State& state) {
  const Task task = bench::Level3Task(static_cast<int>(state.range(0)));
  const GraphOptions options;
  const ManipulationGraph graph = ManipulationGraph::Build(
      MeshO(task), ChooseGripper(task, "auto", options, "bench").gripper, options);
  std::size_t moves = 0;
  for (auto _ : state) {
    const InHandPlan plan = graph.Plan(task.initial, task.desired);
    if (!plan.found) state.SkipWithError(plan.reason.c_str());
    moves = plan.steps.size();
    benchmark::DoNotOptimize(moves);
  }
  state.SetLabel(task.name);
  state.counters["moves"] = static_cast<double>(moves);
}
BENCHMARK(BM_Plan)->DenseRange(0, 3)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
