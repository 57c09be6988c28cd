#include "scoring/report.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "core/trial.h"
#include "scoring/task_kind.h"
#include "scoring/trial_scorer.h"

namespace ihm::scoring {
namespace {

namespace fs = std::filesystem;

const fs::path kTasks = fs::path(IHM_SOURCE_ROOT) / "scenes" / "tasks" / "paper";
const fs::path kExample = fs::path(IHM_SOURCE_ROOT) / "data" / "examples" / "real-robot";

std::string ReadAll(const fs::path& file) {
  std::ifstream in(file);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto pos = text.find(what); pos != std::string::npos; pos = text.find(what, pos + 1)) ++n;
  return n;
}

class ReportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    for (const char* name : {"level1-013_apple-i1-d1.json", "level3-009_gelatin_box-task2.json"}) {
      Task t = ReadTask(kTasks / name);
      tasks_.emplace(t.name, t);
    }
    TrialScorer scorer;
    for (TrialRecord& r : ReadTrials(kExample / "trials.jsonl")) {
      scorer.Score(tasks_.at(r.task), &r, kExample);
      input_.trials.push_back(r);
      input_.sources.push_back("trials.jsonl");
    }
    out_ = fs::temp_directory_path() / "ihm_report_test";
    fs::remove_all(out_);
    summary_ = WriteReport(input_, tasks_, out_);
  }

  std::map<std::string, Task> tasks_;
  ReportInput input_;
  fs::path out_;
  ReportSummary summary_;
};

TEST_F(ReportTest, WritesEveryFile) {
  EXPECT_EQ(summary_.trials, 6);
  EXPECT_EQ(summary_.levels, 2);
  for (const char* f :
       {"index.html", "level1.html", "level3.html", "trials.csv", "summary-level1.csv",
        "summary-level3.csv", "boxplot-level1.svg", "boxplot-level3.svg"}) {
    EXPECT_TRUE(fs::exists(out_ / f)) << f;
  }
  // One page per level, the index linking each.
  const std::string index = ReadAll(out_ / "index.html");
  EXPECT_NE(index.find("<a href=\"level1.html\">Level I</a>"), std::string::npos) << index;
  EXPECT_NE(index.find("<a href=\"level3.html\">Level III</a>"), std::string::npos) << index;
  const std::string html = ReadAll(out_ / "level3.html");
  EXPECT_NE(html.find("Table II"), std::string::npos);
  EXPECT_NE(html.find("Table III"), std::string::npos);
  EXPECT_NE(html.find("boxplot-level3.svg"), std::string::npos);
  EXPECT_NE(html.find("href=\"index.html\""), std::string::npos);
  EXPECT_EQ(Count(ReadAll(out_ / "trials.csv"), "\n"), 7);  // header + 6 trials
}

// Medians and rates recomputed here from the records: discarded trials are left out.
TEST_F(ReportTest, SummaryMatchesAnIndependentComputation) {
  std::vector<double> err_pos_cm;
  int kept = 0, dropped = 0;
  for (const TrialRecord& r : input_.trials) {
    if (r.task.find("level3") == std::string::npos || r.setup.discarded.value_or(false)) continue;
    ++kept;
    dropped += r.outcome && *r.outcome == Outcome::kDropped;
    if (r.metrics && r.metrics->err_pos_m) err_pos_cm.push_back(*r.metrics->err_pos_m * 100);
  }
  std::sort(err_pos_cm.begin(), err_pos_cm.end());
  ASSERT_EQ(err_pos_cm.size(), 2u);
  const double median = (err_pos_cm[0] + err_pos_cm[1]) / 2;

  std::istringstream csv(ReadAll(out_ / "summary-level3.csv"));
  std::string header_line, value_line;
  std::getline(csv, header_line);
  std::getline(csv, value_line);
  auto split = [](const std::string& line) {
    std::vector<std::string> fields;
    std::stringstream in(line);
    for (std::string field; std::getline(in, field, ',');) fields.push_back(field);
    return fields;
  };
  const std::vector<std::string> names = split(header_line), values = split(value_line);
  ASSERT_EQ(names.size(), values.size());
  auto value = [&](const std::string& name) {
    return std::stod(values[std::find(names.begin(), names.end(), name) - names.begin()]);
  };
  EXPECT_EQ(value("trials"), 4);
  EXPECT_EQ(value("discarded"), 1);
  EXPECT_NEAR(value("drops_pct"), 100.0 * dropped / kept, 1e-4);
  EXPECT_NEAR(value("err_pos (cm)"), median, 1e-6);
}

