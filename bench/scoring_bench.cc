// Scoring speed and geodesic accuracy on the shipped google_16k meshes.
//   build/release/bin/scoring_bench                         # everything (the accuracy runs take ~2
//   min) build/release/bin/scoring_bench --benchmark_filter=Trial # per-trial scoring only
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>

#include <benchmark/benchmark.h>

#include "bench/paper_tasks.h"
#include "core/mesh_io.h"
#include "core/task.h"
#include "core/trial.h"
#include "scoring/trial_scorer.h"

namespace {

namespace fs = std::filesystem;
using namespace ihm;
using namespace ihm::scoring;

const fs::path kRoot = IHM_SOURCE_ROOT;
const char* kObjects[] = {"003_cracker_box",    "007_tuna_fish_can",
                          "009_gelatin_box",    "010_potted_meat_can",
                          "011_banana",         "013_apple",
                          "017_orange",         "030_fork",
                          "033_spatula",        "043_phillips_screwdriver",
                          "072-a_toy_airplane", "073-a_lego_duplo"};

// A reached grasp 1.5 cm from the desired one: the fingertip contacts moved along the object.
TrialRecord ShiftedTrial(const Task& task, ObjectModel& object) {
  TrialRecord r;
  r.task = task.name;
  TrialReached reached;
  reached.X_OH = task.desired.X_OH;
  for (const auto& c : task.desired.contacts_O) {
    // Step 1.5 cm along the surface tangent nearest to the hand's x axis, then snap to the mesh.
    const Eigen::Vector3d step = task.desired.X_OH->rotation() * Eigen::Vector3d(0.015, 0, 0);
    const Eigen::Vector3d p = object.mesh().vertices[object.NearestVertex(c + step)];
    LinkContact link;
    link.link = "finger";
    link.points_O = {p, p + Eigen::Vector3d(0.001, 0, 0), p + Eigen::Vector3d(0, 0.001, 0)};
    reached.contacts.push_back(link);
  }
  r.reached = reached;
  return r;
}

void BM_ObjectPrecompute(benchmark::State& state) {
  const TriangleMesh mesh =
      LoadMesh(kRoot / "data" / "ycb" / kObjects[state.range(0)] / "textured.obj");
  for (auto _ : state) {
    ObjectModel model(mesh, Pose());
    benchmark::DoNotOptimize(model.g_min_m());
  }
  state.SetLabel(kObjects[state.range(0)]);
}
BENCHMARK(BM_ObjectPrecompute)->DenseRange(0, 11)->Unit(benchmark::kMillisecond);

// Per task: the desired region's vertices (geodesic discs) and its distance fields.
void BM_RegionPrecompute(benchmark::State& state) {
  const Task task = bench::Level3Task(static_cast<int>(state.range(0)));
  TrialScorer scorer;
  ObjectModel& object = scorer.Object(task);
  MeshCache meshes;
  for (auto _ : state) {
    const PreparedRegion region =
        PrepareRegion(object, RegionVertices(object, task, task.desired, meshes));
    benchmark::DoNotOptimize(region.vertices.size());
  }
  state.SetLabel(task.name);
}
BENCHMARK(BM_RegionPrecompute)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

// A whole Level III trial (setup, Eq. 1–3, G_euc, G_geo, G_min) after precompute.
void BM_ScoreLevel3Trial(benchmark::State& state) {
  const Task task = bench::Level3Task(static_cast<int>(state.range(0)));
  const GeodesicMethod method =
      state.range(1) == 0 ? GeodesicMethod::kHeat : GeodesicMethod::kExact;
  TrialScorer scorer({method});
  const TrialRecord trial = ShiftedTrial(task, scorer.Object(task));
  TrialRecord warm = trial;
  scorer.Score(task, &warm, kRoot);  // builds the object and region once
  for (auto _ : state) {
    TrialRecord r = trial;
    scorer.Score(task, &r, kRoot);
    benchmark::DoNotOptimize(r.metrics);
  }
  state.counters["G_geo_cm"] = *warm.metrics->g_geo_m * 100;
  state.SetLabel(task.name + (method == GeodesicMethod::kHeat ? " heat" : " exact"));
}
BENCHMARK(BM_ScoreLevel3Trial)->ArgsProduct({{0, 1, 2, 3}, {0, 1}})->Unit(benchmark::kMillisecond);

void BM_ScoreLevel1Trial(benchmark::State& state) {
  const Task task = ReadTask(kRoot / "scenes" / "tasks" / "paper" / "level1-013_apple-i1-d1.json");
  TrialScorer scorer;
  TrialRecord trial;
  trial.task = task.name;
  trial.setup.X_OH = task.initial.X_OH;
  trial.reached = TrialReached{task.desired.X_OH, {}};
  TrialRecord warm = trial;
  scorer.Score(task, &warm, kRoot);
  for (auto _ : state) {
    TrialRecord r = trial;
    scorer.Score(task, &r, kRoot);
    benchmark::DoNotOptimize(r.metrics);
  }
}
BENCHMARK(BM_ScoreLevel1Trial)->Unit(benchmark::kMicrosecond);

// G_geo of the default (heat, refined) against exact CGAL shortest paths: 8 random desired discs
// (1 cm) and reached patches (3 mm) within 3 cm of them, per object. Counters: the largest error
// in percent and in mm, and how many cases broke the bound of 1 % or 0.2 mm.
void BM_GeodesicAccuracy(benchmark::State& state) {
  const TriangleMesh mesh =
      LoadMesh(kRoot / "data" / "ycb" / kObjects[state.range(0)] / "textured.obj");
  ObjectModel model(mesh, Pose());
  double worst_pct = 0, worst_mm = 0, worst_heat_pct = 0;
  int broken = 0, cases = 0;
  for (auto _ : state) {
    std::mt19937 rng(static_cast<unsigned>(state.range(0)) + 1);
    std::uniform_int_distribution<int> pick(0, static_cast<int>(mesh.vertices.size()) - 1);
    for (int k = 0; k < 8; ++k) {
      const int c = pick(rng);
      const SourceField field = model.PrepareSources(model.GeodesicDisc(mesh.vertices[c], 0.01));
      std::vector<int> near;
      for (int i = 0; i < static_cast<int>(mesh.vertices.size()); ++i) {
        if ((mesh.vertices[i] - mesh.vertices[c]).norm() < 0.03) near.push_back(i);
      }
      const int r = near[pick(rng) % near.size()];
      std::vector<int> reached;
      for (int i = 0; i < static_cast<int>(mesh.vertices.size()); ++i) {
        if ((mesh.vertices[i] - mesh.vertices[r]).norm() < 0.003) reached.push_back(i);
      }
      const auto exact = model.MaxMinGeodesic(field, reached, GeodesicMethod::kExact);
      const auto fast = model.MaxMinGeodesic(field, reached, GeodesicMethod::kHeat);
      const auto heat = model.MaxMinGeodesic(field, reached, GeodesicMethod::kHeatUnrefined);
      if (!exact.value_m || !fast.value_m || *exact.value_m <= 0) continue;
      ++cases;
      const double err = std::abs(*fast.value_m - *exact.value_m);
      worst_pct = std::max(worst_pct, 100 * err / *exact.value_m);
      worst_mm = std::max(worst_mm, 1000 * err);
      worst_heat_pct =
          std::max(worst_heat_pct, 100 * std::abs(*heat.value_m - *exact.value_m) / *exact.value_m);
      broken += err > std::max(0.01 * *exact.value_m, 0.0002);
    }
  }
  state.counters["cases"] = cases;
  state.counters["max_err_pct"] = worst_pct;
  state.counters["max_err_mm"] = worst_mm;
  state.counters["outside_bound"] = broken;
  state.counters["heat_alone_max_err_pct"] = worst_heat_pct;
  state.SetLabel(kObjects[state.range(0)]);
}
BENCHMARK(BM_GeodesicAccuracy)->DenseRange(0, 11)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
