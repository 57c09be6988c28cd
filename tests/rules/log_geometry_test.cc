// The geometric cross-check: gaps between declared shapes, and the rules judged on them where a
// log's contacts are missing, invented or left out.
#include "rules/log_geometry.h"

#include <algorithm>
#include <functional>

#include <gtest/gtest.h>

#include "rules/rule_checker.h"

namespace ihm::rules {
namespace {

constexpr double kDt = 0.01;
// A 3 x 3 x 6 cm box pinched across y by two 6 mm pads, a palm above it and a table 5 cm below.
const Eigen::Vector3d kObjectAt(0.5, 0.0, 0.3);
constexpr double kHalfWidth = 0.015, kPad = 0.006;

ShapePart Box(const Eigen::Vector3d& size) {
  ShapePart part;
  part.box_size_m = size;
  return part;
}

LogBody Body(const std::string& name, BodyRole role, int hand, const Eigen::Vector3d& size) {
  LogBody body;
  body.name = name;
  body.role = role;
  body.hand = hand;
  body.shape = {Box(size)};
  return body;
}

LogHeader PinchHeader() {
  LogHeader header;
  header.task = "test";
  header.engine = "test";
  header.dt_s = kDt;
  header.bodies = {Body("object", BodyRole::kObject, -1, {0.03, 0.03, 0.06}),
                   Body("hand0/palm", BodyRole::kHand, 0, {0.06, 0.06, 0.02}),
                   Body("hand0/finger_left", BodyRole::kHand, 0, {0.02, kPad, 0.02}),
                   Body("hand0/finger_right", BodyRole::kHand, 0, {0.02, kPad, 0.02}),
                   Body("hand1/palm", BodyRole::kHand, 1, {0.04, 0.04, 0.02}),
                   Body("table", BodyRole::kFixture, -1, {0.4, 0.4, 0.04})};
  header.bodies.back().X_WB_fixed = Pose::FromTranslation({0.5, 0.0, 0.3 - 0.03 - 0.05 - 0.02});
  return header;
}

// One step: the object at `object_at`, the pads `pad_gap` off its sides, contacts if `logged`.
LogStep PinchStep(double t, Phase phase, const Eigen::Vector3d& object_at, double pad_gap,
                  bool logged) {
  LogStep step;
  step.t_s = t;
  step.phase = phase;
  step.X_WB["object"] = Pose::FromTranslation(object_at);
  const double pad_y = kHalfWidth + pad_gap + kPad / 2;
  step.X_WB["hand0/finger_left"] = Pose::FromTranslation(kObjectAt + Eigen::Vector3d(0, -pad_y, 0));
  step.X_WB["hand0/finger_right"] = Pose::FromTranslation(kObjectAt + Eigen::Vector3d(0, pad_y, 0));
  step.X_WB["hand0/palm"] = Pose::FromTranslation(kObjectAt + Eigen::Vector3d(0, 0, 0.05));
  step.X_WB["hand1/palm"] = Pose::FromTranslation(kObjectAt + Eigen::Vector3d(0, 0.3, 0));
  step.grippers.push_back({0, 2 * kHalfWidth, 10.0});
  if (logged) {
    step.contacts.push_back({"object",
                             "hand0/finger_left",
                             kObjectAt - Eigen::Vector3d(0, kHalfWidth, 0),
                             {0, 1, 0},
                             5.0});
    step.contacts.push_back({"object",
                             "hand0/finger_right",
                             kObjectAt + Eigen::Vector3d(0, kHalfWidth, 0),
                             {0, -1, 0},
                             5.0});
  }
  return step;
}

using Edit = std::function<void(LogStep&)>;

// Setup, 5 s hold, 2 s of execution, 5 s hold, every step pinched; `execute` and `final_hold`
// edit their steps.
std::vector<LogStep> PinchTrial(bool logged, const Edit& execute = {},
                                const Edit& final_hold = {}) {
  std::vector<LogStep> steps;
  double t = 0.0;
  const auto run = [&](Phase phase, double seconds, const Edit& edit) {
    for (int i = 0; i < std::lround(seconds / kDt); ++i, t += kDt) {
      steps.push_back(PinchStep(t, phase, kObjectAt, 0.0, logged));
      if (edit) edit(steps.back());
    }
  };
  run(Phase::kSetup, 0.1, {});
  run(Phase::kHoldInitial, 5.0, {});
  run(Phase::kExecute, 2.0, execute);
  run(Phase::kHoldFinal, 5.0, final_hold);
  return steps;
}

// The first violation of `rule` whose sentence has `words`, or null.
const RuleViolation* Finding(const Verdict& v, const std::string& rule, const std::string& words) {
  const auto it =
      std::find_if(v.violations.begin(), v.violations.end(), [&](const RuleViolation& x) {
        return x.rule == rule && x.sentence.find(words) != std::string::npos;
      });
  return it == v.violations.end() ? nullptr : &*it;
}

bool Breaks(const Verdict& v, const std::string& rule, const std::string& words = "") {
  return Finding(v, rule, words) != nullptr;
}

std::string Sentences(const Verdict& v) {
  std::string out;
  for (const auto& x : v.violations) out += x.rule + ": " + x.sentence + " (" + x.evidence + ")\n";
  return out;
}

TEST(LogGeometry, TheGapOfTwoBoxesIsTheirSeparation) {
  const LogHeader header = PinchHeader();
  const LogGeometry geometry(header, "test", ".");
  const Pose X_WO = Pose::FromTranslation(kObjectAt);
  const auto pad_at = [](double gap) {
    return Pose::FromTranslation(kObjectAt + Eigen::Vector3d(0, kHalfWidth + gap + kPad / 2, 0));
  };
  for (double gap : {0.0, 0.003, -0.002}) {
    const auto measured = geometry.Gap("hand0/finger_right", X_WO, pad_at(gap), 0.005);
    ASSERT_TRUE(measured.has_value()) << gap;
    EXPECT_NEAR(measured->gap_m, gap, 1e-12);
    EXPECT_NEAR(measured->normal_W.y(), -1.0, 1e-12);  // into the object, from the +y pad
  }
  EXPECT_FALSE(geometry.Gap("hand0/finger_right", X_WO, pad_at(0.02), 0.005).has_value());
  EXPECT_TRUE(geometry.Measures("table"));
  EXPECT_TRUE(geometry.unmeasured().empty());
}

TEST(GeometricCrossCheck, APosesOnlyLogWithShapesIsJudgedFromThem) {
  const LogHeader header = PinchHeader();
  const LogGeometry geometry(header, "test", ".");
  const Verdict clean = CheckSteps(header, PinchTrial(false), {}, &geometry);
  EXPECT_EQ(clean.outcome(), "success");
  EXPECT_EQ(clean.contact_evidence, "geometry");
  EXPECT_TRUE(clean.undecided.empty());

  // The object set down on the table for the final hold.
  const Verdict resting = CheckSteps(header,
                                     PinchTrial(false, {},
                                                [](LogStep& s) {
                                                  s.X_WB["object"] = Pose::FromTranslation(
                                                      kObjectAt - Eigen::Vector3d(0, 0, 0.05));
                                                }),
                                     {}, &geometry);
  const RuleViolation* on_table = Finding(resting, kRuleHold, "touched table");
  ASSERT_NE(on_table, nullptr) << Sentences(resting);
  EXPECT_EQ(on_table->evidence, "geometry");

  // Let go in the execution: it falls onto the table, away from the pads, for good.
  const Verdict dropped = CheckSteps(
      header,
      PinchTrial(
          false,
          [](LogStep& s) {
            if (s.t_s > 6.0)
              s.X_WB["object"] = Pose::FromTranslation(kObjectAt - Eigen::Vector3d(0, 0, 0.05));
          },
          [](LogStep& s) {
            s.X_WB["object"] = Pose::FromTranslation(kObjectAt - Eigen::Vector3d(0, 0, 0.05));
          }),
      {}, &geometry);
  ASSERT_TRUE(dropped.dropped_at_s.has_value()) << dropped.outcome();
  EXPECT_NEAR(*dropped.dropped_at_s, 6.0, 0.02);
}

TEST(GeometricCrossCheck, APosesOnlyLogIsUndecidedWhereABodyIsNeverSeen) {
  const LogHeader header = PinchHeader();
  const LogGeometry geometry(header, "test", ".");
  std::vector<LogStep> steps = PinchTrial(false);
  for (LogStep& s : steps) s.X_WB.erase("hand0/finger_left");  // a marker never tracked
  const Verdict v = CheckSteps(header, steps, {}, &geometry);
  EXPECT_EQ(v.outcome(), "undecided");
  ASSERT_FALSE(v.undecided.empty());
  EXPECT_NE(v.undecided.front().find("no shape or no pose for hand0/finger_left"),
            std::string::npos)
      << v.undecided.front();
}

TEST(GeometricCrossCheck, AContactWithABodyFarAwayContradictsTheLog) {
  const LogHeader header = PinchHeader();
  const LogGeometry geometry(header, "test", ".");
  const std::vector<LogStep> steps = PinchTrial(true, {}, [](LogStep& s) {
    s.contacts.push_back({"object", "hand1/palm", kObjectAt, {0, 0, 1}, 1.0});
  });
  const Verdict checked = CheckSteps(header, steps, {}, &geometry);
  EXPECT_TRUE(Breaks(checked, kRuleLog, "hand1/palm")) << checked.outcome();
  // Believed without the shapes: hand 1 touching in the final hold.
  EXPECT_FALSE(Breaks(CheckSteps(header, steps), kRuleLog));
}

TEST(GeometricCrossCheck, ContactsLeftOutWhileThePadsHoldAreNotAToss) {
  const LogHeader header = PinchHeader();
  const LogGeometry geometry(header, "test", ".");
  const std::vector<LogStep> steps = PinchTrial(true, [](LogStep& s) {
    if (s.t_s > 5.6 && s.t_s < 6.6) s.contacts.clear();
  });
  const auto tosses = [](const Verdict& v) {
    return std::count_if(v.allowed.begin(), v.allowed.end(),
                         [](const AllowedEvent& e) { return e.what == "toss"; });
  };
  EXPECT_EQ(tosses(CheckSteps(header, steps)), 1);  // the log's word alone
  const Verdict checked = CheckSteps(header, steps, {}, &geometry);
  EXPECT_EQ(tosses(checked), 0);
  EXPECT_EQ(checked.outcome(), "success");
  ASSERT_FALSE(checked.notes.empty());
  EXPECT_NE(checked.notes.front().find("where the log lists no contact"), std::string::npos);
}

TEST(GeometricCrossCheck, SolidsDeeperInsideEachOtherThanRigidBodiesCanContradictTheLog) {
  const LogHeader header = PinchHeader();
  const LogGeometry geometry(header, "test", ".");
  const Verdict checked = CheckSteps(header,
                                     PinchTrial(true,
                                                [](LogStep& s) {
                                                  s.X_WB["hand0/palm"] = Pose::FromTranslation(
                                                      kObjectAt + Eigen::Vector3d(0, 0, 0.03));
                                                }),
                                     {}, &geometry);
  EXPECT_TRUE(Breaks(checked, kRuleLog, "overlaps hand0/palm by at least 10 mm"))
      << Sentences(checked);
}

TEST(GeometricCrossCheck, AMissingMeshIsANoteNotAFailure) {
  LogHeader header = PinchHeader();
  header.bodies[0].shape[0].kind = ShapePart::Kind::kMesh;
  header.bodies[0].shape[0].mesh_file = "/nonexistent/object.obj";
  std::string why;
  EXPECT_EQ(LoadLogGeometry(header, "log.jsonl", &why), nullptr);
  EXPECT_NE(why.find("/nonexistent/object.obj"), std::string::npos) << why;
  header.bodies[0].shape[0].mesh_file = "/dev/zero";  // never read: not a regular file
  EXPECT_EQ(LoadLogGeometry(header, "log.jsonl", &why), nullptr);
}

}  // namespace
}  // namespace ihm::rules