// Table II and III also as CSV and LaTeX, the paper's own figures beside them: its Table II with
// Level I, its Table III for the paper objects of Level III.
TEST_F(ReportTest, PaperTablesAsCsvAndLatexBesideThePapersFigures) {
  for (const char* f : {"table2-level1.csv", "table2-level1.tex", "table3-level1.csv",
                        "table2-level3.csv", "table3-level3.csv", "table3-level3.tex"}) {
    EXPECT_TRUE(fs::exists(out_ / f)) << f;
  }
  const std::string tex = ReadAll(out_ / "table2-level1.tex");
  EXPECT_NE(tex.find("\\toprule"), std::string::npos) << tex;
  EXPECT_NE(tex.find("err\\_pos \\%"), std::string::npos) << tex;  // LaTeX's specials escaped
  EXPECT_EQ(tex.find("–"), std::string::npos) << tex;              // a missing value is "--"
  // One header, then each method's metric rows; a missing median is an empty field.
  const std::string csv = ReadAll(out_ / "table3-level3.csv");
  EXPECT_EQ(csv.rfind("method,metric,009_gelatin_box\n", 0), 0u) << csv;
  EXPECT_EQ(Count(csv, "method,metric"), 1);
  EXPECT_EQ(csv.find("–"), std::string::npos) << csv;
  const std::string level1 = ReadAll(out_ / "level1.html");
  EXPECT_NE(level1.find("The paper's Table II"), std::string::npos);
  EXPECT_NE(level1.find("relaxed-rigidity</td><td>0</td><td>1.32</td>"), std::string::npos);
  const std::string level3 = ReadAll(out_ / "level3.html");
  EXPECT_NE(level3.find("The paper's Table III"), std::string::npos);
  EXPECT_NE(level3.find("<td>err_or %</td><td>0.016</td>"), std::string::npos);  // gelatin box
}

// Ten infeasible trials whose reasons differ only in a number are one cause, counted ten times,
// not ten causes side by side.
TEST_F(ReportTest, CausesThatDifferOnlyInTheirNumbersAreCountedTogether) {
  ReportInput input = input_;
  const TrialRecord& base =
      *std::find_if(input_.trials.begin(), input_.trials.end(), [](const TrialRecord& r) {
        return r.task.find("level3") != std::string::npos && !r.setup.discarded.value_or(false);
      });
  for (int i = 0; i < 10; ++i) {
    TrialRecord t = base;
    t.strategy_name = "toss";
    t.trial = i;
    t.outcome = Outcome::kInfeasible;
    t.cause = "the regrasp needs 1.2" + std::to_string(10 + i) + " s in flight";
    t.metrics.reset();
    input.trials.push_back(t);
    input.sources.push_back("synthetic");
  }
  TrialRecord other = base;
  other.strategy_name = "toss";
  other.outcome = Outcome::kInfeasible;
  other.cause = "the scene has no table";
  input.trials.push_back(other);
  input.sources.push_back("synthetic");
  const fs::path out = fs::temp_directory_path() / "ihm_report_causes_test";
  fs::remove_all(out);
  WriteReport(input, tasks_, out);
  const std::string html = ReadAll(out / "level3.html");
  EXPECT_EQ(Count(html, "10 infeasible (the regrasp needs 1.210 s in flight)"), 1) << html;
  EXPECT_EQ(Count(html, "needs 1.211 s"), 0);
  EXPECT_EQ(Count(html, "1 infeasible (the scene has no table)"), 1);
}

