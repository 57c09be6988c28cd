#pragma once
// The paper's "results to report" (Sec. III-C) from scored trial records, and first the
// strategies × task kinds table over all of them: per level and method,
// setup and reached errors, G_min, times (offline separate) and unsuccessful trials with their
// causes; a Table II-like summary, Table III-like per-object tables, Fig. 7-like box plots, an
// index.html that shows them and a CSV of every trial.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "core/task.h"
#include "core/trial.h"

namespace ihm::scoring {

struct ReportInput {
  std::vector<TrialRecord> trials;
  std::vector<std::string> sources;  // "file:line" of each trial, for the CSV
  bool plot_baseline = false;        // draw the hold baseline in the box plots too
};

struct ReportSummary {
  int trials = 0;
  int levels = 0;
  int methods = 0;
  std::vector<std::filesystem::path> files;  // everything written
};

// Writes into `out_dir`: index.html (the strategies × task kinds table, a link to each level's
// page), level<k>.html per level (the results to report, Tables II and III per object and per kind
// of change beside the paper's own, box plots), trials.csv, kinds.md, and per level
// summary-level<k>.csv, table2/table3-level<k>.csv and .tex, boxplot-level<k>[-kinds].svg.
// Every trial's task must be in `tasks` (the caller checks). A record without an outcome counts
// as completed; discarded trials are reported but left out of errors and failure rates.
ReportSummary WriteReport(const ReportInput& input, const std::map<std::string, Task>& tasks,
                          const std::filesystem::path& out_dir);

}  // namespace ihm::scoring
