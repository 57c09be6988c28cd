// The hardware audit measures a log's motions itself, against the figures its header gives.
#include "rules/hardware_audit.h"

#include <set>

#include <gtest/gtest.h>

namespace ihm::rules {
namespace {

// A log of one hand whose palm moves along x at speed_m_s, its pads closing at pads_m_s, logged at
// 100 Hz for a second, with a YuMi's figures in the header (or none).
struct Log {
  LogHeader header;
  std::vector<LogStep> steps;
};

Log Moving(double speed_m_s, double pads_m_s, bool with_figures = true) {
  Log log;
  log.header.dt_s = 0.01;
  log.header.bodies = {{"object", BodyRole::kObject, -1, {}, {}},
                       {"hand0/palm", BodyRole::kHand, 0, {}, {}}};
  if (with_figures) {
    log.header.extra["hardware"] = {
        {"limits", "hardware"},
        {"hands",
         {{{"arm", "yumi_irb14000"},
           {"speed_m_s", 1.5},
           {"accel_m_s2", 11.0},
           {"angular_speed_rad_s", 2.5},
           {"finger_speed_m_s", 0.05},
           {"reach_m", 0.559},
           {"base_pose", {{"position", {-0.3, 0.0, 0.0}}, {"orientation_wxyz", {1, 0, 0, 0}}}}}}}};
  }
  for (int i = 0; i <= 100; ++i) {
    LogStep step;
    step.t_s = i * 0.01;
    step.phase = Phase::kExecute;
    step.X_WB["hand0/palm"] = Pose::FromTranslation({speed_m_s * step.t_s, 0, 0});
    step.grippers.push_back({0, 0.05 - pads_m_s * step.t_s, 10.0});
    log.steps.push_back(step);
  }
  return log;
}

TEST(HardwareAudit, MotionsWithinTheFiguresPass) {
  const Log log = Moving(0.2, 0.04);
  const HardwareAudit audit = AuditHardware(log.header, log.steps);
  EXPECT_FALSE(audit.unaudited);
  ASSERT_EQ(audit.hands.size(), 1u);
  EXPECT_NEAR(audit.hands[0].speed_m_s, 0.2, 1e-9);
  EXPECT_NEAR(audit.hands[0].finger_speed_m_s, 0.04, 1e-9);
  EXPECT_NEAR(*audit.hands[0].from_base_m, 0.5, 1e-9);
  EXPECT_TRUE(audit.excesses.empty());
}

TEST(HardwareAudit, FindsAPalmTooFastPadsTooFastAndAHandOutOfReach) {
  const Log log =
      Moving(2.0, 0.2);  // 2 m/s against 1.5; pads at 0.2 m/s against 0.05; 2.3 m from the base
  const HardwareAudit audit = AuditHardware(log.header, log.steps);
  std::set<std::string> over;
  for (const auto& x : audit.excesses) over.insert(x.limit);
  EXPECT_EQ(over, (std::set<std::string>{"speed", "finger_speed", "reach"}));
}

TEST(HardwareAudit, FindsAJumpInAcceleration) {
  Log log = Moving(0.0, 0.0);
  // At rest, then at 0.5 m/s from one step to the next: 50 m/s² over 10 ms, 16.7 over 30 ms.
  for (std::size_t i = 50; i < log.steps.size(); ++i)
    log.steps[i].X_WB["hand0/palm"] = Pose::FromTranslation({0.005 * (i - 49.0), 0, 0});
  const HardwareAudit audit = AuditHardware(log.header, log.steps);
  ASSERT_EQ(audit.excesses.size(), 1u);
  EXPECT_EQ(audit.excesses[0].limit, "accel");
  EXPECT_NEAR(audit.excesses[0].measured, 50.0 / 3, 1e-6);
}

TEST(HardwareAudit, ALogWithoutTheFiguresIsNotAudited) {
  const Log log = Moving(5.0, 1.0, false);
  const HardwareAudit audit = AuditHardware(log.header, log.steps);
  ASSERT_TRUE(audit.unaudited);
  EXPECT_TRUE(audit.excesses.empty());
}

}  // namespace
}  // namespace ihm::rules