// Kinds come from the change H_i⁻¹ · H_d, so a hand-written task is classified like the suite's.
TEST(TaskKind, ReadsTheChangeFromTheHandPoses) {
  const fs::path suite = fs::path(IHM_SOURCE_ROOT) / "scenes" / "tasks" / "primitives";
  EXPECT_EQ(KindOf(ReadTask(suite / "009_gelatin_box-pivot-30.json")).label, "pivot 30°");
  EXPECT_EQ(KindOf(ReadTask(suite / "033_spatula-pivot-90.json")).label, "pivot 90°");
  EXPECT_EQ(KindOf(ReadTask(suite / "003_cracker_box-slide-0.04.json")).label, "slide");
  EXPECT_EQ(KindOf(ReadTask(suite / "003_cracker_box-flip-180.json")).label, "flip 180°");
  EXPECT_EQ(KindOf(ReadTask(kTasks / "level3-009_gelatin_box-task2.json")).label,
            "paper Level III");
  EXPECT_EQ(KindOf(ReadTask(kTasks / "level2-009_gelatin_box-task2.json")).label, "paper Level II");
  const fs::path adapted =
      fs::path(IHM_SOURCE_ROOT) / "scenes" / "tasks" / "adapted" / "yumi_smart_gripper";
  EXPECT_EQ(KindOf(ReadTask(adapted / "level2-009_gelatin_box-i2-d3.json")).label, "to a region");
  Task task = ReadTask(suite / "009_gelatin_box-pivot-30.json");
  task.name = "mine/turn";
  task.desired.X_OH =
      *task.initial.X_OH * Pose(Eigen::Vector3d::Zero(), Eigen::Quaterniond(Eigen::AngleAxisd(
                                                             -0.7854, Eigen::Vector3d::UnitZ())));
  EXPECT_EQ(KindOf(task).label, "pivot 45°");
  task.desired.X_OH = *task.initial.X_OH * Pose::FromTranslation({0.0, 0.03, 0.0});
  EXPECT_EQ(KindOf(task).label, "slide");
  task.desired.X_OH =
      *task.initial.X_OH * Pose(Eigen::Vector3d::Zero(), Eigen::Quaterniond(Eigen::AngleAxisd(
                                                             M_PI / 2, Eigen::Vector3d::UnitX())));
  EXPECT_EQ(KindOf(task).label, "flip 90°");
  EXPECT_LT(KindOf(ReadTask(suite / "009_gelatin_box-pivot-30.json")).order,
            KindOf(ReadTask(suite / "003_cracker_box-slide-0.04.json")).order);
}

// The strategies × task kinds table: per method and kind, successes of the attempted trials,
// counted here from the records.
TEST_F(ReportTest, KindsTableCountsSuccessesOfTheAttempted) {
  const std::string kinds = ReadAll(out_ / "kinds.md");
  ASSERT_NE(kinds.find("| strategy | paper Level I | paper Level III | median plan / execution |"),
            std::string::npos)
      << kinds;
  std::map<std::string, std::pair<int, int>> counts;  // level → (succeeded, attempted)
  std::string method;
  for (const TrialRecord& r : input_.trials) {
    method = r.strategy_name.empty() ? "(unnamed)" : r.strategy_name;
    const std::string level = r.task.find("level3") != std::string::npos ? "III" : "I";
    if (r.outcome && *r.outcome == Outcome::kInfeasible) continue;
    ++counts[level].second;
    const bool discarded =
        r.setup.discarded.value_or(false) || (r.outcome && *r.outcome == Outcome::kDiscarded);
    counts[level].first += !discarded && (!r.outcome || *r.outcome == Outcome::kSuccess);
  }
  for (const auto& [level, c] : counts) {
    const std::string cell = std::to_string(c.first) + "/" + std::to_string(c.second) + " · ";
    EXPECT_NE(kinds.find(cell), std::string::npos) << level << ": " << cell << " in\n" << kinds;
  }
  EXPECT_NE(ReadAll(out_ / "index.html").find("Strategies × task kinds"), std::string::npos);
}

