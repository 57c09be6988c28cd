#include "core/trial.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/expect_input_error.h"

namespace ihm {
namespace {

namespace fs = std::filesystem;
using testing::InputErrorOf;

const fs::path kExample =
    fs::path(IHM_SOURCE_ROOT) / "tests" / "data" / "formats" / "trial.example.json";

std::string ExampleAsOneLine() {
  std::ifstream in(kExample);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (char& c : text) {
    if (c == '\n') c = ' ';
  }
  return text;
}

TEST(Trial, ReadsTheNormativeExample) {
  const TrialRecord r = ParseTrialLine(ExampleAsOneLine(), "example");
  EXPECT_EQ(r.task, "paper/level3/009_gelatin_box-task2");
  EXPECT_EQ(r.strategy_name, "pivot");
  EXPECT_EQ(*r.seed, 7);
  EXPECT_EQ(*r.trial, 0);
  EXPECT_FALSE(*r.setup.discarded);
  EXPECT_DOUBLE_EQ(*r.setup.errors->err_or_pct, 0.85);
  ASSERT_EQ(r.reached->contacts.size(), 2u);
  EXPECT_EQ(*r.reached->contacts[0].mesh, fs::path("grippers/yumi_finger.stl"));
  EXPECT_TRUE(r.reached->contacts[0].X_OL.has_value());
  EXPECT_EQ(r.reached->contacts[1].points_O.size(), 1u);
  EXPECT_EQ(*r.outcome, Outcome::kSuccess);
  EXPECT_DOUBLE_EQ(*r.metrics->g_min_m, 0.0000648);
  EXPECT_EQ(r.metrics->geodesic, "heat");
}

TEST(Trial, RoundTripsAndKeepsTheExampleFieldOrder) {
  const TrialRecord r = ParseTrialLine(ExampleAsOneLine(), "example");
  const std::string line = TrialToJsonLine(r);
  EXPECT_EQ(line.find('\n'), std::string::npos);
  EXPECT_EQ(TrialToJsonLine(ParseTrialLine(line, "again")), line);
  const char* order[] = {"\"format\"",  "\"task\"",  "\"scene\"",   "\"strategy\"",
                         "\"engine\"",  "\"seed\"",  "\"trial\"",   "\"setup\"",
                         "\"reached\"", "\"times\"", "\"outcome\"", "\"violations\"",
                         "\"metrics\""};
  for (std::size_t i = 1; i < std::size(order); ++i) {
    EXPECT_LT(line.find(order[i - 1]), line.find(order[i])) << order[i];
  }
}

// What a real-robot user writes by hand: poses and points, no simulator fields.
TEST(Trial, AcceptsAHandWrittenRealRobotRecord) {
  const std::string line = R"({"format": "ihmbench.trial/1", "task": "paper/level1/013_apple-i1-d1",
    "setup": {"hand_pose": {"position": [0.056, 0.044, 0.052], "orientation_wxyz": [1, 0, 0, 0]}},
    "reached": {"hand_pose": {"position": [0.1, 0.045, 0.016], "orientation_wxyz": [0.9817, -0.0398, 0.1810, -0.0429]}},
    "times": {"plan_s": 0.5, "exec_s": 1.67}})";
  const TrialRecord r = ParseTrialLine(line, "robot.jsonl:1");
  EXPECT_TRUE(r.setup.X_OH.has_value());
  EXPECT_FALSE(r.outcome.has_value());
  EXPECT_FALSE(r.metrics.has_value());
  EXPECT_TRUE(r.reached->contacts.empty());
  EXPECT_DOUBLE_EQ(*r.times.exec_s, 1.67);
}

