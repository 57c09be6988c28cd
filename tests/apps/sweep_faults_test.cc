// A sweep under faults from outside its trials: a worker that crashes or is killed, a trial that
// runs past the per-trial time limit. Each is a result with its cause, and the sweep goes on.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/cli_runner.h"

namespace {

namespace fs = std::filesystem;

using ihm::testing::CountLines;
using ihm::testing::ReadAll;
using ihm::testing::Result;
using ihm::testing::RunIhmbench;

// Sends `signal` to a worker of the sweep started in the background as $S, once the worker is
// inside a trial: one that has the trial's log open (kept logs are written while the trial runs).
std::string SignalAWorkerInsideATrial(const std::string& signal) {
  return "while kill -0 $S 2>/dev/null; do for p in $(pgrep -P $S); do "
         "if ls -l /proc/$p/fd 2>/dev/null | grep -q 'logs/[^/]*[.]jsonl[.]gz[.]tmp$'; then kill "
         "-" +
         signal +
         " $p; break 2; fi; "
         "done; sleep 0.002; done; wait $S";
}

TEST(SweepFaults, ATrialWhoseWorkerCrashesIsAnErrorAndTheSweepGoesOn) {
  const fs::path dir = fs::temp_directory_path() / "ihm_sweep_crash";
  fs::remove_all(dir);
  const Result r =
      RunIhmbench("sweep tests/data/suites/small.json --out '" + dir.string() +
                  "' --logs --jobs 2 >/dev/null 2>&1 & S=$!; " + SignalAWorkerInsideATrial("SEGV"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const std::string results = ReadAll(dir / "results.jsonl");
  EXPECT_EQ(CountLines(results), 8);
  EXPECT_NE(
      results.find("the worker process died (signal 11, Segmentation fault) running this trial"),
      std::string::npos)
      << results.substr(0, 2000);
  EXPECT_NE(results.find("\"worker_deaths\":1"), std::string::npos);
}

// Killed from outside (as the kernel's OOM killer does), the trial is an error the next resume
// runs once more; its record then replaces the error's.
TEST(SweepFaults, ATrialWhoseWorkerWasKilledRunsOnceMoreOnResume) {
  const fs::path dir = fs::temp_directory_path() / "ihm_sweep_killed_worker";
  fs::remove_all(dir);
  Result r =
      RunIhmbench("sweep tests/data/suites/small.json --out '" + dir.string() +
                  "' --logs --jobs 2 >/dev/null 2>&1 & S=$!; " + SignalAWorkerInsideATrial("KILL"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_NE(ReadAll(dir / "results.jsonl").find("signal 9"), std::string::npos);
  r = RunIhmbench("sweep --resume '" + dir.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("8 trials (7 already done, 1 run"), std::string::npos) << r.out;
  const std::string results = ReadAll(dir / "results.jsonl");
  EXPECT_EQ(CountLines(results), 8);
  EXPECT_EQ(results.find("the worker process died"), std::string::npos) << results.substr(0, 2000);
  EXPECT_EQ(CountLines(ReadAll(dir / "trials.jsonl")), 9);  // the error stays in the history
  // Nothing is left to retry: a second resume runs nothing.
  r = RunIhmbench("sweep --resume '" + dir.string() + "'");
  EXPECT_NE(r.out.find("(8 already done, 0 run"), std::string::npos) << r.out;
}

TEST(SweepFaults, ATrialPastTheTimeLimitIsStoppedAsAnErrorAndTheOthersRun) {
  const fs::path dir = fs::temp_directory_path() / "ihm_sweep_time_limit";
  fs::remove_all(dir);
  // Every trial of the small suite simulates over 10 s: none finishes in 20 ms of wall-clock time.
  Result r = RunIhmbench("sweep tests/data/suites/small.json --out '" + dir.string() +
                         "' --jobs 2 --trial-limit-s 0.02");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("8 trials (0 already done, 8 run: 8 error)"), std::string::npos) << r.out;
  const std::string results = ReadAll(dir / "results.jsonl");
  EXPECT_EQ(CountLines(results), 8);
  EXPECT_NE(results.find("stopped: it ran past the sweep's limit of 0.02 s per trial"),
            std::string::npos)
      << results.substr(0, 2000);
  EXPECT_NE(ReadAll(dir / "manifest.json").find("\"trial_limit_s\": 0.02"), std::string::npos);
  // Not retried: the trial would run as long again.
  r = RunIhmbench("sweep --resume '" + dir.string() + "'");
  EXPECT_NE(r.out.find("(8 already done, 0 run"), std::string::npos) << r.out;
}

}  // namespace
