// Table-driven stress tests of the rule checker: hand-made contact timelines, one per rule and
// per allowed behaviour, with near-misses on each threshold; and property tests over random ones.
#include "rules/rule_checker.h"

#include <functional>
#include <random>
#include <set>
#include <tuple>

#include <gtest/gtest.h>

namespace ihm::rules {
namespace {

constexpr double kDt = 0.01;  // recorded every 10 ms

// A trial built step by step: an object held between hand 0's fingers, a second hand, a table.
class Scenario {
 public:
  using Edit = std::function<void(double t_in_phase, LogStep& step)>;

  Scenario() {
    header_.task = "test";
    header_.engine = "test";
    header_.dt_s = kDt;
    header_.hold_s = 5.0;
    const std::vector<std::tuple<const char*, BodyRole, int>> bodies = {
        {"object", BodyRole::kObject, -1},          {"hand0/palm", BodyRole::kHand, 0},
        {"hand0/finger_left", BodyRole::kHand, 0},  {"hand0/finger_right", BodyRole::kHand, 0},
        {"hand1/palm", BodyRole::kHand, 1},         {"hand1/finger_left", BodyRole::kHand, 1},
        {"hand1/finger_right", BodyRole::kHand, 1}, {"table", BodyRole::kFixture, -1},
        {"ground", BodyRole::kGround, -1}};
    for (const auto& [name, role, hand] : bodies) {
      LogBody body;
      body.name = name;
      body.role = role;
      body.hand = hand;
      header_.bodies.push_back(body);
    }
  }

  // Appends `duration` seconds of `phase`, grasped and still unless `edit` changes the step.
  Scenario& Run(Phase phase, double duration, const Edit& edit = {}) {
    const int n = static_cast<int>(std::lround(duration / kDt));
    for (int i = 0; i < n; ++i) {
      LogStep step;
      step.t_s = t_;
      step.phase = phase;
      step.X_WB["object"] = Pose::FromTranslation({0.5, 0.0, 0.3});
      step.X_WB["hand0/palm"] = Pose::FromTranslation({0.5, 0.0, 0.38});
      step.X_WB["hand1/palm"] = Pose::FromTranslation({0.5, 0.3, 0.3});
      Grasp(step, 0);
      if (edit) edit(i * kDt, step);
      steps_.push_back(step);
      t_ += kDt;
    }
    return *this;
  }

  // The standard trial: setup, 5 s hold, `execute` s of manipulation, 5 s hold.
  static Scenario Standard(const Edit& execute = {}, const Edit& final_hold = {},
                           double execute_s = 2.0) {
    Scenario s;
    s.Run(Phase::kSetup, 0.1)
        .Run(Phase::kHoldInitial, 5.0)
        .Run(Phase::kExecute, execute_s, execute)
        .Run(Phase::kHoldFinal, 5.0, final_hold);
    return s;
  }

  static void Grasp(LogStep& step, int hand) {
    const std::string h = "hand" + std::to_string(hand);
    // Normals point from b into a (the object), as in formats/log.example.jsonl.
    step.contacts.push_back({"object", h + "/finger_left", {0.5, -0.015, 0.3}, {0, 1, 0}, 5.0});
    step.contacts.push_back({"object", h + "/finger_right", {0.5, 0.015, 0.3}, {0, -1, 0}, 5.0});
  }
  static void Release(LogStep& step) { step.contacts.clear(); }
  static void Touch(LogStep& step, const std::string& body, double force_n,
                    const Eigen::Vector3d& normal = {0, 0, 1}) {
    step.contacts.push_back({"object", body, {0.5, 0.0, 0.28}, normal, force_n});
  }

  Verdict Check(const RuleConfig& config = {}) const { return CheckSteps(header_, steps_, config); }
  LogHeader& header() { return header_; }
  std::vector<LogStep>& steps() { return steps_; }

