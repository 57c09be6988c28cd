// The ihmbench command line. The only translation unit that includes CLI11: it maps flags onto
// the option structs of apps/commands.h and turns errors into exit codes (DESIGN.md §5).
#include <cmath>
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "apps/commands.h"
#include "apps/paths.h"
#include "core/input_error.h"
#include "core/trial.h"

namespace {

// CLI11's number checks pass "nan" and "inf" (no comparison with them is false): these refuse them.
CLI::Validator FiniteNumber(const char* name, bool (*accept)(double)) {
  return CLI::Validator(
      [accept, name](std::string& text) -> std::string {
        double value = 0.0;
        if (!CLI::detail::lexical_cast(text, value) || !std::isfinite(value) || !accept(value)) {
          return "Value " + text + " is not a finite " + name + " number";
        }
        return {};
      },
      name);
}
const CLI::Validator kNonNegative = FiniteNumber("non-negative", [](double v) { return v >= 0.0; });
const CLI::Validator kPositive = FiniteNumber("positive", [](double v) { return v > 0.0; });
// A hold of up to ten minutes: the protocol's is 5 s; a day-long one is a typo.
const CLI::Validator kHoldSeconds =
    FiniteNumber("hold time (0 to 600 s)", [](double v) { return v >= 0.0 && v <= 600.0; });
// Seeds a JSON reader anywhere reads back exactly (doubles hold integers up to 2^53), trial seeds
// (seed + i) included.
const CLI::Validator kSeed = CLI::Range(0LL, (1LL << 53) - ihm::kMaxTrialsPerCase);

}  // namespace