// Two configurations of one strategy are two methods, each labelled with its parameters; one
// configuration keeps the bare name.
TEST_F(ReportTest, TwoConfigurationsOfAStrategyAreTwoMethods) {
  ReportInput input = input_;
  for (std::size_t i = 0; i < input.trials.size(); ++i) {
    input.trials[i].strategy_name = "pivot";
    input.trials[i].strategy_params = {{"max_turn_deg", i % 2 ? 45 : 60}};
  }
  const fs::path out = fs::temp_directory_path() / "ihm_report_test_configs";
  fs::remove_all(out);
  WriteReport(input, tasks_, out);
  const std::string kinds = ReadAll(out / "kinds.md");
  EXPECT_NE(kinds.find("| pivot {\"max_turn_deg\":45} |"), std::string::npos) << kinds;
  EXPECT_NE(kinds.find("| pivot {\"max_turn_deg\":60} |"), std::string::npos) << kinds;
  EXPECT_EQ(ReadAll(out_ / "kinds.md").find("max_turn_deg"), std::string::npos);
}

// One box per object, method and panel; the paper's three panels.
TEST_F(ReportTest, BoxPlotsHaveOneBoxPerObjectMethodAndPanel) {
  const std::string svg = ReadAll(out_ / "boxplot-level1.svg");
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_EQ(Count(svg, "fill-opacity=\"0.35\""), 3);  // 1 object × 1 method × 3 panels
  EXPECT_NE(svg.find("Position error (cm)"), std::string::npos);
  EXPECT_NE(svg.find("Position error %"), std::string::npos);
  EXPECT_NE(svg.find("Orientation error %"), std::string::npos);
}

// The hold baseline's errors are the whole change: drawn beside the methods compared it would set
// the scale, so the box plots leave it out (and say so) unless asked; its figures stay in the
// tables. A level with two kinds of change gets its tables and box plots per kind as well.
TEST_F(ReportTest, BoxPlotsLeaveTheBaselineOutAndSplitByKind) {
  ReportInput input = input_;
  const std::size_t n = input_.trials.size();
  for (std::size_t i = 0; i < n; ++i) {
    TrialRecord hold = input_.trials[i];
    hold.strategy_name = "hold";
    input.trials.push_back(hold);
    input.sources.push_back("synthetic");
  }
  std::map<std::string, Task> tasks = tasks_;
  const Task turn = ReadTask(fs::path(IHM_SOURCE_ROOT) / "scenes" / "tasks" / "primitives" /
                             "009_gelatin_box-pivot-30.json");
  tasks.emplace(turn.name, turn);
  for (std::size_t i = 0; i < n; ++i) {
    if (input_.trials[i].task.find("level3") == std::string::npos) continue;
    TrialRecord other_kind = input_.trials[i];
    other_kind.task = turn.name;
    input.trials.push_back(other_kind);
    input.sources.push_back("synthetic");
  }
  for (const bool with_baseline : {false, true}) {
    input.plot_baseline = with_baseline;
    const fs::path out = fs::temp_directory_path() / "ihm_report_baseline_test";
    fs::remove_all(out);
    WriteReport(input, tasks, out);
    // Level I: 1 object, 1 method (+ hold when asked), 3 panels.
    EXPECT_EQ(Count(ReadAll(out / "boxplot-level1.svg"), "fill-opacity=\"0.35\""),
              with_baseline ? 6 : 3);
    const std::string level1 = ReadAll(out / "level1.html");
    EXPECT_EQ(level1.find("The hold baseline is left out") != std::string::npos, !with_baseline);
    EXPECT_NE(level1.find("<td>hold</td>"), std::string::npos);  // in the tables either way
    // Level III: two kinds (the paper's task and a 30° turn).
    EXPECT_TRUE(fs::exists(out / "boxplot-level3-kinds.svg"));
    const std::string level3 = ReadAll(out / "level3.html");
    EXPECT_NE(level3.find("per kind of change"), std::string::npos);
    EXPECT_NE(level3.find("<th>pivot 30°</th>"), std::string::npos) << level3;
  }
}

}  // namespace
}  // namespace ihm::scoring
