#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <numeric>
#include <thread>

#include "apps/commands.h"
#include "apps/paths.h"
#include "core/input_error.h"
#include "core/mesh_query.h"
#include "core/recording.h"
#include "core/task.h"
#include "core/task_assets.h"
#include "core/trial.h"
#include "scoring/object_model.h"

namespace ihm::apps {
namespace {

struct Span {
  double min = 0, max = 0, mean = 0;
};

Span SpanOf(const std::vector<double>& values) {
  if (values.empty()) return {};
  const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
  return {*lo, *hi, std::accumulate(values.begin(), values.end(), 0.0) / values.size()};
}

// A fresh sweep of a shipped suite into `sweep_dir`, with logs, on every core (the sweep is
// deterministic, so a rerun gives the same results).
void SweepShippedSuite(const std::filesystem::path& root, const std::string& suite,
                       const std::filesystem::path& sweep_dir) {
  std::filesystem::remove_all(sweep_dir);
  SweepCommandOptions sweep;
  sweep.suite_file = (root / "scenes" / "suites" / suite).string();
  sweep.out_dir = sweep_dir.string();
  sweep.jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  sweep.logs = true;
  std::fflush(stdout);
  RunSweepCommand(sweep);
}

void ReportSweep(const std::filesystem::path& sweep_dir, const std::filesystem::path& report_dir,
                 const std::filesystem::path& tasks_dir) {
  ReportCommandOptions report;
  report.results_files = {(sweep_dir / "results.jsonl").string()};
  report.out_dir = report_dir.string();
  report.task_paths = {tasks_dir.string()};
  RunReport(report);
}

void SweepAndReport(const std::filesystem::path& root, const std::string& suite,
                    const std::filesystem::path& sweep_dir, const std::filesystem::path& report_dir,
                    const std::filesystem::path& tasks_dir) {
  SweepShippedSuite(root, suite, sweep_dir);
  std::printf("   ");
  ReportSweep(sweep_dir, report_dir, tasks_dir);
}

}  // namespace

// The main job: validate and summarise the shipped tasks, score the real-robot example, plan the
// paper's Level III tasks, then sweep every strategy over a representative subset of the tasks
// (scenes/suites/demo.json), five trials each, report it like the paper, and render one trial of
// each strategy.
int RunDemo(const DemoOptions& options) {
  const std::filesystem::path root = DataRoot();
  const std::filesystem::path tasks_dir = root / "scenes" / "tasks";
  std::printf("ihmbench demo: shipped data under %s\n", root.string().c_str());
  std::printf(
      "It validates and summarises the shipped tasks, scores the shipped real-robot example, plans "
      "the paper's "
      "Level III tasks on the manipulation graph, sweeps the "
      "strategies (hold, pivot, push, bimanual, toss, auto) over the paper's Level III "
      "tasks and primitive tasks, five trials each, reports them and renders a video of each "
      "strategy, then runs the planar mode and the paper's own benchmark.\n\n");

  const auto files = ExpandJsonPaths({tasks_dir.string()});
  MeshCache meshes;
  std::vector<Task> tasks;
  for (const auto& file : files) {
    Task task = ReadTask(file);
    CheckTaskAssets(task, meshes);
    tasks.push_back(std::move(task));
  }
  int per_level[4] = {0, 0, 0, 0};
  for (const auto& t : tasks) ++per_level[t.level];
  std::printf("1. Validated %zu task files in %s: %d Level I, %d Level II, %d Level III.\n",
              tasks.size(), tasks_dir.string().c_str(), per_level[1], per_level[2], per_level[3]);

  std::map<std::string, const Task*> object_tasks;
  for (const auto& t : tasks) object_tasks.emplace(t.object.id, &t);
  std::printf("\n2. Objects (google_16k meshes, welded by position):\n");
  std::printf("   %-26s %6s %6s %10s %11s %8s %10s\n", "object", "V", "F", "area cm2", "volume cm3",
              "mass kg", "G_min mm");
  for (const auto& [id, task] : object_tasks) {
    const auto mesh = meshes.Get(task->mesh_path());
    const scoring::ObjectModel model(*mesh, task->object.X_MO);
    std::printf("   %-26s %6zu %6zu %10.1f %11.1f %8.4f %10.4f\n", id.c_str(),
                mesh->vertices.size(), mesh->faces.size(), SurfaceArea(*mesh) * 1e4,
                EnclosedVolume(*mesh) * 1e6, task->object.mass_kg, model.g_min_m() * 1e3);
  }

  std::printf(
      "\n3. The paper's Level III fingertip contacts on the mesh surface (after X_MO "
      "registration):\n");
  for (const auto& t : tasks) {
    if (t.level != 3 || t.name.rfind("paper/", 0) != 0) continue;
    const auto mesh = meshes.Get(t.mesh_path());
    double worst = 0.0;
    for (const auto* grasp : {&t.initial, &t.desired}) {
      for (const auto& p_O : grasp->contacts_O) {
        worst = std::max(worst, ClosestSurfacePoint(*mesh, t.object.X_MO * p_O).distance);
      }
    }
    std::printf("   %-40s worst contact-to-surface distance %.2f mm\n", t.name.c_str(),
                worst * 1000);
  }

  // What a method must achieve: the change from H_i to H_d, with the paper's own summary of it.
  std::vector<double> position_cm, orientation_pct;
  for (const auto& t : tasks) {
    if (t.level != 1) continue;
    position_cm.push_back((t.desired.X_OH->translation() - t.initial.X_OH->translation()).norm() *
                          100);
    orientation_pct.push_back(100 *
                              QuatDistance(t.desired.X_OH->rotation(), t.initial.X_OH->rotation()));
  }
  const Span p = SpanOf(position_cm), o = SpanOf(orientation_pct);
  std::printf("\n4. Level I goals relative to their initial grasps (%zu tasks):\n",
              position_cm.size());
  std::printf(
      "   position    %.2f to %.2f cm, mean %.2f cm   (paper Sec. IV-A: 0.8 to 8.33 cm, mean "
      "4.87)\n",
      p.min, p.max, p.mean);
  std::printf(
      "   orientation %.2f to %.2f %%, mean %.2f %%    (paper Sec. IV-A: 1.53 to 30.7 %%, mean "
      "11.96)\n",
      o.min, o.max, o.mean);

  MakeOutputFolder(options.out_dir, "--out");
  const std::filesystem::path csv = std::filesystem::path(options.out_dir) / "tasks.csv";
  std::ofstream out(csv);
  out << "name,level,object,goal_distance_cm,goal_rotation_pct\n";
  for (const auto& t : tasks) {
    out << t.name << "," << t.level << "," << t.object.id << ",";
    if (t.initial.X_OH && t.desired.X_OH) {
      out << (t.desired.X_OH->translation() - t.initial.X_OH->translation()).norm() * 100 << ","
          << 100 * QuatDistance(t.desired.X_OH->rotation(), t.initial.X_OH->rotation());
    } else {
      out << ",";
    }
    out << "\n";
  }
  if (!out) throw InputError(csv.string(), "", "write failed");
  std::printf("\nWrote %s (one row per task).\n", csv.string().c_str());

  // What a real-robot user does: score recorded trials, then report them like the paper.
  std::printf("\n5. Scoring the shipped real-robot example (data/examples/real-robot):\n   ");
  ScoreCommandOptions score;
  score.trials_file = (root / "data" / "examples" / "real-robot" / "trials.jsonl").string();
  score.out_file = (std::filesystem::path(options.out_dir) / "real-robot.scored.jsonl").string();
  score.task_paths = {tasks_dir.string()};
  RunScore(score);
  ReportCommandOptions report;
  report.results_files = {score.out_file};
  report.out_dir = (std::filesystem::path(options.out_dir) / "real-robot-report").string();
  report.task_paths = score.task_paths;
  std::printf("   ");
  RunReport(report);
  // A tracker's recordings (poses only), made logs and judged from the bodies' shapes.
  std::printf(
      "   The motion-capture recordings (data/examples/recordings), judged from geometry:\n");
  CheckCommandOptions check;
  const std::filesystem::path recordings = std::filesystem::path(options.out_dir) / "recordings";
  std::filesystem::create_directories(recordings);
  for (const std::string name : {"pivot", "pick-and-place"}) {
    const std::filesystem::path log = recordings / (name + ".jsonl");
    ImportRecording(root / "data" / "examples" / "recordings" / (name + ".json"), log);
    check.logs.push_back(log.string());
  }
  std::fflush(stdout);
  RunCheck(check);  // 3: the pick-and-place breaks R-regrasp, as it should

  // The Level III planner on the paper's four tasks (its Table III), graphs cached in the output.
  std::printf(
      "\n6. Planning the paper's Level III tasks on the Dexterous Manipulation Graph (paper's "
      "Table III: "
      "graph 10-18 s, plans 0.07-23 ms, planned err_pos 0.27-0.61 cm):\n");
  for (const Task& t : tasks) {
    if (t.level != 3 || t.name.rfind("paper/", 0) != 0) continue;
    PlanCommandOptions plan;
    plan.task_file = t.file.string();
    plan.cache_dir = (std::filesystem::path(options.out_dir) / "dmg-cache").string();
    std::fflush(stdout);
    RunPlan(plan);
  }

  // Every strategy on the demo suite, in parallel.
  const std::filesystem::path out_dir = options.out_dir;
  const std::filesystem::path sweep_dir = out_dir / "sweep";
  const unsigned jobs = std::max(1u, std::thread::hardware_concurrency());
  std::printf(
      "\n7. Sweeping scenes/suites/demo.json (Bullet; YuMi and Franka grippers; %u jobs):\n", jobs);
  SweepShippedSuite(root, "demo.json", sweep_dir);

  std::printf("\n8. The report of the sweep:\n   ");
  ReportSweep(sweep_dir, out_dir / "report", tasks_dir);
  {
    // The comparison a user wants first (README, "Strategies × task kinds").
    std::ifstream kinds(out_dir / "report" / "kinds.md");
    const std::string table((std::istreambuf_iterator<char>(kinds)),
                            std::istreambuf_iterator<char>());
    std::printf(
        "\n   Strategies × task kinds (succeeded of attempted · median err_pos · median err_or; "
        "demo-out/report/kinds.md):\n%s",
        table.c_str());
  }

  // One video per strategy: its first successful trial, else its first trial with a log.
  std::printf("\n9. A video and a browser replay of each strategy (from the sweep's kept logs):\n");
  std::filesystem::create_directories(out_dir / "videos");
  std::map<std::string, std::pair<int, std::string>> chosen;  // strategy → (rank, sweep id)
  for (const TrialRecord& r : ReadTrials(sweep_dir / "results.jsonl")) {
    const std::string id = r.extra.contains("sweep") ? r.extra["sweep"].value("id", "") : "";
    const bool has_log = std::filesystem::exists(sweep_dir / "logs" / (id + ".jsonl.gz"));
    const int rank = !has_log ? 3 : r.outcome == Outcome::kSuccess ? 0 : 1;
    auto& best = chosen.try_emplace(r.strategy_name, 3, std::string()).first->second;
    if (rank < best.first) best = {rank, id};
  }
  for (const auto& [strategy, pick] : chosen) {
    if (pick.first >= 3) continue;
    RenderCommandOptions video;
    video.log_file = (sweep_dir / "logs" / (pick.second + ".jsonl.gz")).string();
    video.out_file = (out_dir / "videos" / (strategy + ".mp4")).string();
    video.sheet_file = (out_dir / "videos" / (strategy + ".png")).string();
    std::printf("   %s: ", strategy.c_str());
    std::fflush(stdout);
    RunRender(video);
    ViewCommandOptions page;  // the same trial to replay in a browser
    page.log_file = video.log_file;
    page.out_file = (out_dir / "videos" / (strategy + ".html")).string();
    std::printf("   %s: ", strategy.c_str());
    std::fflush(stdout);
    RunView(page);
  }

  // The planar mode: the same strategies on the planar versions of the pivots and slides, in Box2D.
  const std::filesystem::path planar_dir = out_dir / "planar-sweep";
  std::printf(
      "\n10. Sweeping scenes/suites/planar.json in the planar mode (Box2D; 39 planar tasks; %u "
      "jobs):\n",
      jobs);
  SweepAndReport(root, "planar.json", planar_dir, out_dir / "planar-report", tasks_dir);
  for (const TrialRecord& r : ReadTrials(planar_dir / "results.jsonl")) {
    if (r.strategy_name != "pivot" || r.outcome != Outcome::kSuccess || !r.extra.contains("sweep"))
      continue;
    RenderCommandOptions video;
    video.log_file =
        (planar_dir / "logs" / (r.extra["sweep"].value("id", "") + ".jsonl.gz")).string();
    video.out_file = (out_dir / "videos" / "planar-pivot.mp4").string();
    std::printf("   planar pivot: ");
    std::fflush(stdout);
    RunRender(video);
    break;
  }

  // The paper's own benchmark, as far as a parallel gripper can run it (docs/paper-tasks.md).
  const std::filesystem::path paper_dir = out_dir / "paper-sweep";
  std::printf(
      "\n11. Sweeping scenes/suites/paper.json: every strategy on the paper's Level I tasks "
      "adapted to the YuMi and the Franka, their Level II versions, and the paper's Level II and "
      "III tasks (%u jobs):\n",
      jobs);
  SweepAndReport(root, "paper.json", paper_dir, out_dir / "paper-report", tasks_dir);
  std::printf(
      "   Its Table II and III layouts stand beside the paper's own figures there (a real Allegro "
      "hand and the DMG's plans for a real YuMi: other robots, not simulations), also as CSV and "
      "LaTeX.\n");

  std::printf(
      "\nOpen %s/report/index.html for the sweep's tables and box plots, %s/videos/ for a video, "
      "a contact sheet and a 3-D replay (.html) of each strategy, %s/real-robot-report/index.html "
      "for the real-robot "
      "example, %s/planar-report/index.html for the planar sweep, %s/paper-report/index.html for "
      "the paper's benchmark; the trials are in %s/sweep/results.jsonl, their logs in "
      "%s/sweep/logs/.\n",
      out_dir.c_str(), out_dir.c_str(), out_dir.c_str(), out_dir.c_str(), out_dir.c_str(),
      out_dir.c_str(), out_dir.c_str());
  return 0;
}

}  // namespace ihm::apps
