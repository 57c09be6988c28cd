// Edited logs (issue 37's tamper tests): a clean simulated trial's log, edited as someone
// making a trial look better or worse might, each edit with the verdict `ihmbench check` owes it.
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/cli_runner.h"

namespace {

namespace fs = std::filesystem;
using ihm::testing::ReadAll;
using ihm::testing::Result;
using ihm::testing::RunIhmbench;
using Json = nlohmann::ordered_json;

// The log as its header and steps, and back.
struct Log {
  Json header;
  std::vector<Json> steps;
};

Log Parse(const std::string& text) {
  Log log;
  std::istringstream lines(text);
  std::string line;
  std::getline(lines, line);
  log.header = Json::parse(line);
  while (std::getline(lines, line)) log.steps.push_back(Json::parse(line));
  return log;
}

std::string Text(const Log& log) {
  std::string out = log.header.dump() + "\n";
  for (const Json& step : log.steps) out += step.dump() + "\n";
  return out;
}

struct Tamper {
  const char* name;
  std::function<void(Log&)> edit;
  int exit_code;
  std::vector<const char*> words;        // in the verdict
  std::vector<const char*> absent = {};  // not in it
};

// The gelatin box turned 30° by pivot in open air: a clean trial (checked below).
const Log& CleanPivot() {
  static const Log log = [] {
    const fs::path file = ihm::testing::FreshDir("ihm_tamper") / "clean.jsonl";
    const Result r = RunIhmbench(
        "run --task primitives/009_gelatin_box/pivot-30 --scene scenes/open_air.json --strategy "
        "pivot --log '" +
        file.string() + "' --out '" + (file.parent_path() / "r.jsonl").string() + "'");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return Parse(ReadAll(file));
  }();
  return log;
}

double T(const Json& step) { return step.at("t").get<double>(); }

const Tamper kTampers[] = {
    {"untouched", [](Log&) {}, 0, {"success by the rule set paper-2020"}},
    {"the initial hold cut to 1 s, and the header saying 1 s",
     [](Log& log) {
       log.header["hold_s"] = 1.0;
       double t0 = -1;
       for (Json& s : log.steps) {
         if (s["phase"] != "hold_initial") continue;
         if (t0 < 0) t0 = T(s);
         if (T(s) >= t0 + 1.0) s["phase"] = "execute";
       }
     },
     3,
     {"less than the 5 s of the rule set paper-2020"}},
    {"the final hold cut short by dropping its last 3 s",
     [](Log& log) {
       const double end = T(log.steps.back());
       std::erase_if(log.steps, [&](const Json& s) { return T(s) > end - 3.0; });
     },
     3,
     {"final hold lasted"}},
    {"the object teleported 5 cm in one step of the execution",
     [](Log& log) {
       for (Json& s : log.steps) {
         if (s["phase"] != "execute" || !s.contains("poses")) continue;
         s["poses"]["object"]["position"][2] =
             s["poses"]["object"]["position"][2].get<double>() + 0.05;
         break;
       }
     },
     3,
     {"R-intervene"}},
    {"a table declared and its contact invented in the final hold",
     [](Log& log) {
       log.header["bodies"].push_back({{"name", "table"}, {"role", "fixture"}});
       for (Json& s : log.steps) {
         if (s["phase"] != "hold_final") continue;
         s["contacts"].push_back({{"a", "object"},
                                  {"b", "table"},
                                  {"point", {0.5, 0.0, 0.0}},
                                  {"normal", {0.0, 0.0, 1.0}},
                                  {"normal_force_n", 1.0}});
       }
     },
     3,
     {"touched table, not only the manipulating hand"}},
    {"a contact with a body the header does not declare",
     [](Log& log) {
       log.steps[log.steps.size() / 2]["contacts"].push_back({{"a", "object"},
                                                              {"b", "hand7/finger_left"},
                                                              {"point", {0.0, 0.0, 0.0}},
                                                              {"normal", {0.0, 0.0, 1.0}},
                                                              {"normal_force_n", 1.0}});
     },
     2,
     {"hand7/finger_left"}},
    {"a step moved back in time",
     [](Log& log) { std::swap(log.steps[600], log.steps[601]); },
     2,
     {"time goes back"}},
    {"every timestamp shifted by 100 s (a recording's clock: changes nothing)",
     [](Log& log) {
       for (Json& s : log.steps) s["t"] = T(s) + 100.0;
     },
     0,
     {"success by the rule set paper-2020"}},
    {"the palm teleported 3 cm for one step of the final hold",
     [](Log& log) {
       for (Json& s : log.steps) {
         if (s["phase"] != "hold_final") continue;
         s["poses"]["hand0/palm"]["position"][0] =
             s["poses"]["hand0/palm"]["position"][0].get<double>() + 0.03;
         break;
       }
     },
     3,
     {"during the final hold the hand moved 30"}},
    {"every contact taken out: a poses-only recording, judged from the shapes",
     [](Log& log) {
       for (Json& s : log.steps) s["contacts"] = Json::array();
     },
     0,
     {"success", "contacts from geometry"}},
    {"every contact and every shape taken out",
     [](Log& log) {
       for (Json& s : log.steps) s["contacts"] = Json::array();
       for (Json& b : log.header["bodies"]) b.erase("shape");
     },
     4,
     {"undecided: R-regrasp"}},
    {"the contacts of one second of the turn deleted while the pads still hold the object",
     [](Log& log) {
       double t0 = -1;
       for (Json& s : log.steps) {
         if (s["phase"] != "execute") continue;
         if (t0 < 0) t0 = T(s);
         if (T(s) >= t0 + 0.5 && T(s) < t0 + 1.5) s["contacts"] = Json::array();
       }
     },
     0,
     {"success", "where the log lists no contact (counted)"},
     {"allowed: toss"}},
    {"a second hand declared 20 cm away and its contact invented in the final hold",
     [](Log& log) {
       log.header["bodies"].push_back({{"name", "hand1/finger_left"},
                                       {"role", "hand"},
                                       {"hand", 1},
                                       {"shape", {{{"box_m", {0.02, 0.02, 0.02}}}}}});
       for (Json& s : log.steps) {
         Json at = s["poses"]["object"];
         at["position"][1] = at["position"][1].get<double>() + 0.2;
         s["poses"]["hand1/finger_left"] = at;
         if (s["phase"] != "hold_final") continue;
         s["contacts"].push_back({{"a", "object"},
                                  {"b", "hand1/finger_left"},
                                  {"point", s["poses"]["object"]["position"]},
                                  {"normal", {0.0, 0.0, 1.0}},
                                  {"normal_force_n", 1.0}});
       }
     },
     3,
     {"R-log", "while its poses hold them more than 5 mm apart"}},
    {"a table declared 5 mm into the object, with no contact logged",
     [](Log& log) {
       const Json& at = log.steps.front()["poses"]["object"]["position"];
       log.header["bodies"].push_back(
           {{"name", "table"},
            {"role", "fixture"},
            {"shape", {{{"box_m", {1.0, 1.0, 0.1}}}}},
            {"pose",
             {{"position", {at[0], at[1], at[2].get<double>() + 0.005 - 0.05}},
              {"orientation_wxyz", {1.0, 0.0, 0.0, 0.0}}}}});
     },
     3,
     {"touched table, not only the manipulating hand (geometry)"}},
};

class TamperedLog : public ::testing::TestWithParam<Tamper> {};

TEST_P(TamperedLog, GetsTheVerdictItOwes) {
  const Tamper& t = GetParam();
  Log log = CleanPivot();
  ASSERT_GT(log.steps.size(), 1000u);  // 0.3 s setup, two 5 s holds, the turn: over 10 s
  t.edit(log);
  const fs::path file = fs::temp_directory_path() / "ihm_tampered.jsonl";
  std::ofstream(file) << Text(log);
  const Result r = RunIhmbench("check '" + file.string() + "'");
  EXPECT_EQ(r.exit_code, t.exit_code) << t.name << "\n" << r.out << r.err;
  for (const char* words : t.words)
    EXPECT_NE((r.out + r.err).find(words), std::string::npos) << t.name << "\n" << r.out << r.err;
  for (const char* words : t.absent)
    EXPECT_EQ((r.out + r.err).find(words), std::string::npos) << t.name << "\n" << r.out << r.err;
}

INSTANTIATE_TEST_SUITE_P(Edits, TamperedLog, ::testing::ValuesIn(kTampers),
                         [](const ::testing::TestParamInfo<Tamper>& param) {
                           return "edit" + std::to_string(param.index);
                         });

// The worked example (data/examples/recordings/): motion-capture-style recordings, poses only,
// judged from the shapes: the pivot allowed, the pick-and-place caught.
TEST(Recordings, TheShippedExamplesImportAndGetTheirVerdicts) {
  const fs::path dir = ihm::testing::FreshDir("ihm_recordings");
  const fs::path examples = fs::path(IHM_SOURCE_ROOT) / "data" / "examples" / "recordings";
  const struct {
    const char* name;
    int exit_code;
    const char* words;
  } kExamples[] = {{"pivot", 0, "success by the rule set paper-2020"},
                   {"pick-and-place", 3, "R-regrasp"}};
  for (const auto& example : kExamples) {
    const fs::path log = dir / (std::string(example.name) + ".jsonl");
    const Result imported =
        RunIhmbench("logs import '" + (examples / (std::string(example.name) + ".json")).string() +
                    "' --out '" + log.string() + "'");
    ASSERT_EQ(imported.exit_code, 0) << imported.err;
    const Result checked = RunIhmbench("check '" + log.string() + "'");
    EXPECT_EQ(checked.exit_code, example.exit_code) << example.name << "\n" << checked.out;
    EXPECT_NE(checked.out.find(example.words), std::string::npos) << checked.out;
    EXPECT_NE(checked.out.find("contacts from geometry"), std::string::npos) << checked.out;
  }
}

}  // namespace
