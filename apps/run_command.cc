#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "apps/commands.h"
#include "apps/paths.h"
#include "apps/task_index.h"
#include "core/input_error.h"
#include "core/internal/json_node.h"
#include "core/scene.h"
#include "core/task.h"
#include "core/trial.h"
#include "scoring/pose_errors.h"
#include "scoring/trial_scorer.h"
#include "strategies/strategy.h"
#include "trial/judged_trial.h"

namespace ihm::apps {
namespace {

// FILE itself for one trial, FILE-<i>.ext for trial i of several.
std::filesystem::path PerTrialPath(const std::filesystem::path& file, int trial, int trials) {
  if (trials == 1) return file;
  return file.parent_path() /
         (file.stem().string() + "-" + std::to_string(trial) + file.extension().string());
}

// How far the trial got from H_i toward H_d: "H_i was 0.00 cm, 18.41 % away: 92 % of the way"
// (metrics.progress; a success that went nowhere reads "0 % of the way", one that went the
// wrong way a negative share). Empty without both hand poses or the progress.
std::string ShareOfTheWay(const Task& task, const TrialMetrics& m) {
  if (!task.initial.X_OH || !task.desired.X_OH || !m.progress) return {};
  const scoring::PoseError start =
      scoring::ReachedPoseError(*task.desired.X_OH, *task.initial.X_OH, *task.initial.X_OH);
  char text[128];
  std::snprintf(text, sizeof text, "H_i was %.2f cm, %.2f %% away: %ld %% of the way",
                start.err_pos_m * 100, start.err_or_pct, std::lround(100.0 * *m.progress));
  return text;
}

}  // namespace

int RunRun(const RunCommandOptions& options) {
  const Task task = ReadTaskFileOrName(options.task_file, "--task");
  Scene scene = ReadScene(options.scene_file);
  if (!options.video_file.empty() &&
      std::filesystem::path(options.video_file).extension() != ".mp4") {
    throw InputError("--video", "", "expected a .mp4 file, got \"" + options.video_file + "\"");
  }
  if (!options.engine.empty()) scene.engine = ParseEngineName(options.engine, "--engine", "");
  CheckOutputFile(options.out_file,
                  "--out");  // before any trial: an unwritable --out must not cost the run
  if (!options.log_file.empty()) CheckOutputFile(options.log_file, "--log");
  if (!options.video_file.empty()) CheckOutputFile(options.video_file, "--video");
  nlohmann::ordered_json params = nlohmann::ordered_json::object();
  if (!options.params.empty()) params = internal::ParseJson(options.params, "--params");
  strategies::MakeStrategy(options.strategy, params,
                           "--strategy");  // a bad name or params: before any trial
  MeshCache meshes;
  const sim::WorldMaker worlds;
  scoring::TrialScorer scorer;
  std::vector<TrialRecord> records;
  for (int i = 0; i < options.trials; ++i) {
    trial::TrialOptions trial;
    trial.trial = i;
    trial.seed = options.seed + i;
    trial.setup_noise_position_m = options.setup_noise_m;
    trial.setup_noise_orientation_rad = options.setup_noise_rad;
    trial.initial_hold_s = options.initial_hold_s;
    trial.final_hold_s = options.final_hold_s;
    // The rules check the steps kept in memory; a log file is written when asked for, or for the
    // video (a temporary one then).
    const bool temporary_log = options.log_file.empty() && !options.video_file.empty();
    const std::filesystem::path log =
        options.log_file.empty() ? std::filesystem::temp_directory_path() /
                                       ("ihmbench-run-" + std::to_string(::getpid()) + ".jsonl")
                                 : PerTrialPath(options.log_file, i, options.trials);
    if (!options.log_file.empty() || temporary_log) trial.log_file = log;
    TrialRecord record =
        trial::RunJudgedTrial(task, scene, options.strategy, params, trial, meshes, worlds, scorer);
    const TrialMetrics m = record.metrics.value_or(TrialMetrics{});
    std::printf("trial %d: %s", i, OutcomeName(*record.outcome));
    if (m.err_pos_m) std::printf(", err_pos %.2f cm", *m.err_pos_m * 100);
    if (m.err_or_pct) std::printf(", err_or %.2f %%", *m.err_or_pct);
    if (m.g_euc_m) std::printf(", G_euc %.2f cm", *m.g_euc_m * 100);
    if (const std::string way = ShareOfTheWay(task, m); !way.empty())
      std::printf(" (%s)", way.c_str());
    if (!record.cause.empty()) std::printf(" (%s)", record.cause.c_str());
    if (!options.log_file.empty()) std::printf(" [log %s]", log.string().c_str());
    std::printf("\n");
    if (!options.video_file.empty()) {
      RenderCommandOptions video;
      video.log_file = log.string();
      video.out_file = PerTrialPath(options.video_file, i, options.trials).string();
      video.task = task.file.empty() ? task.name : task.file.string();
      // A video that cannot be made is reported; the trial's results still count.
      try {
        RunRender(video);
      } catch (const InputError& e) {
        std::fprintf(stderr, "trial %d: no video: %s\n", i, e.what());
      }
    }
    if (temporary_log) std::filesystem::remove(log);
    records.push_back(std::move(record));
  }
  WriteTrials(records, options.out_file);
  std::printf("wrote %zu trials to %s\n", records.size(), options.out_file.c_str());
  return 0;
}

}  // namespace ihm::apps