TEST(Trial, UnknownFieldsAndNullMetricsSurviveARewrite) {
  const std::string line = R"({"format": "ihmbench.trial/1", "task": "t", "lab": {"robot": "yumi"},
    "metrics": {"err_pos_m": 0.01, "err_pos_pct": null, "err_or_pct": 2.0, "g_euc_m": null,
                "g_geo_m": null, "g_min_m": null}, "notes": {"err_pos_pct": "s_d = s_i"}})";
  const TrialRecord r = ParseTrialLine(line, "x");
  EXPECT_FALSE(r.metrics->err_pos_pct.has_value());
  const std::string out = TrialToJsonLine(r);
  EXPECT_NE(out.find("\"err_pos_pct\":null"), std::string::npos) << out;
  EXPECT_NE(out.find("\"lab\":{\"robot\":\"yumi\"}"), std::string::npos) << out;
  EXPECT_NE(out.find("\"notes\":{\"err_pos_pct\":\"s_d = s_i\"}"), std::string::npos) << out;
}

// A diverged world's values cannot be written as JSON numbers: the record leaves them out (a
// metric as null), its notes say which, and it reads back (a sweep's own reader refused such
// lines for good: issue 34).
TEST(Trial, ANonFiniteValueIsLeftOutNotedAndTheRecordReadsBack) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  TrialRecord r;
  r.task = "t";
  r.setup.X_OH = Pose::FromTranslation({kNaN, 0.0, 0.0});
  r.setup.errors = PoseErrors{};
  r.setup.errors->err_pos_m = kNaN;
  r.setup.errors->g_euc_m = std::numeric_limits<double>::infinity();
  r.reached = TrialReached{};
  r.reached->X_OH = Pose::FromTranslation({0.01, 0.0, 0.0});
  r.reached->contacts.push_back(
      {"hand0/finger_left", std::nullopt, std::nullopt, {{kNaN, 0, 0}, {0.01, 0, 0}}});
  r.outcome = Outcome::kError;
  r.metrics = TrialMetrics{};
  r.metrics->err_or_pct = kNaN;
  const std::string line = TrialToJsonLine(r);
  const TrialRecord back = ParseTrialLine(line, "x");
  EXPECT_FALSE(back.setup.X_OH.has_value()) << line;
  EXPECT_FALSE(back.setup.errors->err_pos_m.has_value());
  EXPECT_FALSE(back.setup.errors->g_euc_m.has_value());
  EXPECT_FALSE(back.metrics->err_or_pct.has_value());
  ASSERT_TRUE(back.reached && back.reached->X_OH);
  ASSERT_EQ(back.reached->contacts.size(), 1u);
  EXPECT_EQ(back.reached->contacts[0].points_O.size(), 1u);  // the finite point of the two
  for (const char* field : {"setup.hand_pose", "setup.errors.err_pos_m", "setup.errors.g_euc_m",
                            "metrics.err_or_pct"}) {
    ASSERT_TRUE(back.notes.count(field)) << field << " in " << line;
    EXPECT_NE(back.notes.at(field).find("not finite"), std::string::npos);
  }
}

// Whatever a trial leaves behind (diverged numbers, huge ones, no parts, odd bytes in a cause),
// the writer's line reads back, and what it reads rewrites to a line that reads back the same: a
// sweep never writes a record its own reader refuses (issue 34). 3000 random records from a fixed
// seed. Numbers compare within 1e-12 (relative): the reader normalises quaternions again.
bool Same(const nlohmann::json& a, const nlohmann::json& b) {
  if (a.is_number() && b.is_number()) {
    const double x = a.get<double>(), y = b.get<double>();
    return std::abs(x - y) <= 1e-12 * std::max({1.0, std::abs(x), std::abs(y)});
  }
  if (a.type() != b.type() || a.size() != b.size()) return false;
  if (a.is_object()) {
    for (auto it = a.begin(); it != a.end(); ++it) {
      if (!b.contains(it.key()) || !Same(*it, b.at(it.key()))) return false;
    }
    return true;
  }
  if (a.is_array()) {
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (!Same(a[i], b[i])) return false;
    }
    return true;
  }
  return a == b;
}

