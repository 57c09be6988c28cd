#include "sim/rest_judge.h"

#include <cmath>
#include <optional>

#include <gtest/gtest.h>

namespace ihm::sim {
namespace {

constexpr double kDt = 0.001;
constexpr double kWindow = 0.5;
const RestJudge::Drift kDrift{3e-5, 2e-4};

// A body at x(t) along the world's x axis, turned by a(t) about z.
Pose At(double x_m, double angle_rad) {
  return Pose(Eigen::Vector3d(x_m, 0.2, 0.3),
              Eigen::Quaterniond(Eigen::AngleAxisd(angle_rad, Eigen::Vector3d::UnitZ())));
}

// The first time at which the judge lets the world sleep, within `seconds`.
template <class Motion>
std::optional<double> SleepsAt(RestJudge& judge, double start_s, double seconds, Motion motion) {
  for (int i = 1; i <= std::lround(seconds / kDt); ++i) {
    const double t = start_s + i * kDt;
    if (judge.Observe(t, {motion(t)})) return t;
  }
  return std::nullopt;
}

// A contact solver's jitter: two drifts to either side, step by step, around a pose it keeps.
double Jitter(double t_s, double amplitude) {
  return amplitude * std::sin(t_s * 2900.0) * std::cos(t_s * 710.0);
}

TEST(RestJudge, AJitterAroundAKeptPoseSleepsAfterAWindow) {
  RestJudge judge({kDrift}, kWindow, kDt);
  const auto at = SleepsAt(judge, 0.0, 2.0, [](double t) {
    return At(Jitter(t, 2 * kDrift.position_m), Jitter(t + 1, 2 * kDrift.rotation_rad));
  });
  ASSERT_TRUE(at);
  EXPECT_NEAR(*at, kWindow + kDt, 1e-9);  // the first observation starts the window
}

TEST(RestJudge, ACreepOfMoreThanADriftAWindowNeverSleeps) {
  for (const bool turning : {false, true}) {
    RestJudge judge({kDrift}, kWindow, kDt);
    const double rate = 1.5 / kWindow;  // drifts per second
    EXPECT_FALSE(SleepsAt(judge, 0.0, 10.0, [&](double t) {
      return turning ? At(Jitter(t, kDrift.position_m), t * rate * kDrift.rotation_rad)
                     : At(t * rate * kDrift.position_m + Jitter(t, kDrift.position_m), 0);
    })) << (turning ? "turning" : "sliding");
  }
}

// What sleeping can hide: a creep under a drift a window.
TEST(RestJudge, ACreepOfHalfADriftAWindowSleeps) {
  RestJudge judge({kDrift}, kWindow, kDt);
  EXPECT_TRUE(SleepsAt(judge, 0.0, 2.0,
                       [](double t) { return At(t * 0.5 / kWindow * kDrift.position_m, 0); }));
}

TEST(RestJudge, AJumpStartsTheWindowOver) {
  RestJudge judge({kDrift}, kWindow, kDt);
  const auto at = SleepsAt(judge, 0.0, 2.0,
                           [](double t) { return At(t < 0.3 ? 0.0 : 4 * kDrift.position_m, 0); });
  ASSERT_TRUE(at);
  EXPECT_NEAR(*at, 0.3 + kWindow, 1e-9);
}

TEST(RestJudge, EveryWatchedPoseMustRest) {
  RestJudge judge({kDrift, kDrift}, kWindow, kDt);
  for (int i = 1; i <= 3000; ++i) {
    const double t = i * kDt;
    ASSERT_FALSE(judge.Observe(t, {At(0, 0), At(t * 2 * kDrift.position_m / kWindow, 0)})) << t;
  }
}

TEST(RestJudge, RestartStartsOver) {
  RestJudge judge({kDrift}, kWindow, kDt);
  const auto still = [](double) { return At(0, 0); };
  ASSERT_FALSE(SleepsAt(judge, 0.0, 0.4, still));
  judge.Restart();
  const auto at = SleepsAt(judge, 0.4, 1.0, still);
  ASSERT_TRUE(at);
  EXPECT_NEAR(*at, 0.4 + kDt + kWindow, 1e-9);
}

}  // namespace
}  // namespace ihm::sim
