#pragma once
// The CLI's commands, each filled from flags by main.cc and returning the process exit code:
// 0 success, 2 bad input (InputError, printed as one line by main), 1 internal failure.
#include <optional>
#include <string>
#include <vector>

#include "core/log.h"

namespace ihm::apps {

struct TasksListOptions {
  std::vector<std::string> paths;  // default: <root>/scenes/tasks
};
int RunTasksList(const TasksListOptions& options);

struct TasksValidateOptions {
  std::vector<std::string> paths;
};
int RunTasksValidate(const TasksValidateOptions& options);

struct TasksImportPaperOptions {
  std::vector<std::string> csv_files;
  std::string out_dir = "scenes/tasks/paper";
  std::string ycb_dir = "data/ycb";
  std::string euler;                      // sets both conventions when given
  std::string euler_level1 = "rz-ry-rx";  // see core/paper_import.h
  std::string euler_level3 = "rx-ry-rz";
  double region_radius_m = 0.01;
  double friction = 0.5;
};
int RunTasksImportPaper(const TasksImportPaperOptions& options);

// The strategy task suite: primitive changes per object (apps/tasks_generate_command.cc).
struct TasksGenerateOptions {
  std::vector<std::string> objects = {"003_cracker_box",     "007_tuna_fish_can", "009_gelatin_box",
                                      "010_potted_meat_can", "011_banana",        "033_spatula"};
  std::string gripper = "auto";  // a preset, or the smallest stroke with a grasp of the object
  std::string out_dir;           // default: <root>/scenes/tasks/primitives
  std::string ycb_dir;           // default: <root>/data/ycb
  long long seed = 1;
  double friction = 0.5;
  double region_radius_m = 0.01;
  bool pushable_slides = false;  // slides only where a push against a support can make them
};
int RunTasksGenerate(const TasksGenerateOptions& options);

// ihmbench tasks planar: the planar (SE(2)) version of tasks whose change lies in the pad plane.
struct TasksPlanarOptions {
  std::vector<std::string> tasks;  // files or shipped names
  std::string
      out_dir;  // <out>/<object>/<change>.json per task; default: <root>/scenes/tasks/planar
  double max_offset_m = 0.002;  // how far the change may leave the plane to be projected onto it
  double max_tilt_deg = 2.0;
};
int RunTasksPlanar(const TasksPlanarOptions& options);

// ihmbench tasks adapt: Level I tasks adapted to a parallel gripper (the paper's Sec. II-C).
struct TasksAdaptOptions {
  std::string gripper;                   // a preset
  std::string tasks = "paper/level1/*";  // a task file or folder, or a pattern over shipped names
  std::string out_dir;                   // default: <root>/scenes/tasks/adapted/<gripper>
  long long seed = 1;                    // of the grasp sampler
};
int RunTasksAdapt(const TasksAdaptOptions& options);

struct ScoreCommandOptions {
  std::string trials_file;
  std::string out_file;                 // default: <trials>.scored.jsonl beside the input
  std::vector<std::string> task_paths;  // default: <root>/scenes/tasks
  std::string geodesic = "heat";        // or "exact"
  double touch_tolerance_m = 0.001;
};
int RunScore(const ScoreCommandOptions& options);

struct ReportCommandOptions {
  std::vector<std::string> results_files;
  std::string out_dir = "report";
  std::vector<std::string> task_paths;  // default: <root>/scenes/tasks
  bool plot_baseline = false;           // the hold baseline in the box plots too
};
int RunReport(const ReportCommandOptions& options);

// Exit 0: every log clean; 3: a rule was broken; 2: a log is malformed (reported, others checked).
struct CheckCommandOptions {
  std::vector<std::string> logs;
  bool json = false;
  std::string rules = "paper-2020";  // a rule set: the built-in one, or an ihmbench.rules/1 file
  bool geometry = true;              // cross-check the contacts against the bodies' shapes
};
int RunCheck(const CheckCommandOptions& options);

struct LogsImportOptions {
  std::string recording;  // an ihmbench.recording/1 file
  std::string out_file;
};
int RunLogsImport(const LogsImportOptions& options);

struct RunCommandOptions {
  std::string task_file;
  std::string scene_file;
  std::string strategy = "hold";
  std::string params;  // JSON object
  int trials = 1;
  long long seed = 0;
  std::string log_file;  // empty: no log kept (FILE-<i>.jsonl per trial when several)
  std::string out_file = "results.jsonl";
  double setup_noise_m = 0.0;
  double setup_noise_rad = 0.0;
  double initial_hold_s =
      kProtocolHold_s;  // shorter holds break the protocol on purpose (rule stress tests)
  double final_hold_s = kProtocolHold_s;
  std::string video_file;  // render each trial to FILE (FILE-<i>.mp4 when several)
  std::string engine;      // bullet or box2d; empty: the scene's
};
int RunRun(const RunCommandOptions& options);

// The shipped objects' collision geometry and its distance from the visual mesh.
struct ObjectsOptions {
  std::string ycb_dir;  // default: <root>/data/ycb
  int samples = 40000;  // surface samples per mesh
  bool json = false;
  bool generate_hulls = false;  // write collision_ihm_K.stl beside each mesh first
};
int RunObjects(const ObjectsOptions& options);

// ihmbench render: exit 0, 2 for bad input, 1 when this machine cannot render (no EGL display).
struct RenderCommandOptions {
  std::string log_file;
  std::string out_file;    // .mp4: the video; .png: a contact sheet, or one frame with at_s
  std::string sheet_file;  // a contact sheet besides a video
  std::optional<double> at_s;
  std::string camera = "front";  // front, side, top, follow, or a camera of the scene
  std::string size = "640x480";
  int fps = 30;
  double speed = 1.0;      // 0.25: four times slower than real time
  std::string task;        // default: the log's task_file, or a shipped task of its name
  std::string scene_file;  // for scene cameras; default: the log's scene_file
  std::string gl_platform = "auto";
};
int RunRender(const RenderCommandOptions& options);
// The same, with RenderError left to the caller.
int RenderLog(const RenderCommandOptions& options);

// ihmbench view: a log as one self-contained HTML page that replays it in 3-D.
struct ViewCommandOptions {
  std::string log_file;
  std::string out_file;  // .html
  int fps = 30;
  std::string task;  // default: the log's task_file, or a shipped task of its name
};
int RunView(const ViewCommandOptions& options);

// ihmbench sweep: exit 0 once every trial has a record (failed trials are results too).
struct SweepCommandOptions {
  std::string suite_file;
  std::string out_dir;
  std::string resume_dir;  // continue the sweep in this folder
  std::vector<std::string> strategies;
  std::optional<int> trials;
  std::vector<std::string> vary;  // KEY=LO:HI:N
  int jobs = 1;
  std::string shard;                    // K/N
  bool logs = false;                    // keep each trial's log, gzip-compressed
  std::string engine;                   // bullet or box2d for every scene; empty: each scene's
  std::optional<double> trial_limit_s;  // wall-clock per trial; default sweep::kDefaultTrialLimit_s
};
int RunSweepCommand(const SweepCommandOptions& options);

struct MergeCommandOptions {
  std::vector<std::string> shard_dirs;
  std::string out_dir;
};
int RunMerge(const MergeCommandOptions& options);

// ihmbench compare A B: exit 0 when both hold the same trials with the same results (times.plan_s
// aside), 3 when they differ.
struct CompareCommandOptions {
  std::string a;
  std::string b;
};
int RunCompare(const CompareCommandOptions& options);

// ihmbench plan: exit 0 with a plan, 3 when there is none (the reason is printed), 2 for bad input.
struct PlanCommandOptions {
  std::string task_file;         // a file, or a shipped task's name
  std::string gripper = "auto";  // a preset (or yumi, franka, robotiq), or the smallest that fits
  double area_size_m = 0.01;
  int angle_steps = 36;
  std::string cache_dir;  // default: planning::DefaultCacheDir()
  bool no_cache = false;
  bool json = false;
};
int RunPlan(const PlanCommandOptions& options);

// ihmbench strategies [NAME]: the parameters of each strategy (or of NAME) and their defaults.
struct StrategiesCommandOptions {
  std::string name;  // empty: every strategy
  bool json = false;
};
int RunStrategies(const StrategiesCommandOptions& options);

struct DemoOptions {
  std::string out_dir = "demo-out";
};
int RunDemo(const DemoOptions& options);

}  // namespace ihm::apps