TEST(Trial, EveryRecordTheWriterWritesReadsBack) {
  std::mt19937 random(34);
  auto chance = [&](double p) {
    return std::uniform_real_distribution<double>(0.0, 1.0)(random) < p;
  };
  auto number = [&]() -> double {
    switch (random() % 8) {
      case 0:
        return std::numeric_limits<double>::quiet_NaN();
      case 1:
        return chance(0.5) ? std::numeric_limits<double>::infinity()
                           : -std::numeric_limits<double>::infinity();
      case 2:
        return std::ldexp(1.0, static_cast<int>(random() % 2000) - 1000);
      case 3:
        return -0.0;
      case 4:
        return std::numeric_limits<double>::denorm_min();
      default:
        return std::normal_distribution<double>(0.0, 1.0)(random);
    }
  };
  auto text = [&] {
    static const std::vector<std::string> pieces = {
        "", "a", " ", "\"", "\\", "\n", "\t", "\x01", "é", "→", "\xff", "\xc3", "\xe2\x82"};
    std::string out;
    for (int n = static_cast<int>(random() % 6); n > 0; --n)
      out += pieces[random() % pieces.size()];
    return out;
  };
  auto pose = [&] {
    Eigen::Quaterniond q(number(), number(), number(), number());
    if (chance(0.7)) q = Eigen::Quaterniond::UnitRandom();
    return Pose(Eigen::Vector3d(number(), number(), number()), q);
  };
  auto contacts = [&] {
    std::vector<LinkContact> out(random() % 3);
    for (LinkContact& c : out) {
      c.link = "hand0/" + text();  // a link has a name
      if (chance(0.3)) c.mesh = "m" + text();
      if (chance(0.5)) c.X_OL = pose();
      for (int n = static_cast<int>(random() % 3); n > 0; --n)
        c.points_O.push_back({number(), number(), number()});
    }
    return out;
  };
  auto errors = [&] {
    PoseErrors e;
    for (std::optional<double>* v :
         {&e.err_pos_m, &e.err_pos_pct, &e.err_or_pct, &e.g_euc_m, &e.g_geo_m}) {
      if (chance(0.6)) *v = number();
    }
    return e;
  };
  for (int i = 0; i < 3000; ++i) {
    TrialRecord r;
    r.task = "t" + text();  // the one field a record needs
    r.scene = text();
    r.strategy_name = text();
    if (chance(0.5)) r.strategy_params = {{"x", number()}, {"s", text()}};
    r.engine = text();
    if (chance(0.5)) r.limits = chance(0.5) ? "hardware" : "none";
    if (chance(0.5)) r.seed = static_cast<long long>(random()) * (chance(0.5) ? 1 : -1);
    if (chance(0.5)) r.trial = static_cast<int>(random() % 100000);
    if (chance(0.6)) r.setup.X_OH = pose();
    r.setup.contacts = contacts();
    if (chance(0.5)) r.setup.errors = errors();
    if (chance(0.5)) r.setup.discarded = chance(0.5);
    if (chance(0.6))
      r.reached =
          TrialReached{chance(0.7) ? std::optional<Pose>(pose()) : std::nullopt, contacts()};
    for (std::optional<double>* v : {&r.times.plan_s, &r.times.exec_s, &r.times.offline_s}) {
      if (chance(0.5)) *v = std::abs(number());  // clocks do not run back
    }
    if (chance(0.8)) r.outcome = static_cast<Outcome>(random() % 6);
    r.cause = text();
    for (int n = static_cast<int>(random() % 3); n > 0; --n)
      r.violations.push_back({"R-" + text(), number(), text()});
    if (chance(0.6)) {
      r.metrics = TrialMetrics{};
      for (std::optional<double>* v :
           {&r.metrics->err_pos_m, &r.metrics->err_pos_pct, &r.metrics->err_or_pct,
            &r.metrics->g_euc_m, &r.metrics->g_geo_m, &r.metrics->g_min_m}) {
        if (chance(0.6)) *v = number();
      }
      if (chance(0.5)) r.metrics->geodesic = chance(0.5) ? "exact" : "heat";
    }
    if (chance(0.3)) r.notes[text()] = text();
    if (chance(0.3)) r.extra["sweep"] = {{"id", text()}, {"index", random() % 1000}};
    std::string line;
    ASSERT_NO_THROW(line = TrialToJsonLine(r)) << "record " << i;
    TrialRecord back;
    ASSERT_NO_THROW(back = ParseTrialLine(line, "random")) << "record " << i << ": " << line;
    const std::string rewritten = TrialToJsonLine(back);
    const std::string again = TrialToJsonLine(ParseTrialLine(rewritten, "random"));
    EXPECT_TRUE(Same(nlohmann::json::parse(rewritten), nlohmann::json::parse(line)))
        << "record " << i << "\n"
        << line << "\n"
        << rewritten;
    EXPECT_TRUE(Same(nlohmann::json::parse(again), nlohmann::json::parse(rewritten)))
        << "record " << i << "\n"
        << rewritten << "\n"
        << again;
  }
}

