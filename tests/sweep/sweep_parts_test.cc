// The sweep's parts on their own: --vary and --shard parsing, the outcome tally, and how
// trials.jsonl is read back (a torn last line cut off, a retried trial's last record kept).
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "core/trial.h"
#include "sweep/results_file.h"
#include "sweep/sweep_plan.h"
#include "sweep/sweep_runner.h"
#include "tests/support/expect_input_error.h"

namespace ihm::sweep {
namespace {

namespace fs = std::filesystem;
using testing::InputErrorOf;

TEST(SweepParts, VariationsAreRangesOrValuesWithinTheirDomain) {
  const Variation range = ParseVariation("friction=0.2:0.6:3");
  EXPECT_EQ(range.key, "friction");
  ASSERT_EQ(range.values.size(), 3u);
  EXPECT_DOUBLE_EQ(range.values[1], 0.4);
  EXPECT_EQ(ParseVariation("params.reorient_s=2").values, std::vector<double>{2.0});
  const std::pair<const char*, const char*> bad[] = {
      {"friction", "expected KEY=LO:HI:N"}, {"gravity=1", "unknown key"},
      {"friction=nan", "is not a number"},  {"friction=0:1:0", "from 1 to 1000"},
      {"friction=-1", "non-negative"},      {"mass_scale=0", "positive"},
      {"friction=0:1:2.5", "whole number"}, {"friction=1:2", "expected KEY=LO:HI:N"}};
  for (const auto& [text, expected] : bad) {
    EXPECT_NE(InputErrorOf([&] { ParseVariation(text); }).find(expected), std::string::npos)
        << text;
  }
}

TEST(SweepParts, ShardsAreKOfN) {
  SweepOptions options;
  ParseShard("2/5", &options);
  EXPECT_EQ(options.shard_index, 2);
  EXPECT_EQ(options.shard_count, 5);
  for (const char* text : {"5/5", "-1/2", "1/0", "1/2x", "one/two"}) {
    EXPECT_NE(InputErrorOf([&] { ParseShard(text, &options); }).find("K/N"), std::string::npos)
        << text;
  }
}

TEST(SweepParts, TheTallyCountsOutcomesApartInTheirOrder) {
  OutcomeTally tally;
  EXPECT_EQ(tally.Text(), "none");
  tally.Add(Outcome::kInfeasible);
  tally.Add(Outcome::kSuccess);
  tally.Add(Outcome::kInfeasible);
  EXPECT_EQ(tally.Text(), "1 success, 2 infeasible");
}

std::string Record(const std::string& id, Outcome outcome, int worker_deaths = 0) {
  TrialRecord r;
  r.task = "t";
  r.outcome = outcome;
  r.extra["sweep"] = {{"id", id}, {"index", 0}};
  if (worker_deaths > 0) r.extra["sweep"]["worker_deaths"] = worker_deaths;
  return TrialToJsonLine(r);
}

TEST(SweepParts, TrialsReadBackWithTheLastRecordOfARetriedTrialAndATornLineCut) {
  const fs::path file = fs::temp_directory_path() / "ihm_sweep_parts_trials.jsonl";
  const std::string died = Record("a", Outcome::kError, 1),
                    retried = Record("a", Outcome::kSuccess);
  std::ofstream(file) << died << "\n"
                      << Record("b", Outcome::kDropped) << "\n"
                      << retried << "\n"
                      << retried.substr(0, 20);
  int torn = 0;
  const auto done = ReadCompletedTrials(file, &torn);
  EXPECT_EQ(torn, 4);
  ASSERT_EQ(done.size(), 2u);
  EXPECT_EQ(done.at("a").line, retried);
  EXPECT_EQ(done.at("a").worker_deaths, 0);
  EXPECT_EQ(fs::file_size(file),
            died.size() + 1 + Record("b", Outcome::kDropped).size() + 1 + retried.size() + 1);
  // A bad line before the last is an error naming it, never cut.
  std::ofstream(file) << "{not json\n" << retried << "\n";
  EXPECT_NE(InputErrorOf([&] { ReadCompletedTrials(file); }).find(":1"), std::string::npos);
  // A record without a sweep id is not a sweep's.
  TrialRecord plain;
  plain.task = "t";
  std::ofstream(file) << TrialToJsonLine(plain) << "\n" << retried << "\n";
  EXPECT_NE(InputErrorOf([&] { ReadCompletedTrials(file); }).find("not a sweep's record"),
            std::string::npos);
}

}  // namespace
}  // namespace ihm::sweep
