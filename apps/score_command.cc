#include <cstdio>

#include "apps/commands.h"
#include "apps/paths.h"
#include "apps/task_index.h"
#include "core/input_error.h"
#include "core/trial.h"
#include "scoring/trial_scorer.h"
#include "trial/judge.h"

namespace ihm::apps {

int RunScore(const ScoreCommandOptions& options) {
  scoring::ScoreOptions score;
  if (options.geodesic == "exact") {
    score.geodesic = scoring::GeodesicMethod::kExact;
  } else if (options.geodesic == "heat") {
    score.geodesic = scoring::GeodesicMethod::kHeat;
  } else {
    throw InputError("--geodesic", "",
                     "unknown method \"" + options.geodesic + "\" (expected exact or heat)");
  }
  score.touch_tolerance_m = options.touch_tolerance_m;

  std::vector<std::string> task_paths = options.task_paths;
  if (task_paths.empty()) task_paths.push_back((DataRoot() / "scenes" / "tasks").string());
  const auto tasks = LoadTaskIndex(task_paths);

  const std::filesystem::path in = options.trials_file;
  std::vector<int> lines;
  std::vector<TrialRecord> records = ReadTrials(in, &lines);
  std::filesystem::path out = options.out_file;
  if (out.empty()) out = in.parent_path() / (in.stem().string() + ".scored.jsonl");
  CheckOutputFile(out, "--out");  // before the scoring, which can take minutes
  scoring::TrialScorer scorer(score);
  int discarded = 0;
  for (std::size_t i = 0; i < records.size(); ++i) {
    const std::string where = in.string() + ":" + std::to_string(lines[i]);
    const Task& task = FindTask(tasks, records[i].task, where);
    try {
      scorer.Score(task, &records[i], in.parent_path());
      trial::JudgeRecorded(&records[i]);
    } catch (const InputError& e) {
      // Name the trial's line as well as the file that failed (a link mesh, say).
      throw InputError(where, "", e.what());
    }
    discarded += records[i].setup.discarded.value_or(false);
  }

  WriteTrials(records, out);
  std::printf("scored %zu trials (%d discarded by the 10 %% setup rule, geodesic: %s) -> %s\n",
              records.size(), discarded, options.geodesic.c_str(), out.string().c_str());
  return 0;
}

}  // namespace ihm::apps
