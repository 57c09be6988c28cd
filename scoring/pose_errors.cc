#include "scoring/pose_errors.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace ihm::scoring {
namespace {

// ‖s_d − s_i‖ below this is "the same position": the percentage would divide by ~0.
constexpr double kSamePosition_m = 1e-9;

// ‖a − b‖, without overflow for positions far beyond any workspace (1e200 m squared is inf);
// the plain norm otherwise, to the last bit of the results it has always given.
double Distance(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double plain = (a - b).norm();
  return std::isfinite(plain) ? plain : (a - b).stableNorm();
}

PoseError Compare(const Pose& X_target, const Pose& X_actual,
                  const std::optional<double>& normaliser_m) {
  PoseError e;
  e.err_pos_m = Distance(X_target.translation(), X_actual.translation());
  e.err_or_pct = 100.0 * QuatDistance(X_target.rotation(), X_actual.rotation());
  if (!normaliser_m) {
    e.err_pos_pct_reason = "undefined: the task has no desired hand pose to normalise by";
  } else if (*normaliser_m <= kSamePosition_m) {
    e.err_pos_pct_reason = "undefined: the desired and initial hand positions coincide (s_d = s_i)";
  } else {
    e.err_pos_pct = 100.0 * e.err_pos_m / *normaliser_m;
  }
  return e;
}

}  // namespace

PoseError ReachedPoseError(const Pose& X_OH_desired, const Pose& X_OH_reached,
                           const Pose& X_OH_initial) {
  return Compare(X_OH_desired, X_OH_reached,
                 Distance(X_OH_desired.translation(), X_OH_initial.translation()));
}

PoseError SetupPoseError(const Pose& X_OH_initial, const Pose& X_OH_setup,
                         const std::optional<Pose>& X_OH_desired) {
  std::optional<double> normaliser;
  if (X_OH_desired) normaliser = Distance(X_OH_desired->translation(), X_OH_initial.translation());
  return Compare(X_OH_initial, X_OH_setup, normaliser);
}

std::optional<double> Progress(const Pose& X_OH_initial, const Pose& X_OH_desired,
                               const PoseError& reached) {
  const PoseError start = ReachedPoseError(X_OH_desired, X_OH_initial, X_OH_initial);
  constexpr double kNoChange_m = 1e-4, kNoChange_pct = 0.05;  // a change the task does not ask for
  std::optional<double> left;
  if (start.err_pos_m > kNoChange_m) left = reached.err_pos_m / start.err_pos_m;
  if (start.err_or_pct > kNoChange_pct)
    left = std::max(left.value_or(0.0), reached.err_or_pct / start.err_or_pct);
  if (!left) return std::nullopt;
  return 1.0 - *left;
}

bool SetupDiscarded(const PoseError& setup, double limit_pct) {
  return setup.err_or_pct > limit_pct || (setup.err_pos_pct && *setup.err_pos_pct > limit_pct);
}

std::string SetupDiscardReason(const std::optional<double>& err_pos_pct, double err_or_pct,
                               double limit_pct) {
  std::ostringstream cause;
  cause.precision(3);
  cause << "setup error above " << limit_pct << " %: position ";
  if (err_pos_pct) {
    cause << *err_pos_pct << " %";
  } else {
    cause << "n/a";
  }
  cause << ", orientation " << err_or_pct << " %";
  return cause.str();
}

}  // namespace ihm::scoring