TEST(Trial, FileReaderNamesTheLine) {
  const fs::path file = fs::temp_directory_path() / "ihm_trials_test.jsonl";
  std::ofstream(file) << ExampleAsOneLine() << "\n\n"
                      << R"({"format": "ihmbench.trial/1", "task": "t", "outcome": "won"})"
                      << "\n";
  const std::string message = InputErrorOf([&] { ReadTrials(file); });
  EXPECT_NE(message.find("ihm_trials_test.jsonl:3: field 'outcome': unknown outcome \"won\""),
            std::string::npos)
      << message;

  std::ofstream(file) << ExampleAsOneLine() << "\n" << ExampleAsOneLine() << "\n";
  const auto records = ReadTrials(file);
  ASSERT_EQ(records.size(), 2u);
  WriteTrials(records, file);
  EXPECT_EQ(ReadTrials(file).size(), 2u);
}

struct Case {
  const char* line;
  const char* expected;
};

class TrialMalformed : public ::testing::TestWithParam<Case> {};

TEST_P(TrialMalformed, IsRejected) {
  const std::string message = InputErrorOf([&] { ParseTrialLine(GetParam().line, "r.jsonl:1"); });
  EXPECT_NE(message.find(GetParam().expected), std::string::npos) << message;
}

INSTANTIATE_TEST_SUITE_P(
    AllCases, TrialMalformed,
    ::testing::Values(
        Case{R"({"format": "ihmbench.trial/2", "task": "t"})",
             "field 'format': unsupported version \"2\""},
        Case{R"({"format": "ihmbench.trial/1"})", "field 'task': missing"},
        Case{R"({"format": "ihmbench.trial/1", "task": "t", "times": {"exec_s": -1}})",
             "field 'times.exec_s': must be >= 0"},
        Case{
            R"({"format": "ihmbench.trial/1", "task": "t", "reached": {"contacts": [{"link": "f"}]}})",
            "field 'reached.contacts[0]': a contact needs a \"mesh\" or \"points\""},
        Case{
            R"({"format": "ihmbench.trial/1", "task": "t", "reached": {"contacts": [{"link": "f", "mesh": "f.stl"}]}})",
            "needs its \"pose_in_object\""},
        Case{
            R"({"format": "ihmbench.trial/1", "task": "t", "setup": {"hand_pose": {"position": [0, 0, "x"], "orientation_wxyz": [1, 0, 0, 0]}}})",
            "field 'setup.hand_pose.position[2]': expected a number, got \"x\""},
        Case{R"({"format": "ihmbench.trial/1", "task": "t", "metrics": {"geodesic": "magic"}})",
             "field 'metrics.geodesic': unknown geodesic method"},
        Case{R"({"format": "ihmbench.trial/1", "task": "t", )", "not valid JSON"}));

}  // namespace
}  // namespace ihm
