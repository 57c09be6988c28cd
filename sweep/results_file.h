#pragma once
// A sweep's append-only trials.jsonl: one ihmbench.trial/1 per line, each written whole with one
// write() and synced, so a sweep killed at any moment leaves at most one torn last line.
#include <filesystem>
#include <map>
#include <mutex>
#include <string>

#include "core/trial.h"

namespace ihm::sweep {

// The sweep's id of a record ("sweep": {"id": ...}); empty when it has none.
std::string SweepIdOf(const TrialRecord& record);

// A record of trials.jsonl and how often its trial's worker was killed from outside (say, by the
// kernel's OOM killer) running it: "sweep": {"worker_deaths": n}; such a trial is run once more.
struct CompletedTrial {
  std::string line;
  int worker_deaths = 0;
};

// The records already in `file`, by sweep id (the last of duplicates: a retry's). A torn last
// line (no newline or not parseable, as a kill leaves it) is cut off the file, and *torn_line
// says which it was; a bad line before the last throws InputError naming file:line.
std::map<std::string, CompletedTrial> ReadCompletedTrials(const std::filesystem::path& file,
                                                          int* torn_line = nullptr);

class ResultsAppender {
 public:
  // Opens for appending (creating it); throws InputError when it cannot.
  explicit ResultsAppender(const std::filesystem::path& file);
  ~ResultsAppender();
  ResultsAppender(const ResultsAppender&) = delete;
  ResultsAppender& operator=(const ResultsAppender&) = delete;
  // Appends one line (a newline is added) and syncs it to disk. Thread-safe.
  void Append(const std::string& line);

 private:
  std::string file_;
  int fd_ = -1;
  std::mutex mutex_;
};

}  // namespace ihm::sweep
