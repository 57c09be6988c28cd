// The sweep as a user runs it: deterministic whatever its jobs, kills and shards; variations,
// kept logs, an engine for every scene; one writer per folder.
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/cli_runner.h"

namespace {

namespace fs = std::filesystem;

const fs::path kRoot = IHM_SOURCE_ROOT;

using ihm::testing::CountLines;
using ihm::testing::ExpectBadInput;
using ihm::testing::ReadAll;
using ihm::testing::Replace;
using ihm::testing::Result;
using ihm::testing::RunIhmbench;

fs::path BrokenDir() { return ihm::testing::FreshDir("ihm_sweep_cli_broken"); }

// A sweep of the small test suite (8 trials: 3 gelatin-box tasks and a cracker box too wide for
// the YuMi, 2 trials each) into a fresh folder.
Result Sweep(const fs::path& out, const std::string& flags = "") {
  fs::remove_all(out);
  return RunIhmbench("sweep tests/data/suites/small.json --out '" + out.string() + "' " + flags);
}

int IdsIn(const fs::path& trials, std::set<std::string>* ids) {
  std::ifstream in(trials);
  int lines = 0;
  for (std::string line; std::getline(in, line); ++lines) {
    const auto at = line.find("\"sweep\":{\"id\":\"");
    if (at != std::string::npos) ids->insert(line.substr(at + 15, 16));
  }
  return lines;
}

// A sweep folder has one writer: a resume while the sweep still runs is refused (exit 2, one
// line) once the running sweep (14 s here) has held the folder's lock for 3 s; no trial runs twice.
TEST(SweepCli, ASecondWriterOfASweepFolderIsRefused) {
  const fs::path dir = fs::temp_directory_path() / "ihm_cli_sweep_lock";
  fs::remove_all(dir);
  const fs::path err = dir.string() + ".err";
  const Result second = RunIhmbench(
      "sweep scenes/suites/demo.json --trials 2 --jobs 2 --out '" + dir.string() +
      "' >/dev/null 2>&1 & S=$!; "
      "until [ -f '" +
      (dir / "manifest.json").string() + "' ] || ! kill -0 $S 2>/dev/null; do sleep 0.01; done; '" +
      (fs::path(IHM_BINARY_DIR) / "ihmbench").string() + "' sweep --resume '" + dir.string() +
      "' 2>'" + err.string() + "'; R=$?; wait $S; exit $R");
  EXPECT_EQ(second.exit_code, 2);
  const std::string message = ReadAll(err);
  EXPECT_EQ(CountLines(message), 1) << message;
  EXPECT_NE(message.find("another sweep (process "), std::string::npos) << message;
  EXPECT_NE(message.find(") is writing this folder"), std::string::npos) << message;
  std::set<std::string> ids;
  EXPECT_EQ(IdsIn(dir / "trials.jsonl", &ids), 228);  // 114 task-scene-strategy cells, twice
  EXPECT_EQ(ids.size(), 228u);
}

TEST(SweepCli, ASweepIsTheSameWhateverItsJobsKillsAndShards) {
  const fs::path base = fs::temp_directory_path() / "ihm_cli_sweep";
  Result r = Sweep(base / "one", "--jobs 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("8 trials (0 already done, 8 run: 4 success, 2 discarded, 2 error)"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.err.find("sweep: 8/8 trials"), std::string::npos)
      << r.err;  // plain progress lines off a terminal
  EXPECT_EQ(CountLines(ReadAll(base / "one" / "results.jsonl")), 8);
  // The cracker box is wider than the YuMi opens: that trial is an error with its reason, the rest
  // ran.
  const std::string results = ReadAll(base / "one" / "results.jsonl");
  EXPECT_NE(results.find("\"outcome\":\"error\",\"cause\":\""), std::string::npos);
  EXPECT_NE(results.find("opens to"), std::string::npos);

  r = Sweep(base / "two", "--jobs 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = RunIhmbench("compare '" + (base / "one" / "results.jsonl").string() + "' '" +
                  (base / "two" / "results.jsonl").string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.out;

  // Killed (SIGKILL) at three moments, then resumed: the same results, no trial twice. The
  // moments are counted in records, not seconds (the whole sweep takes half a second): when
  // its manifest is written, after 3 records, after 6.
  for (const int after : {0, 3, 6}) {
    const fs::path dir = base / ("killed-" + std::to_string(after));
    fs::remove_all(dir);
    const std::string records =
        "$(cat '" + (dir / "trials.jsonl").string() + "' 2>/dev/null | wc -l)";
    RunIhmbench("sweep tests/data/suites/small.json --out '" + dir.string() +
                "' --jobs 2 >/dev/null 2>&1 & S=$!; "
                "until [ -f '" +
                (dir / "manifest.json").string() + "' ] && [ " + records + " -ge " +
                std::to_string(after) +
                " ] || "
                "! kill -0 $S 2>/dev/null; do sleep 0.001; done; kill -9 $S 2>/dev/null; wait");
    ASSERT_TRUE(fs::exists(dir / "manifest.json")) << after;
    // Killed before the end, but for the last moment, which may come as the sweep finishes.
    if (after < 6) {
      EXPECT_LT(CountLines(ReadAll(dir / "trials.jsonl")), 8) << after;
    }
    r = RunIhmbench("sweep --resume '" + dir.string() + "' --jobs 2");
    ASSERT_EQ(r.exit_code, 0) << after << ": " << r.err;
    std::set<std::string> ids;
    EXPECT_EQ(IdsIn(dir / "trials.jsonl", &ids), 8) << after;
    EXPECT_EQ(ids.size(), 8u) << after;
    r = RunIhmbench("compare '" + (base / "one" / "results.jsonl").string() + "' '" +
                    (dir / "results.jsonl").string() + "'");
    EXPECT_EQ(r.exit_code, 0) << after << ": " << r.out;
  }

  // A torn last line (a kill in the middle of a write) is cut off and its trial run again.
  const fs::path torn = base / "torn";
  fs::remove_all(torn);
  fs::create_directories(torn);
  fs::copy_file(base / "one" / "manifest.json", torn / "manifest.json");
  const std::string all = ReadAll(base / "one" / "trials.jsonl");
  const std::size_t third = all.find('\n', all.find('\n', all.find('\n') + 1) + 1);
  std::ofstream(torn / "trials.jsonl") << all.substr(0, third + 1) << all.substr(third + 1, 100);
  r = RunIhmbench("sweep --resume '" + torn.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("trials.jsonl:4: the last line was torn"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(3 already done, 5 run"), std::string::npos) << r.out;
  r = RunIhmbench("compare '" + (base / "one" / "results.jsonl").string() + "' '" +
                  (torn / "results.jsonl").string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.out;

  // Three shards, merged in any order, are the unsharded sweep.
  std::string shards;
  for (int k = 0; k < 3; ++k) {
    const fs::path dir = base / ("shard-" + std::to_string(k));
    r = Sweep(dir, "--shard " + std::to_string(k) + "/3");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    shards = "'" + dir.string() + "' " + shards;
  }
  fs::remove_all(base / "merged");  // a merge writes only into a new or empty folder
  r = RunIhmbench("merge " + shards + "--out '" + (base / "merged").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(ReadAll(base / "merged" / "results.jsonl").size() > 0, true);
  r = RunIhmbench("compare '" + (base / "one" / "results.jsonl").string() + "' '" +
                  (base / "merged" / "results.jsonl").string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  // A missing shard, a shard of another sweep: refused with one line.
  r = RunIhmbench("merge '" + (base / "shard-0").string() + "' '" + (base / "shard-2").string() +
                  "' --out '" + (base / "bad").string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("missing shard(s) 1 of the 3"), std::string::npos) << r.err;
  r = RunIhmbench("merge '" + (base / "shard-0").string() + "' '" + (base / "one").string() +
                  "' --out '" + (base / "bad").string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(CountLines(r.err), 1) << r.err;
}

TEST(SweepCli, SweepVariationsLogsAndBadInput) {
  const fs::path base = fs::temp_directory_path() / "ihm_cli_sweep_vary";
  Result r = Sweep(base / "vary", "--trials 1 --vary friction=0.3:0.7:3 --logs --jobs 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("12 trials"), std::string::npos) << r.out;  // 4 tasks × 3 frictions
  const std::string results = ReadAll(base / "vary" / "results.jsonl");
  EXPECT_NE(results.find("\"vary\":{\"friction\":0.3}"), std::string::npos);
  EXPECT_NE(results.find("\"vary\":{\"friction\":0.5}"), std::string::npos);
  EXPECT_NE(results.find("\"vary\":{\"friction\":0.7}"), std::string::npos);
  // Kept logs are gzip files that check and render read.
  int logs = 0;
  fs::path a_log;
  for (const auto& e : fs::directory_iterator(base / "vary" / "logs")) {
    ++logs;
    a_log = e.path();
  }
  EXPECT_EQ(logs, 9);  // the cracker box's trials never started a log
  r = RunIhmbench("check '" + a_log.string() + "'");
  EXPECT_NE(r.exit_code, 2) << r.err;

  const fs::path dir = BrokenDir();
  std::ofstream(dir / "bad.json")
      << "{\"format\": \"ihmbench.suite/1\", \"name\": \"x\", \"entries\": []}";
  std::ofstream(dir / "nomatch.json")
      << "{\"format\": \"ihmbench.suite/1\", \"name\": \"x\", \"entries\": "
         "[{\"tasks\": [\"nothing/*\"], \"scene\": \"" +
             (kRoot / "scenes" / "open_air.json").string() + "\", \"strategies\": [\"hold\"]}]}";
  std::ofstream(dir / "strategy.json")
      << "{\"format\": \"ihmbench.suite/1\", \"name\": \"x\", \"entries\": "
         "[{\"tasks\": [\"paper/*\"], \"scene\": \"" +
             (kRoot / "scenes" / "open_air.json").string() + "\", \"strategies\": [\"juggle\"]}]}";
  const std::string out = " --out '" + (dir / "out").string() + "'";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"sweep '" + (dir / "bad.json").string() + "'" + out,
       "field 'entries': a suite needs at least one entry"},
      {"sweep '" + (dir / "nomatch.json").string() + "'" + out,
       "field 'entries[0].tasks[0]': \"nothing/*\" matches no task"},
      {"sweep '" + (dir / "strategy.json").string() + "'" + out, "juggle"},
      {"sweep tests/data/suites/small.json --vary grip=1:2:3" + out,
       "--vary: unknown key \"grip\""},
      {"sweep tests/data/suites/small.json --vary friction=0.1:x:3" + out, "\"x\" is not a number"},
      {"sweep tests/data/suites/small.json --shard 3/3" + out,
       "--shard: expected K/N with 0 <= K < N"},
      {"sweep tests/data/suites/small.json --strategies pivot" + out,
       "--strategies: \"pivot\" is in no entry"},
      {"sweep --resume '" + (dir / "nowhere").string() + "'", "holds no sweep"},
      {"sweep tests/data/suites/small.json --out '" + (base / "vary").string() + "'",
       "already holds a sweep"},
  };
  for (const auto& [args, expected] : cases) {
    r = RunIhmbench(args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
    EXPECT_EQ(CountLines(r.err), 1) << args << ": " << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << args << ": " << r.err;
  }
  // An input that changed since the sweep began: resume refuses.
  const fs::path changed = base / "changed";
  fs::remove_all(changed);
  fs::create_directories(changed);
  fs::copy_file(kRoot / "tests" / "data" / "suites" / "small.json", changed / "suite.json");
  std::string suite = ReadAll(changed / "suite.json");
  for (std::size_t at; (at = suite.find("../../../scenes")) != std::string::npos;) {
    suite.replace(at, 15, (kRoot / "scenes").string());
  }
  std::ofstream(changed / "suite.json") << suite;
  r = RunIhmbench("sweep '" + (changed / "suite.json").string() + "' --out '" +
                  (changed / "out").string() + "' --trials 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ofstream(changed / "suite.json") << Replace(suite, "\"seed\": 3", "\"seed\": 4");
  r = RunIhmbench("sweep --resume '" + (changed / "out").string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("changed since the sweep began"), std::string::npos) << r.err;
}

TEST(SweepCli, SweepsInTheEngineNamedAndKeepsItOnResume) {
  const fs::path dir = BrokenDir();
  std::ofstream(dir / "suite.json")
      << R"({"format": "ihmbench.suite/1", "name": "planar-few", "trials": 2, "seed": 0,
    "entries": [{"tasks": ["planar/009_gelatin_box/pivot-30"], "scene": ")"
      << (kRoot / "scenes" / "open_air.json").string() << R"(", "strategies": ["pivot"]}]})";
  const std::string out = (dir / "sweep").string();
  Result r = RunIhmbench("sweep '" + (dir / "suite.json").string() + "' --engine box2d --out '" +
                         out + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string results = ReadAll(dir / "sweep" / "results.jsonl");
  EXPECT_EQ(CountLines(results), 2);
  EXPECT_NE(results.find("\"engine\":\"box2d\""), std::string::npos) << results;
  EXPECT_EQ(results.find("\"engine\":\"bullet\""), std::string::npos);
  EXPECT_NE(ReadAll(dir / "sweep" / "manifest.json").find("\"engine\": \"box2d\""),
            std::string::npos);
  // Resumed, it finds everything done in the engine it was begun in.
  r = RunIhmbench("sweep --resume '" + out + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("2 already done, 0 run"), std::string::npos) << r.out;
  ExpectBadInput("sweep '" + (dir / "suite.json").string() + "' --engine ode --out '" +
                     (dir / "other").string() + "'",
                 "--engine");
}

}  // namespace