int main(int argc, char** argv) {
  using namespace ihm::apps;
  CLI::App app{"ihmbench: a testbed for in-hand manipulation with parallel grippers"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "ihmbench 0.1.0");

  CLI::App* tasks = app.add_subcommand("tasks", "List, validate and import task files");
  tasks->require_subcommand(1);

  TasksListOptions list;
  CLI::App* list_cmd = tasks->add_subcommand("list", "List tasks (default: the shipped ones)");
  list_cmd->add_option("paths", list.paths, "Task files or folders");

  TasksValidateOptions validate;
  CLI::App* validate_cmd =
      tasks->add_subcommand("validate", "Check task files and what they refer to");
  validate_cmd->add_option("paths", validate.paths, "Task files or folders")->required();

  TasksImportPaperOptions import;
  CLI::App* import_cmd = tasks->add_subcommand(
      "import-paper", "Import the paper's hand_poses.csv / level3_contacts.csv as task files");
  import_cmd->add_option("csv", import.csv_files, "bih_dataset CSV files")
      ->required()
      ->check(CLI::ExistingFile);
  import_cmd->add_option("--out", import.out_dir, "Folder for the task files")
      ->capture_default_str();
  import_cmd->add_option("--ycb", import.ycb_dir, "Folder of YCB objects with masses.csv")
      ->capture_default_str();
  const auto euler_values = CLI::IsMember({"rx-ry-rz", "rz-ry-rx"});
  import_cmd
      ->add_option("--euler", import.euler, "How hand_poses.csv's angles compose, for every row")
      ->check(euler_values);
  import_cmd->add_option("--euler-level1", import.euler_level1, "The same for the Level I rows")
      ->check(euler_values)
      ->capture_default_str();
  import_cmd->add_option("--euler-level3", import.euler_level3, "The same for the Level III rows")
      ->check(euler_values)
      ->capture_default_str();
  import_cmd
      ->add_option("--region-radius", import.region_radius_m,
                   "Radius of the Level III contact discs (m)")
      ->check(kPositive)
      ->capture_default_str();
  import_cmd->add_option("--friction", import.friction, "Object friction written into the tasks")
      ->check(kNonNegative)
      ->capture_default_str();

  TasksAdaptOptions adapt;
  CLI::App* adapt_cmd = tasks->add_subcommand(
      "adapt",
      "Adapt Level I tasks to a parallel gripper: the pinch nearest H_i, the same change T");
  adapt_cmd
      ->add_option("--gripper", adapt.gripper, "yumi_smart_gripper, franka_hand or robotiq_2f85")
      ->required()
      ->check(CLI::IsMember({"yumi_smart_gripper", "franka_hand", "robotiq_2f85"}));
  adapt_cmd
      ->add_option(
          "--tasks", adapt.tasks,
          "A task file or folder of Level I tasks, or a pattern over the shipped tasks' names")
      ->capture_default_str();
  adapt_cmd->add_option("--out", adapt.out_dir,
                        "Folder for the adapted tasks (default: scenes/tasks/adapted/<gripper>)");
  adapt_cmd->add_option("--seed", adapt.seed, "Seed of the grasp sampler")
      ->check(kSeed)
      ->capture_default_str();

  TasksGenerateOptions generate;
  CLI::App* generate_cmd = tasks->add_subcommand(
      "generate", "Write the strategy task suite: pivot, slide and flip tasks per object");
  generate_cmd->add_option("--objects", generate.objects, "YCB ids")->capture_default_str();
  generate_cmd
      ->add_option("--gripper", generate.gripper,
                   "auto, yumi_smart_gripper, franka_hand or robotiq_2f85")
      ->check(CLI::IsMember({"auto", "yumi_smart_gripper", "franka_hand", "robotiq_2f85"}))
      ->capture_default_str();
  generate_cmd->add_option("--out", generate.out_dir,
                           "Folder for the task files (default: scenes/tasks/primitives)");
  generate_cmd->add_option("--ycb", generate.ycb_dir,
                           "Folder of YCB objects with masses.csv (default: data/ycb)");
  generate_cmd->add_option("--seed", generate.seed, "Seed of the grasp sampler")
      ->check(kSeed)
      ->capture_default_str();
  generate_cmd
      ->add_option("--friction", generate.friction, "Object friction (also the antipodal cone)")
      ->check(kNonNegative)
      ->capture_default_str();
  generate_cmd
      ->add_option("--region-radius", generate.region_radius_m, "Radius of the contact discs (m)")
      ->check(kPositive)
      ->capture_default_str();
  generate_cmd->add_flag("--pushable-slides", generate.pushable_slides,
                         "Slides only where the object reaches past the hand by more than the "
                         "slide and 5 mm, for a push");

  TasksPlanarOptions planar;
  CLI::App* planar_cmd = tasks->add_subcommand(
      "planar", "Write the planar (SE(2)) version of tasks whose change lies in the pad plane");
  planar_cmd->add_option("--task", planar.tasks, "Task files or shipped task names")->required();
  planar_cmd->add_option("--out", planar.out_dir,
                         "Folder for the planar tasks, one <object>/<change>.json each (default: "
                         "scenes/tasks/planar)");
  planar_cmd
      ->add_option("--max-offset-m", planar.max_offset_m,
                   "Largest shift along the closing axis projected away")
      ->check(kNonNegative)
      ->capture_default_str();
  planar_cmd
      ->add_option("--max-tilt-deg", planar.max_tilt_deg,
                   "Largest tilt of the turn's axis projected away")
      ->check(kNonNegative)
      ->capture_default_str();

  ScoreCommandOptions score;
  CLI::App* score_cmd =
      app.add_subcommand("score", "Fill the metrics of recorded trials (simulated or real robot)");
  score_cmd->add_option("--trials", score.trials_file, "ihmbench.trial/1 JSON Lines file")
      ->required()
      ->check(CLI::ExistingFile);
  score_cmd->add_option("--out", score.out_file, "Output file (default: <trials>.scored.jsonl)");
  score_cmd->add_option("--tasks", score.task_paths,
                        "Task files or folders (default: the shipped tasks)");
  score_cmd
      ->add_option("--geodesic", score.geodesic,
                   "Geodesic distances: heat (refined, default) or exact")
      ->check(CLI::IsMember({"heat", "exact"}))
      ->capture_default_str();
  score_cmd
      ->add_option("--touch-tolerance", score.touch_tolerance_m,
                   "Distance (m) under which a link touches the object without penetrating")
      ->check(kNonNegative)
      ->capture_default_str();

  ReportCommandOptions report;
  CLI::App* report_cmd =
      app.add_subcommand("report", "Tables and box plots like the paper's from scored trials");
  report_cmd->add_option("results", report.results_files, "Scored ihmbench.trial/1 files")
      ->required()
      ->check(CLI::ExistingFile);
  report_cmd->add_option("--out", report.out_dir, "Output folder")->capture_default_str();
  report_cmd->add_option("--tasks", report.task_paths,
                         "Task files or folders (default: the shipped tasks)");
  report_cmd->add_flag("--plot-baseline", report.plot_baseline,
                       "Draw the hold baseline in the box plots too (it sets their scale)");

  CLI::App* logs = app.add_subcommand("logs", "Make logs from other sources");
  logs->require_subcommand(1);
  LogsImportOptions logs_import;
  CLI::App* logs_import_cmd = logs->add_subcommand(
      "import", "A recording's timestamped poses and shapes as an ihmbench.log/1 (docs/rules.md)");
  logs_import_cmd->add_option("recording", logs_import.recording, "An ihmbench.recording/1 file")
      ->required()
      ->check(CLI::ExistingFile);
  logs_import_cmd->add_option("--out", logs_import.out_file, "The log to write")->required();

  CheckCommandOptions check;
  CLI::App* check_cmd = app.add_subcommand(
      "check", "Rule-check ihmbench.log/1 files (exit 3: a rule broken, 4: undecided)");
  check_cmd->add_option("logs", check.logs, "Log files")->required()->check(CLI::ExistingFile);
  check_cmd->add_flag("--json", check.json, "One JSON verdict per log, one per line");
  check_cmd
      ->add_option("--rules", check.rules,
                   "The rule set: paper-2020 (the paper's), or an ihmbench.rules/1 file")
      ->capture_default_str();
  check_cmd->add_flag("!--no-geometry", check.geometry,
                      "Judge on the logged contacts alone, without the bodies' shapes");

  RunCommandOptions run;
  CLI::App* run_cmd =
      app.add_subcommand("run", "Run a task with a strategy in the Bullet world, N trials");
  run_cmd->add_option("--task", run.task_file, "Task file, or the name of a shipped task")
      ->required();
  run_cmd->add_option("--scene", run.scene_file, "Scene file (e.g. scenes/open_air.json)")
      ->required()
      ->check(CLI::ExistingFile);
  run_cmd
      ->add_option("--strategy", run.strategy,
                   "hold, scripted, pivot, push, bimanual, toss, auto or dmg")
      ->capture_default_str();
  run_cmd->add_option("--params", run.params, "Strategy parameters as a JSON object");
  run_cmd->add_option("--trials", run.trials, "Number of trials")
      ->check(CLI::Range(1, ihm::kMaxTrialsPerCase))
      ->capture_default_str();
  run_cmd->add_option("--seed", run.seed, "Seed of the first trial (trial i uses seed + i)")
      ->check(kSeed)
      ->capture_default_str();
  run_cmd->add_option("--log", run.log_file, "Write the ihmbench.log/1 of each trial here");
  run_cmd->add_option("--out", run.out_file, "Results file (ihmbench.trial/1)")
      ->capture_default_str();
  run_cmd
      ->add_option("--setup-noise-m", run.setup_noise_m,
                   "Std. dev. of the setup position error (m)")
      ->check(kNonNegative);
  run_cmd
      ->add_option("--setup-noise-rad", run.setup_noise_rad,
                   "Std. dev. of the setup rotation error (rad)")
      ->check(kNonNegative);
  run_cmd
      ->add_option("--initial-hold-s", run.initial_hold_s,
                   "Initial hold (the protocol: 5 s; shorter to test the rules)")
      ->check(kHoldSeconds)
      ->capture_default_str();
  run_cmd
      ->add_option("--final-hold-s", run.final_hold_s,
                   "Final hold (the protocol: 5 s; shorter to test the rules)")
      ->check(kHoldSeconds)
      ->capture_default_str();

  run_cmd->add_option("--engine", run.engine,
                      "bullet or box2d (the planar mode, planar tasks only); default: the scene's");
  run_cmd->add_option("--video", run.video_file,
                      "Render each trial to this MP4 (as ihmbench render does)");

  RenderCommandOptions render;
  CLI::App* render_cmd =
      app.add_subcommand("render", "Replay a log into an MP4 video or PNG stills (headless, EGL)");
  render_cmd->add_option("log", render.log_file, "ihmbench.log/1 file")
      ->required()
      ->check(CLI::ExistingFile);
  render_cmd
      ->add_option("--out", render.out_file,
                   "trial.mp4 (video) or sheet.png (4 key moments; one frame with --at)")
      ->required();
  render_cmd->add_option("--sheet", render.sheet_file, "Also write a contact sheet (PNG)");
  render_cmd->add_option("--at", render.at_s, "Time of the single frame a .png --out gets (s)");
  render_cmd
      ->add_option("--camera", render.camera, "front, side, top, follow, or a camera of the scene")
      ->capture_default_str();
  render_cmd->add_option("--size", render.size, "WIDTHxHEIGHT in pixels")->capture_default_str();
  render_cmd->add_option("--fps", render.fps, "Video frames per second")->capture_default_str();
  render_cmd
      ->add_option("--speed", render.speed, "Playback speed (1 real time, 0.25 four times slower)")
      ->capture_default_str();
  render_cmd->add_option("--task", render.task,
                         "The log's task (file or shipped name), when the log does not lead to it");
  render_cmd->add_option("--scene", render.scene_file,
                         "Scene file whose cameras --camera may name");
  render_cmd
      ->add_option("--gl-platform", render.gl_platform,
                   "EGL platform: auto, device (GPU) or surfaceless (Mesa)")
      ->capture_default_str();

  ViewCommandOptions view;
  CLI::App* view_cmd = app.add_subcommand(
      "view", "Replay a log in the browser: one self-contained HTML page (three.js, offline)");
  view_cmd->add_option("log", view.log_file, "ihmbench.log/1 file")
      ->required()
      ->check(CLI::ExistingFile);
  view_cmd->add_option("--out", view.out_file, "trial.html")->required();
  view_cmd->add_option("--fps", view.fps, "Frames a second of the replay")->capture_default_str();
  view_cmd->add_option("--task", view.task,
                       "The log's task (file or shipped name), when the log does not lead to it");

  SweepCommandOptions sweep;
  CLI::App* sweep_cmd = app.add_subcommand(
      "sweep", "Run a suite's trials in parallel into a folder (resumable, shardable)");
  sweep_cmd->add_option("suite", sweep.suite_file, "ihmbench.suite/1 file");
  sweep_cmd->add_option("--out", sweep.out_dir,
                        "Folder for manifest.json, trials.jsonl, results.jsonl, logs/");
  sweep_cmd->add_option("--resume", sweep.resume_dir,
                        "Continue the sweep in this folder: run only what is missing");
  sweep_cmd->add_option("--strategies", sweep.strategies, "Only these strategies (comma-separated)")
      ->delimiter(',');
  sweep_cmd
      ->add_option("--trials", sweep.trials,
                   "Trials per task and configuration (default: the suite's)")
      ->check(CLI::Range(1, ihm::kMaxTrialsPerCase));
  sweep_cmd->add_option("--vary", sweep.vary,
                        "KEY=LO:HI:N, repeatable (friction, mass_scale, pad_friction, ...)");
  sweep_cmd->add_option("--jobs", sweep.jobs, "Worker threads")->capture_default_str();
  sweep_cmd->add_option("--shard", sweep.shard,
                        "K/N: run the K-th of N deterministic shares (for a cluster)");
  sweep_cmd->add_flag("--logs", sweep.logs, "Keep each trial's log as logs/<id>.jsonl.gz");
  sweep_cmd->add_option("--engine", sweep.engine,
                        "bullet or box2d for every scene of the suite (default: each scene's)");
  sweep_cmd
      ->add_option(
          "--trial-limit-s", sweep.trial_limit_s,
          "Wall-clock seconds a trial may take before it is stopped as an error (default 600)")
      ->check(kPositive);

  MergeCommandOptions merge;
  CLI::App* merge_cmd =
      app.add_subcommand("merge", "Combine the shards of one sweep into one result set");
  merge_cmd->add_option("shards", merge.shard_dirs, "The shards' folders")
      ->required()
      ->check(CLI::ExistingDirectory);
  merge_cmd->add_option("--out", merge.out_dir, "Folder for the merged results")->required();

  CompareCommandOptions compare;
  CLI::App* compare_cmd = app.add_subcommand(
      "compare", "Do two result files hold the same trials and results? (exit 0 / 3)");
  compare_cmd->add_option("a", compare.a, "ihmbench.trial/1 file")
      ->required()
      ->check(CLI::ExistingFile);
  compare_cmd->add_option("b", compare.b, "ihmbench.trial/1 file")
      ->required()
      ->check(CLI::ExistingFile);

  ObjectsOptions objects;
  CLI::App* objects_cmd = app.add_subcommand(
      "objects", "Shipped objects: collision hulls and their distance from the visual mesh");
  objects_cmd->add_option("--ycb", objects.ycb_dir,
                          "Folder of YCB objects (default: the shipped data/ycb)");
  objects_cmd->add_option("--samples", objects.samples, "Surface samples per mesh")
      ->check(CLI::Range(100, 10000000))
      ->capture_default_str();
  objects_cmd->add_flag("--json", objects.json, "One JSON line per object");
  objects_cmd->add_flag(
      "--generate-hulls", objects.generate_hulls,
      "Decompose each mesh into convex hulls (collision_ihm_K.stl) before reporting");

  PlanCommandOptions plan;
  CLI::App* plan_cmd = app.add_subcommand(
      "plan", "Plan a Level III in-hand path on the Dexterous Manipulation Graph");
  plan_cmd->add_option("--task", plan.task_file, "Task file or shipped task name")->required();
  plan_cmd->add_option("--gripper", plan.gripper, "auto, yumi, franka, robotiq, or a preset name")
      ->capture_default_str();
  plan_cmd->add_option("--area-size-m", plan.area_size_m, "Diameter of the graph's surface areas")
      ->check(CLI::Range(0.002, 0.05))
      ->capture_default_str();
  plan_cmd->add_option("--angle-steps", plan.angle_steps, "Finger orientations per area")
      ->check(CLI::Range(4, 360))
      ->capture_default_str();
  plan_cmd->add_option("--cache", plan.cache_dir,
                       "Graph cache folder (default: $IHMBENCH_CACHE or ~/.cache/ihmbench)");
  plan_cmd->add_flag("--no-cache", plan.no_cache,
                     "Build the graph without reading or writing the cache");
  plan_cmd->add_flag("--json", plan.json, "One JSON object instead of text");

  StrategiesCommandOptions strategies_options;
  CLI::App* strategies_cmd =
      app.add_subcommand("strategies", "The strategies' parameters and their defaults");
  strategies_cmd->add_option("name", strategies_options.name, "Only this strategy");
  strategies_cmd->add_flag("--json", strategies_options.json,
                           "One JSON object: strategy -> parameters");

  DemoOptions demo;
  CLI::App* demo_cmd = app.add_subcommand("demo", "Run the default job on the shipped data");
  demo_cmd->add_option("--out", demo.out_dir, "Output folder")->capture_default_str();

  for (int i = 1; i < argc; ++i) {
    if (!IsValidUtf8(argv[i])) {
      std::fprintf(stderr,
                   "ihmbench: argument %d is not valid UTF-8 (records and logs are JSON, which "
                   "holds only UTF-8)\n",
                   i);
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);  // --help, --version
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "ihmbench: %s (see ihmbench --help)\n", e.what());
    return 2;
  }

  try {
    if (list_cmd->parsed()) return RunTasksList(list);
    if (validate_cmd->parsed()) return RunTasksValidate(validate);
    if (import_cmd->parsed()) return RunTasksImportPaper(import);
    if (generate_cmd->parsed()) return RunTasksGenerate(generate);
    if (planar_cmd->parsed()) return RunTasksPlanar(planar);
    if (adapt_cmd->parsed()) return RunTasksAdapt(adapt);
    if (score_cmd->parsed()) return RunScore(score);
    if (report_cmd->parsed()) return RunReport(report);
    if (objects_cmd->parsed()) return RunObjects(objects);
    if (check_cmd->parsed()) return RunCheck(check);
    if (logs_import_cmd->parsed()) return RunLogsImport(logs_import);
    if (run_cmd->parsed()) return RunRun(run);
    if (render_cmd->parsed()) return RunRender(render);
    if (view_cmd->parsed()) return RunView(view);
    if (sweep_cmd->parsed()) return RunSweepCommand(sweep);
    if (merge_cmd->parsed()) return RunMerge(merge);
    if (compare_cmd->parsed()) return RunCompare(compare);
    if (plan_cmd->parsed()) return RunPlan(plan);
    if (strategies_cmd->parsed()) return RunStrategies(strategies_options);
    if (demo_cmd->parsed()) return RunDemo(demo);
  } catch (const ihm::InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ihmbench: internal error: %s\n", e.what());
    return 1;
  }
  return 1;
}
