#include <cstdio>

#include "apps/commands.h"
#include "apps/paths.h"
#include "apps/task_index.h"
#include "core/trial.h"
#include "scoring/report.h"

namespace ihm::apps {

int RunReport(const ReportCommandOptions& options) {
  std::vector<std::string> task_paths = options.task_paths;
  if (task_paths.empty()) task_paths.push_back((DataRoot() / "scenes" / "tasks").string());
  const auto tasks = LoadTaskIndex(task_paths);

  MakeOutputFolder(options.out_dir, "--out");
  scoring::ReportInput input;
  input.plot_baseline = options.plot_baseline;
  int unscored = 0;
  for (const auto& file : options.results_files) {
    std::vector<int> lines;
    std::vector<TrialRecord> records = ReadTrials(file, &lines);
    for (std::size_t i = 0; i < records.size(); ++i) {
      const std::string where = file + ":" + std::to_string(lines[i]);
      FindTask(tasks, records[i].task, where);
      unscored += !records[i].metrics.has_value();
      input.trials.push_back(std::move(records[i]));
      input.sources.push_back(where);
    }
  }
  const scoring::ReportSummary summary = scoring::WriteReport(input, tasks, options.out_dir);
  std::printf(
      "report of %d trials (%d levels, %d methods) in %s: index.html, a page per level, "
      "trials.csv, %zu files in all\n",
      summary.trials, summary.levels, summary.methods, options.out_dir.c_str(),
      summary.files.size());
  if (unscored > 0) {
    std::printf("note: %d trials carry no metrics; run `ihmbench score` on them first\n", unscored);
  }
  return 0;
}

}  // namespace ihm::apps
