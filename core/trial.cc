#include "core/trial.h"

#include <array>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <set>

#include "core/input_error.h"
#include "core/input_file.h"
#include "core/internal/json_node.h"
#include "core/internal/text_file.h"

namespace ihm {
namespace {

using internal::Json;
using internal::JsonNode;

constexpr std::array<const char*, 6> kOutcomeNames = {"success",   "dropped", "violation",
                                                      "discarded", "error",   "infeasible"};

const std::set<std::string> kKnownKeys = {
    "format", "task",    "scene", "strategy", "engine", "limits",     "seed",    "trial",
    "setup",  "reached", "times", "outcome",  "cause",  "violations", "metrics", "notes"};

std::optional<double> OptionalNumber(const JsonNode& parent, const std::string& key) {
  if (const auto n = parent.Find(key)) return n->Number();
  return std::nullopt;
}

PoseErrors ReadPoseErrors(const JsonNode& node) {
  PoseErrors e;
  e.err_pos_m = OptionalNumber(node, "err_pos_m");
  e.err_pos_pct = OptionalNumber(node, "err_pos_pct");
  e.err_or_pct = OptionalNumber(node, "err_or_pct");
  e.g_euc_m = OptionalNumber(node, "g_euc_m");
  e.g_geo_m = OptionalNumber(node, "g_geo_m");
  return e;
}

LinkContact ReadLinkContact(const JsonNode& node) {
  LinkContact c;
  c.link = node.At("link").NonEmptyString();
  if (const auto mesh = node.Find("mesh")) c.mesh = mesh->NonEmptyString();
  if (const auto pose = node.Find("pose_in_object")) c.X_OL = pose->PoseValue();
  if (const auto points = node.Find("points")) {
    for (const auto& p : points->Elements()) c.points_O.push_back(p.Vec3());
  }
  if (c.mesh && !c.X_OL) node.Fail("a contact with a \"mesh\" needs its \"pose_in_object\"");
  if (!c.mesh && c.points_O.empty()) node.Fail("a contact needs a \"mesh\" or \"points\"");
  return c;
}

bool Finite(const Pose& X) { return internal::ReadablePose(X); }

Json ContactsToJson(const std::vector<LinkContact>& contacts) {
  Json out = Json::array();
  for (const auto& c : contacts) {
    // A diverged world's points and link poses are not finite: they are left out, and so is a
    // contact left with neither a mesh in place nor a point, which the reader would refuse.
    Json cj = {{"link", c.link}};
    const bool placed = c.X_OL && Finite(*c.X_OL);
    if (c.mesh && placed) cj["mesh"] = c.mesh->generic_string();
    if (placed) cj["pose_in_object"] = internal::PoseToJson(*c.X_OL);
    Json points = Json::array();
    for (const auto& p : c.points_O) {
      if (p.allFinite()) points.push_back(internal::Vec3ToJson(p));
    }
    if (!points.empty()) cj["points"] = points;
    if (cj.contains("mesh") || cj.contains("points")) out.push_back(cj);
  }
  return out;
}

// What a record could not give a finite value for (a diverged world's poses, say) is not
// written as a number: readers take every record the writer writes (JSON has no NaN), and
// the record's notes say which value is missing and why.
constexpr const char* kNotFinite = "not finite (the simulation diverged): not written";

// A metric: null when absent or not finite (noted).
void PutOptional(Json& j, const char* key, const std::optional<double>& value,
                 const std::string& path, std::map<std::string, std::string>& notes) {
  if (value && std::isfinite(*value)) {
    j[key] = *value;
    return;
  }
  if (value) notes.emplace(path, kNotFinite);
  j[key] = nullptr;
}

// A pose, or a number the reader requires where present: left out when not finite (noted).
void PutPose(Json& j, const char* key, const Pose& X, const std::string& path,
             std::map<std::string, std::string>& notes) {
  if (Finite(X)) {
    j[key] = internal::PoseToJson(X);
  } else {
    notes.emplace(path, kNotFinite);
  }
}
void PutFinite(Json& j, const char* key, double value, const std::string& path,
               std::map<std::string, std::string>& notes) {
  if (std::isfinite(value)) {
    j[key] = value;
  } else {
    notes.emplace(path, kNotFinite);
  }
}

}  // namespace

const char* OutcomeName(Outcome outcome) { return kOutcomeNames[static_cast<int>(outcome)]; }

TrialRecord ParseTrialLine(const std::string& line, const std::string& where) {
  const Json doc = internal::ParseJson(line, where);
  internal::CheckFormat(doc, "ihmbench.trial", 1, where);
  const JsonNode root(doc, where);

  TrialRecord r;
  r.task = root.At("task").NonEmptyString();
  if (const auto scene = root.Find("scene")) r.scene = scene->String();
  if (const auto strategy = root.Find("strategy")) {
    r.strategy_name = strategy->At("name").String();
    if (const auto params = strategy->Find("params")) {
      if (!params->json().is_object()) params->Fail("expected an object");
      r.strategy_params = params->json();
    }
  }
  if (const auto engine = root.Find("engine")) r.engine = engine->String();
  if (const auto limits = root.Find("limits")) {
    r.limits = limits->String();
    if (*r.limits != "hardware" && *r.limits != "none")
      limits->Fail("expected \"hardware\" or \"none\"");
  }
  if (const auto seed = root.Find("seed")) {
    if (!seed->json().is_number_integer()) seed->Fail("expected an integer");
    r.seed = seed->json().get<long long>();
  }
  if (const auto trial = root.Find("trial")) {
    r.trial = trial->Int();
    if (*r.trial < 0) trial->Fail("must be >= 0");
  }
  if (const auto setup = root.Find("setup")) {
    if (const auto pose = setup->Find("hand_pose")) r.setup.X_OH = pose->PoseValue();
    if (const auto contacts = setup->Find("contacts")) {
      for (const auto& c : contacts->Elements()) r.setup.contacts.push_back(ReadLinkContact(c));
    }
    if (const auto errors = setup->Find("errors")) r.setup.errors = ReadPoseErrors(*errors);
    if (const auto discarded = setup->Find("discarded")) r.setup.discarded = discarded->Bool();
  }
  if (const auto reached = root.Find("reached")) {
    TrialReached out;
    if (const auto pose = reached->Find("hand_pose")) out.X_OH = pose->PoseValue();
    if (const auto contacts = reached->Find("contacts")) {
      for (const auto& c : contacts->Elements()) out.contacts.push_back(ReadLinkContact(c));
    }
    r.reached = out;
  }
  if (const auto times = root.Find("times")) {
    if (const auto t = times->Find("plan_s")) r.times.plan_s = t->NonNegativeNumber();
    if (const auto t = times->Find("exec_s")) r.times.exec_s = t->NonNegativeNumber();
    if (const auto t = times->Find("offline_s")) r.times.offline_s = t->NonNegativeNumber();
  }
  if (const auto outcome = root.Find("outcome")) {
    const std::string name = outcome->String();
    bool known = false;
    for (std::size_t i = 0; i < kOutcomeNames.size(); ++i) {
      if (name == kOutcomeNames[i]) {
        r.outcome = static_cast<Outcome>(i);
        known = true;
      }
    }
    if (!known) {
      outcome->Fail("unknown outcome \"" + name +
                    "\" (expected success, dropped, violation, discarded or error)");
    }
  }
  if (const auto cause = root.Find("cause")) r.cause = cause->String();
  if (const auto violations = root.Find("violations")) {
    for (const auto& v : violations->Elements()) {
      Violation out;
      out.rule = v.At("rule").NonEmptyString();
      const JsonNode t = v.At("t_s");
      out.t_s = t.json().is_null() ? std::numeric_limits<double>::quiet_NaN()
                                   : t.Number();  // a time the writer could not say
      if (const auto detail = v.Find("detail")) out.detail = detail->String();
      r.violations.push_back(out);
    }
  }
  if (const auto metrics = root.Find("metrics")) {
    TrialMetrics m;
    m.err_pos_m = OptionalNumber(*metrics, "err_pos_m");
    m.err_pos_pct = OptionalNumber(*metrics, "err_pos_pct");
    m.err_or_pct = OptionalNumber(*metrics, "err_or_pct");
    m.g_euc_m = OptionalNumber(*metrics, "g_euc_m");
    m.g_geo_m = OptionalNumber(*metrics, "g_geo_m");
    m.g_min_m = OptionalNumber(*metrics, "g_min_m");
    m.progress = OptionalNumber(*metrics, "progress");
    if (const auto geodesic = metrics->Find("geodesic")) {
      m.geodesic = geodesic->String();
      if (m.geodesic != "exact" && m.geodesic != "heat") {
        geodesic->Fail("unknown geodesic method \"" + m.geodesic + "\" (expected exact or heat)");
      }
    }
    r.metrics = m;
  }
  if (const auto notes = root.Find("notes")) {
    if (notes->json().is_string()) {
      r.notes["trial"] = notes->String();
    } else {
      if (!notes->json().is_object()) notes->Fail("expected an object {field: reason}");
      for (const auto& [key, value] : notes->json().items()) {
        r.notes[key] = JsonNode(value, where, "notes." + key).String();
      }
    }
  }
  for (const auto& [key, value] : doc.items()) {
    if (!kKnownKeys.count(key)) r.extra[key] = value;
  }
  return r;
}

std::string TrialToJsonLine(const TrialRecord& r) {
  using internal::PoseToJson;
  Json j = Json::object();
  j["format"] = kTrialFormat;
  j["task"] = r.task;
  if (!r.scene.empty()) j["scene"] = r.scene;
  if (!r.strategy_name.empty()) {
    j["strategy"] = {{"name", r.strategy_name}, {"params", r.strategy_params}};
  }
  if (!r.engine.empty()) j["engine"] = r.engine;
  if (r.limits) j["limits"] = *r.limits;
  if (r.seed) j["seed"] = *r.seed;
  if (r.trial) j["trial"] = *r.trial;

  std::map<std::string, std::string> notes = r.notes;
  Json setup = Json::object();
  if (r.setup.X_OH) PutPose(setup, "hand_pose", *r.setup.X_OH, "setup.hand_pose", notes);
  if (Json contacts = ContactsToJson(r.setup.contacts); !contacts.empty())
    setup["contacts"] = contacts;  // none finite: none
  if (r.setup.errors) {
    Json e = Json::object();
    PutOptional(e, "err_pos_m", r.setup.errors->err_pos_m, "setup.errors.err_pos_m", notes);
    PutOptional(e, "err_pos_pct", r.setup.errors->err_pos_pct, "setup.errors.err_pos_pct", notes);
    PutOptional(e, "err_or_pct", r.setup.errors->err_or_pct, "setup.errors.err_or_pct", notes);
    if (r.setup.errors->g_euc_m)
      PutFinite(e, "g_euc_m", *r.setup.errors->g_euc_m, "setup.errors.g_euc_m", notes);
    if (r.setup.errors->g_geo_m)
      PutFinite(e, "g_geo_m", *r.setup.errors->g_geo_m, "setup.errors.g_geo_m", notes);
    setup["errors"] = e;
  }
  if (r.setup.discarded) setup["discarded"] = *r.setup.discarded;
  if (!setup.empty()) j["setup"] = setup;

  if (r.reached) {
    Json reached = Json::object();
    if (r.reached->X_OH)
      PutPose(reached, "hand_pose", *r.reached->X_OH, "reached.hand_pose", notes);
    reached["contacts"] = ContactsToJson(r.reached->contacts);
    j["reached"] = reached;
  }

  Json times = Json::object();
  for (const auto& [key, value] : {std::pair{"plan_s", r.times.plan_s},
                                   {"exec_s", r.times.exec_s},
                                   {"offline_s", r.times.offline_s}}) {
    if (value && std::isfinite(*value)) times[key] = *value;
    if (value && !std::isfinite(*value)) notes.emplace(std::string("times.") + key, kNotFinite);
  }
  if (!times.empty()) j["times"] = times;

  if (r.outcome) j["outcome"] = OutcomeName(*r.outcome);
  if (!r.cause.empty()) j["cause"] = r.cause;
  Json violations = Json::array();
  for (const auto& v : r.violations) {
    if (!std::isfinite(v.t_s))
      notes.emplace("violations[" + std::to_string(violations.size()) + "].t_s", kNotFinite);
    violations.push_back(
        {{"rule", v.rule}, {"t_s", v.t_s}, {"detail", v.detail}});  // null when not finite
  }
  if (r.outcome || !r.violations.empty()) j["violations"] = violations;

  if (r.metrics) {
    Json m = Json::object();
    PutOptional(m, "err_pos_m", r.metrics->err_pos_m, "metrics.err_pos_m", notes);
    PutOptional(m, "err_pos_pct", r.metrics->err_pos_pct, "metrics.err_pos_pct", notes);
    PutOptional(m, "err_or_pct", r.metrics->err_or_pct, "metrics.err_or_pct", notes);
    PutOptional(m, "g_euc_m", r.metrics->g_euc_m, "metrics.g_euc_m", notes);
    PutOptional(m, "g_geo_m", r.metrics->g_geo_m, "metrics.g_geo_m", notes);
    PutOptional(m, "g_min_m", r.metrics->g_min_m, "metrics.g_min_m", notes);
    PutOptional(m, "progress", r.metrics->progress, "metrics.progress", notes);
    if (!r.metrics->geodesic.empty()) m["geodesic"] = r.metrics->geodesic;
    j["metrics"] = m;
  }
  if (!notes.empty()) {
    Json notes_json = Json::object();
    for (const auto& [key, reason] : notes) notes_json[key] = reason;
    j["notes"] = notes_json;
  }
  for (const auto& [key, value] : r.extra.items()) j[key] = value;
  // A cause quoting bytes that are not UTF-8 (an exception's path, say) is written with U+FFFD
  // in their place: a record that cannot be written would lose the trial.
  return j.dump(-1, ' ', false, Json::error_handler_t::replace);
}

std::vector<TrialRecord> ReadTrials(const std::filesystem::path& file,
                                    std::vector<int>* line_numbers) {
  // Line by line, of any size: a sweep of 100,000 trials writes some 300 MB of records.
  RequireRegularFile(file, "trials", std::numeric_limits<std::uintmax_t>::max());
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), "", "cannot open trials file");
  std::vector<TrialRecord> records;
  int line_number = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    records.push_back(ParseTrialLine(line, file.string() + ":" + std::to_string(line_number)));
    if (line_numbers != nullptr) line_numbers->push_back(line_number);
  }
  return records;
}

void WriteTrials(const std::vector<TrialRecord>& records, const std::filesystem::path& file) {
  std::string text;
  for (const auto& r : records) text += TrialToJsonLine(r) + "\n";
  internal::WriteTextFile(file, text);
}

}  // namespace ihm
