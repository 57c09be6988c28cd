#pragma once
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "core/pose.h"

namespace ihm {

inline constexpr const char* kTrialFormat = "ihmbench.trial/1";
// The most trials of one task, scene and strategy configuration that `run`, a suite or `sweep
// --trials` asks for: beyond it a typo (2147483647), not a study.
inline constexpr int kMaxTrialsPerCase = 100000;

// The outcomes of DESIGN.md §2. A discarded trial (setup error above 10 %) is not a failure.
// kInfeasible: the strategy cannot attempt this change (it says why in `cause`); not run.
enum class Outcome { kSuccess, kDropped, kViolation, kDiscarded, kError, kInfeasible };
inline constexpr int kOutcomeCount = 6;
const char* OutcomeName(Outcome outcome);

struct PoseErrors {
  std::optional<double> err_pos_m;
  std::optional<double> err_pos_pct;
  std::optional<double> err_or_pct;
  std::optional<double> g_euc_m;
  std::optional<double> g_geo_m;
};

// A link of the hand touching the object at the end: its mesh with the pose of the link frame L
// in the object frame O (X_OL), and/or contact points p_OC.
struct LinkContact {
  std::string link;                           // e.g. "hand0/finger_left"
  std::optional<std::filesystem::path> mesh;  // as written (relative to the results file)
  std::optional<Pose> X_OL;
  std::vector<Eigen::Vector3d> points_O;
};

struct TrialSetup {
  std::optional<Pose> X_OH;           // the "human setup" hand pose Ĥ_i, object frame
  std::vector<LinkContact> contacts;  // optional: the setup contacts, for G against C_i
  std::optional<PoseErrors> errors;
  std::optional<bool> discarded;
};

struct TrialReached {
  std::optional<Pose> X_OH;  // H_r
  std::vector<LinkContact> contacts;
};

struct TrialTimes {
  std::optional<double> plan_s;
  std::optional<double> exec_s;
  std::optional<double> offline_s;
};

struct Violation {
  std::string rule;  // e.g. "R-hold"
  double t_s = 0.0;
  std::string detail;
};

struct TrialMetrics {
  std::optional<double> err_pos_m;
  std::optional<double> err_pos_pct;
  std::optional<double> err_or_pct;
  std::optional<double> g_euc_m;
  std::optional<double> g_geo_m;
  std::optional<double> g_min_m;
  // How much of the task's hand-pose change the trial made: 1 at H_d, 0 where it ended as far
  // from H_d as H_i is, negative farther (scoring::Progress). A success with none is visible.
  // A Level II task's (no H_d): of its region error, 1 − G_euc(reached) / G_euc(setup), both
  // against C_d; none where the setup already lay within 1 mm of C_d.
  std::optional<double> progress;
  std::string geodesic;  // "exact" or "heat"; empty when no geodesic was computed
};

// One ihmbench.trial/1 record (one line of a results file). Only `task` is required, so the
// record a real-robot user writes by hand (setup, reached, times) reads as it is.
struct TrialRecord {
  std::string task;
  std::string scene;
  std::string strategy_name;
  nlohmann::ordered_json strategy_params = nlohmann::ordered_json::object();
  std::string engine;
  // A simulated trial's robots: "hardware" (within the published limits of the robots the
  // scene names) or "none" (idealised, without them). Absent in a real robot's records.
  std::optional<std::string> limits;
  std::optional<long long> seed;
  std::optional<int> trial;
  TrialSetup setup;
  std::optional<TrialReached> reached;
  TrialTimes times;
  std::optional<Outcome> outcome;
  std::string cause;  // why a trial failed (dropped, violation, error)
  std::vector<Violation> violations;
  std::optional<TrialMetrics> metrics;
  std::map<std::string, std::string> notes;  // field → why its value is null
  // Members this version does not know, kept so that rewriting a file loses nothing.
  nlohmann::ordered_json extra = nlohmann::ordered_json::object();
};

// Parses one line; `where` names it in messages (e.g. "results.jsonl:3").
TrialRecord ParseTrialLine(const std::string& line, const std::string& where);
// One compact JSON object, no newline, in the field order of formats/trial.example.json.
std::string TrialToJsonLine(const TrialRecord& record);

// Reads every record of a JSON Lines file (blank lines skipped). The first bad line throws
// InputError naming "file:line" and the field. *line_numbers, if given, gets each record's line.
std::vector<TrialRecord> ReadTrials(const std::filesystem::path& file,
                                    std::vector<int>* line_numbers = nullptr);
// Writes records, one per line, replacing the file atomically.
void WriteTrials(const std::vector<TrialRecord>& records, const std::filesystem::path& file);

}  // namespace ihm
