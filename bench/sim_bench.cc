// Simulation speed: steps per second of a held object, and the real-time factor of a complete
// trial (0.3 s setup, 5 s hold, 5 s of scripted motion, 5 s hold, logged at 100 Hz) for each
// object of the paper's tasks in the table-edge scene, on one core; the trial's second argument
// is the scene's sleep_at_rest_s (0: every step integrated, 0.5: the shipped scenes'). As in a
// sweep worker, the trials share the object's collision shapes, built in an untimed first trial.
//   build/release/bin/sim_bench
//   build/release/bin/sim_bench --benchmark_filter=FullTrial
#include <chrono>
#include <filesystem>
#include <string>

#include <benchmark/benchmark.h>

#include "core/input_error.h"
#include "core/scene.h"
#include "core/task.h"
#include "planning/antipodal_grasps.h"
#include "sim/bullet/bullet_world.h"
#include "strategies/hold_strategy.h"
#include "strategies/scripted_strategy.h"
#include "trial/protocol.h"

namespace {

namespace fs = std::filesystem;
using namespace ihm;

const fs::path kRoot = IHM_SOURCE_ROOT;
// One task per object of the paper: its first Level I grasp, or its Level III task.
const char* kTasks[] = {"level1-007_tuna_fish_can-i1-d1",  "level1-009_gelatin_box-i1-d1",
                        "level1-011_banana-i1-d1",         "level1-013_apple-i1-d1",
                        "level1-017_orange-i1-d1",         "level1-030_fork-i1-d1",
                        "level1-033_spatula-i1-d1",        "level1-043_phillips_screwdriver-i1-d1",
                        "level1-072-a_toy_airplane-i1-d1", "level1-073-a_lego_duplo-i1-d1",
                        "level3-003_cracker_box-task1",    "level3-010_potted_meat_can-task4"};

// Five seconds of motion: up 5 cm while turning 30° about the vertical, and back.
const nlohmann::ordered_json kMotion = nlohmann::ordered_json::parse(R"({"keyframes": [
  {"t_s": 2.5, "translate_m": [0, 0, 0.05], "rotate_deg": [0, 0, 30]},
  {"t_s": 5.0, "translate_m": [0, 0, 0], "rotate_deg": [0, 0, 0]}]})");

// The table-edge scene with the smallest shipped gripper that has an antipodal grasp of the
// object; the task's initial grasp becomes the best one the sampler finds (the paper's Level I
// poses are palm poses of a multi-fingered hand).
struct Setup {
  Task task;
  Scene scene;
};

Setup SetupFor(const char* task_name, MeshCache& meshes) {
  Setup s{ReadTask(kRoot / "scenes" / "tasks" / "paper" / (std::string(task_name) + ".json")),
          ReadScene(kRoot / "scenes" / "table_edge.json")};
  const TriangleMesh mesh_O =
      Transformed(*meshes.Get(s.task.mesh_path()), s.task.object.X_MO.inverse());
  const auto found = planning::GraspsForSmallestGripper(mesh_O, VolumeCentroid(mesh_O),
                                                        fixtures::GripperPresetNames());
  s.scene.grippers[0].preset = found.gripper.preset;
  if (!found.grasps.empty()) s.task.initial.X_OH = found.grasps.front().X_OH;
  return s;
}

void BM_FullTrial(benchmark::State& state) {
  MeshCache meshes;
  Setup s = SetupFor(kTasks[state.range(0)], meshes);
  s.scene.physics.sleep_at_rest_s = static_cast<double>(state.range(1)) / 10;
  trial::TrialOptions options;
  options.log_file = fs::temp_directory_path() / "ihmbench_sim_bench.log.jsonl";
  // As in a sweep worker: the object's shapes are built in its first trial, untimed here.
  const auto make_world = sim::BulletWorldMaker();
  const auto run = [&](strategies::Strategy& strategy) {
    return trial::RunProtocol(s.task, s.scene, strategy, kMotion, make_world, options, meshes);
  };
  try {
    run(*strategies::ScriptedStrategy::FromParams(kMotion, "bench"));
  } catch (const InputError& e) {
    state.SkipWithError(
        e.what());  // e.g. collision hulls wider than the stroke; the loop does not run
  }
  double simulated_s = 0.0, wall_s = 0.0;
  for (auto _ : state) {
    auto strategy = strategies::ScriptedStrategy::FromParams(kMotion, "bench");
    const auto start = std::chrono::steady_clock::now();
    const trial::ProtocolRun trial_run = run(*strategy);
    wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (trial_run.stop) {
      state.SkipWithError(("not a complete trial: " + trial_run.stop->why).c_str());
      break;
    }
    const TrialRecord& record = trial_run.record;
    simulated_s += options.settle_s + options.initial_hold_s + record.times.exec_s.value_or(0.0) +
                   options.final_hold_s;
  }
  state.counters["real_time_factor"] = simulated_s / wall_s;
  state.SetLabel(s.task.object.id + " / " + s.scene.grippers[0].preset);
  fs::remove(*options.log_file);
}
BENCHMARK(BM_FullTrial)
    ->ArgsProduct({benchmark::CreateDenseRange(0, std::size(kTasks) - 1, 1), {0, 5}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2);

// Raw stepping of a held object (no logging, no sleeping): simulated steps per wall-clock second.
void BM_HoldSteps(benchmark::State& state) {
  MeshCache meshes;
  Setup s = SetupFor(kTasks[state.range(0)], meshes);
  s.scene.physics.sleep_at_rest_s = 0.0;
  trial::TrialOptions options;
  options.initial_hold_s = 1.0;
  options.final_hold_s = 0.0;
  strategies::HoldStrategy strategy;
  const auto make_world = sim::BulletWorldMaker();
  long long steps = 0;
  for (auto _ : state) {
    try {
      trial::RunProtocol(s.task, s.scene, strategy, {}, make_world, options, meshes);
    } catch (const InputError& e) {
      state.SkipWithError(e.what());
      break;
    }
    steps +=
        static_cast<long long>((options.settle_s + options.initial_hold_s) / s.scene.physics.dt_s);
  }
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
  state.SetLabel(s.task.object.id);
}
BENCHMARK(BM_HoldSteps)->Arg(1)->Arg(10)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