 private:
  LogHeader header_;
  std::vector<LogStep> steps_;
  double t_ = 0.0;
};

std::set<std::string> Rules(const Verdict& v) {
  std::set<std::string> rules;
  for (const auto& violation : v.violations) rules.insert(violation.rule);
  return rules;
}

struct Case {
  const char* name;
  std::function<Scenario()> build;
  std::set<std::string> rules;  // expected rule ids (empty: clean)
  const char* outcome;
  const char* allowed = "";  // an allowed event that must be reported
};

const Case kCases[] = {
    {"clean trial", [] { return Scenario::Standard(); }, {}, "success"},
    {"final hold too short (4.5 s)",
     [] {
       Scenario s;
       s.Run(Phase::kSetup, 0.1)
           .Run(Phase::kHoldInitial, 5.0)
           .Run(Phase::kExecute, 1.0)
           .Run(Phase::kHoldFinal, 4.5);
       return s;
     },
     {kRuleHold},
     "violation"},
    {"final hold of exactly 5 s (near miss)", [] { return Scenario::Standard(); }, {}, "success"},
    {"hand slips 3 mm during the final hold",
     [] {
       return Scenario::Standard({}, [](double t, LogStep& s) {
         s.X_WB["hand0/palm"] = Pose::FromTranslation({0.5 + 0.003 * t / 5.0, 0.0, 0.38});
       });
     },
     {kRuleHold},
     "violation"},
    {"hand drifts 1.5 mm during the final hold (near miss)",
     [] {
       return Scenario::Standard({}, [](double t, LogStep& s) {
         s.X_WB["hand0/palm"] = Pose::FromTranslation({0.5 + 0.0015 * t / 5.0, 0.0, 0.38});
       });
     },
     {},
     "success"},
    {"object rotates 3 degrees in the hand during the final hold",
     [] {
       return Scenario::Standard({}, [](double t, LogStep& s) {
         s.X_WB["object"] = Pose(
             Eigen::Vector3d(0.5, 0, 0.3),
             Eigen::Quaterniond(Eigen::AngleAxisd(0.0524 * t / 5.0, Eigen::Vector3d::UnitY())));
       });
     },
     {kRuleHold},
     "violation"},
    {"object leans on the table during the final hold",
     [] {
       return Scenario::Standard({}, [](double t, LogStep& s) {
         if (t > 2.0 && t < 3.0) Scenario::Touch(s, "table", 0.2);
       });
     },
     {kRuleHold},
     "violation"},
    {"a 5 mN graze of the table during the final hold (near miss)",
     [] {
       return Scenario::Standard({}, [](double t, LogStep& s) {
         if (t > 2.0 && t < 3.0) Scenario::Touch(s, "table", 0.005);
       });
     },
     {},
     "success"},
    {"the table carries the object during the initial hold",
     [] {
       Scenario s;
       s.Run(Phase::kSetup, 0.1).Run(Phase::kHoldInitial, 5.0, [](double, LogStep& st) {
         Scenario::Touch(st, "table", 1.0);
       });
       s.Run(Phase::kExecute, 1.0).Run(Phase::kHoldFinal, 5.0);
       return s;
     },
     {kRuleHold},
     "violation"},
    {"pushing against the table while holding (allowed)",
     [] {
       return Scenario::Standard([](double t, LogStep& s) {
         if (t > 0.5 && t < 1.5) Scenario::Touch(s, "table", 3.0);
       });
     },
     {},
     "success",
     "push"},
    {"put down on the table and picked up again (pick-and-place)",
     [] {
       return Scenario::Standard([](double t, LogStep& s) {
         if (t > 0.4) Scenario::Touch(s, "table", 1.0);
         if (t > 0.5 && t < 1.5) Scenario::Release(s), Scenario::Touch(s, "table", 1.0);
       });
     },
     {kRuleRegrasp},
     "violation"},
    {"tossed and caught (allowed)",
     [] {
       return Scenario::Standard([](double t, LogStep& s) {
         // 0.3 s of free flight, thrown up at 1.47 m/s and caught where it left.
         if (t > 0.5 && t < 0.8) {
           Scenario::Release(s);
           s.X_WB["object"] = Pose::FromTranslation(
               {0.5, 0.0, 0.3 + 1.47 * (t - 0.5) - 4.9 * (t - 0.5) * (t - 0.5)});
         }
       });
     },
     {},
     "success",
     "toss"},
    {"tossed and landed on the table",
     [] {
       return Scenario::Standard([](double t, LogStep& s) {
         if (t > 0.5 && t < 0.8) Scenario::Release(s);
         if (t > 0.7 && t < 0.8) Scenario::Touch(s, "table", 1.0);
       });
     },
     {kRuleToss},
     "violation"},
    {"second hand pushes with one finger (allowed)",
     [] {
       return Scenario::Standard([](double t, LogStep& s) {
         if (t > 0.5 && t < 1.5) Scenario::Touch(s, "hand1/finger_left", 2.0, {1, 0, 0});
       });
     },
     {},
     "success",
     "second-hand push"},
    {"second hand squeezes with both fingers",
     [] {
       return Scenario::Standard([](double t, LogStep& s) {
         if (t > 0.5 && t < 1.5) {
           Scenario::Touch(s, "hand1/finger_left", 2.0, {1, 0, 0});
           Scenario::Touch(s, "hand1/finger_right", 2.0, {-1, 0, 0});
         }
       });
     },
     {kRuleSecondHand},
     "violation"},
    {"handover: the second hand alone carries the object",
     [] {
       return Scenario::Standard([](double t, LogStep& s) {
         if (t > 0.5 && t < 1.5) Scenario::Release(s), Scenario::Touch(s, "hand1/palm", 2.0);
       });
     },
     {kRuleSecondHand},
     "violation"},
    {"the object teleports 10 cm in one step",
     [] {
       return Scenario::Standard(
           [](double t, LogStep& s) {
             if (t > 1.0) s.X_WB["object"] = Pose::FromTranslation({0.6, 0.0, 0.3});
             if (t > 1.0) s.X_WB["hand0/palm"] = Pose::FromTranslation({0.6, 0.0, 0.38});
           },
           [](double, LogStep& s) {
             s.X_WB["object"] = Pose::FromTranslation({0.6, 0.0, 0.3});
             s.X_WB["hand0/palm"] = Pose::FromTranslation({0.6, 0.0, 0.38});
           });
     },
     {kRuleIntervene},
     "violation"},
    {"a hard but plausible 3.5 cm step (near miss)",
     [] {
       return Scenario::Standard(
           [](double t, LogStep& s) {
             if (t > 1.0) s.X_WB["object"] = Pose::FromTranslation({0.535, 0.0, 0.3});
             if (t > 1.0) s.X_WB["hand0/palm"] = Pose::FromTranslation({0.535, 0.0, 0.38});
           },
           [](double, LogStep& s) {
             s.X_WB["object"] = Pose::FromTranslation({0.535, 0.0, 0.3});
             s.X_WB["hand0/palm"] = Pose::FromTranslation({0.535, 0.0, 0.38});
           });
     },
     {},
     "success"},
    {"an external force entry",
     [] {
       return Scenario::Standard([](double t, LogStep& s) {
         if (t > 1.0 && t < 1.02)
           s.extra["external_forces"] =
               nlohmann::ordered_json::array({{{"body", "object"}, {"force_n", {0, 0, 5}}}});
       });
     },
     {kRuleIntervene},
     "violation"},
    {"dropped during the manipulation",
     [] {
       Scenario s;
       s.Run(Phase::kSetup, 0.1)
           .Run(Phase::kHoldInitial, 5.0)
           .Run(Phase::kExecute, 2.0, [](double t, LogStep& st) {
             if (t > 1.0) {
               Scenario::Release(st);
               st.X_WB["object"] =
                   Pose::FromTranslation({0.5, 0.0, 0.3 - 4.9 * (t - 1.0) * (t - 1.0)});
             }
           });
       return s;
     },
     {},
     "dropped"},
    {"dropped, the trial stopped as the final hold began (no hold is owed)",
     [] {
       Scenario s;
       s.Run(Phase::kSetup, 0.1)
           .Run(Phase::kHoldInitial, 5.0)
           .Run(Phase::kExecute, 2.0, [](double t, LogStep& st) {
             if (t > 1.5) {
               Scenario::Release(st);
               st.X_WB["object"] =
                   Pose::FromTranslation({0.5, 0.0, 0.3 - 4.9 * (t - 1.5) * (t - 1.5)});
             }
           });
       s.Run(Phase::kHoldFinal, 0.01, [](double, LogStep& st) {
         Scenario::Release(st);
         st.X_WB["object"] = Pose::FromTranslation({0.5, 0.0, 0.3 - 4.9 * 0.25});
       });
       return s;
     },
     {},
     "dropped"},
};

class RuleTable : public ::testing::TestWithParam<Case> {};

TEST_P(RuleTable, VerdictMatches) {
  const Case& c = GetParam();
  const Verdict v = c.build().Check();
  EXPECT_EQ(Rules(v), c.rules) << c.name
                               << (v.violations.empty() ? "" : ": " + v.violations[0].sentence);
  EXPECT_EQ(v.outcome(), c.outcome) << c.name;
  if (*c.allowed) {
    bool seen = false;
    for (const auto& a : v.allowed) seen |= a.what == c.allowed;
    EXPECT_TRUE(seen) << c.name << ": no allowed '" << c.allowed << "' event";
  }
  for (const auto& violation : v.violations) {
    EXPECT_FALSE(violation.sentence.empty());
    EXPECT_LE(violation.t_start_s, violation.t_end_s);
  }
}

INSTANTIATE_TEST_SUITE_P(Stress, RuleTable, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<Case>& param) {
                           std::string name;
                           for (const char* p = param.param.name; *p; ++p)
                             name += std::isalnum(static_cast<unsigned char>(*p)) ? *p : '_';
                           return name;
                         });

TEST(RuleChecker, ThresholdsAreParameters) {
  const Scenario drift = Scenario::Standard({}, [](double t, LogStep& s) {
    s.X_WB["hand0/palm"] = Pose::FromTranslation({0.5 + 0.003 * t / 5.0, 0.0, 0.38});
  });
  RuleConfig loose;
  loose.hold_position_tolerance_m = 0.004;
  EXPECT_TRUE(drift.Check(loose).violations.empty());
  EXPECT_FALSE(drift.Check().violations.empty());
}

// The log does not set its own protocol: a header saying "hold_s": 1 over 1 s holds is still
// judged by the paper's 5 s, and the verdict names the rule set; a 1 s rule set accepts it.
TEST(RuleChecker, TheHoldsAreTheRuleSetsNotTheLogs) {
  Scenario s;
  s.header().hold_s = 1.0;
  s.Run(Phase::kSetup, 0.1)
      .Run(Phase::kHoldInitial, 1.0)
      .Run(Phase::kExecute, 1.0)
      .Run(Phase::kHoldFinal, 1.0);
  const Verdict paper = s.Check();
  EXPECT_EQ(paper.rules, "paper-2020");
  ASSERT_EQ(Rules(paper), std::set<std::string>{"R-hold"});
  ASSERT_EQ(paper.violations.size(), 2u);
  EXPECT_NE(paper.violations[0].sentence.find("less than the 5 s of the rule set paper-2020"),
            std::string::npos)
      << paper.violations[0].sentence;
  RuleConfig short_holds;
  short_holds.name = "lab-1s";
  short_holds.hold_s = 1.0;
  const Verdict lab = s.Check(short_holds);
  EXPECT_EQ(lab.rules, "lab-1s");
  EXPECT_TRUE(lab.violations.empty()) << lab.violations[0].sentence;
}

// A poses-only recording (no contacts at all): the holds' drift and length and teleports are
// judged, who touched the object is not: "undecided", with what is missing, never "success".
TEST(RuleChecker, APosesOnlyLogIsUndecidedOnWhatNeedsContacts) {
  const auto strip = [](double, LogStep& st) { st.contacts.clear(); };
  Scenario still;
  still.Run(Phase::kSetup, 0.1, strip)
      .Run(Phase::kHoldInitial, 5.0, strip)
      .Run(Phase::kExecute, 1.0, strip)
      .Run(Phase::kHoldFinal, 5.0, strip);
  const Verdict v = still.Check();
  EXPECT_TRUE(v.violations.empty()) << v.violations[0].sentence;
  EXPECT_EQ(v.outcome(), "undecided");
  ASSERT_FALSE(v.undecided.empty());
  EXPECT_NE(v.undecided[1].find("R-regrasp: the log records no contacts"), std::string::npos)
      << v.undecided[1];
  EXPECT_FALSE(v.dropped_at_s);
  Scenario drifting;
  drifting.Run(Phase::kSetup, 0.1, strip)
      .Run(Phase::kHoldInitial, 5.0, strip)
      .Run(Phase::kExecute, 1.0, strip)
      .Run(Phase::kHoldFinal, 5.0, [&](double t, LogStep& st) {
        strip(t, st);
        st.X_WB["hand0/palm"] = Pose::FromTranslation({0.5 + 0.003 * t / 5.0, 0.0, 0.38});
      });
  EXPECT_EQ(Rules(drifting.Check()), std::set<std::string>{"R-hold"});
  EXPECT_EQ(drifting.Check().outcome(), "violation");
}

// Random timelines during the manipulation: hand contact, support contact, flight, at random.
Scenario RandomTimeline(unsigned seed, bool always_held, bool never_supported) {
  std::mt19937 rng(seed);
  std::bernoulli_distribution coin(0.5);
  std::vector<std::pair<bool, bool>> segments;  // (held, supported) per 50 ms
  for (int k = 0; k < 40; ++k)
    segments.emplace_back(always_held || coin(rng), !never_supported && coin(rng));
  return Scenario::Standard([segments](double t, LogStep& s) {
    const auto [held, supported] =
        segments[std::min<std::size_t>(segments.size() - 1, static_cast<std::size_t>(t / 0.05))];
    if (!held) Scenario::Release(s);
    if (supported) Scenario::Touch(s, "table", 1.0);
  });
}

// Keeping robot contact throughout can only remove regrasp and toss violations.
TEST(RuleCheckerProperty, HandContactEverywhereNeverCreatesARegrasp) {
  for (unsigned seed = 0; seed < 60; ++seed) {
    const std::set<std::string> rules = Rules(RandomTimeline(seed, true, false).Check());
    EXPECT_FALSE(rules.count(kRuleRegrasp)) << seed;
    EXPECT_FALSE(rules.count(kRuleToss)) << seed;
  }
}

// Without any external contact there is nothing to regrasp from or land on.
TEST(RuleCheckerProperty, NoExternalContactNeverCreatesARegrasp) {
  for (unsigned seed = 0; seed < 60; ++seed) {
    const Verdict v = RandomTimeline(seed, false, true).Check();
    const std::set<std::string> rules = Rules(v);
    EXPECT_FALSE(rules.count(kRuleRegrasp)) << seed;
    EXPECT_FALSE(rules.count(kRuleToss)) << seed;
  }
}

// And the random timelines do produce regrasps when both are present: the properties above are
// not vacuous.
TEST(RuleCheckerProperty, RandomTimelinesDoContainRegrasps) {
  int with_regrasp = 0;
  for (unsigned seed = 0; seed < 60; ++seed)
    with_regrasp += Rules(RandomTimeline(seed, false, false).Check()).count(kRuleRegrasp);
  EXPECT_GT(with_regrasp, 10);
}

}  // namespace
}  // namespace ihm::rules
