#pragma once
#include <optional>
#include <string>

#include "core/pose.h"

namespace ihm::scoring {

// The paper's hand-pose errors (Eq. 1–3), in SI units and percent.
struct PoseError {
  double err_pos_m = 0.0;             // ‖s_d − s_r‖
  std::optional<double> err_pos_pct;  // 100 ‖s_d − s_r‖ / ‖s_d − s_i‖; empty when s_d = s_i
  std::string err_pos_pct_reason;  // why it is empty
  double err_or_pct = 0.0;         // 100 min(‖q_d − q_r‖, ‖q_d + q_r‖) / √2
};

// Error of the reached hand pose H_r against the desired H_d; H_i normalises err_pos%.
PoseError ReachedPoseError(const Pose& X_OH_desired, const Pose& X_OH_reached,
                           const Pose& X_OH_initial);

// How much of the change H_i → H_d a reached pose made: 1 − the larger share of the change still
// left, over the parts the task changes (position by more than 0.1 mm, orientation by more than
// 0.05 % of Eq. 3): 1 at H_d, 0 as far from H_d as H_i is, negative farther. Empty for a task
// that changes neither.
std::optional<double> Progress(const Pose& X_OH_initial, const Pose& X_OH_desired,
                               const PoseError& reached);

// Setup error of the "human-setup" pose Ĥ_i against the task's H_i (paper Sec. II-B):
// err_pos = ‖s_i − ŝ_i‖, err_pos% = 100 ‖s_i − ŝ_i‖ / ‖s_d − s_i‖, err_or% = Eq. 3 (Ĥ_i, H_i).
// Without H_d (a Level II task) err_pos% is empty.
PoseError SetupPoseError(const Pose& X_OH_initial, const Pose& X_OH_setup,
                         const std::optional<Pose>& X_OH_desired);

// The paper's discard rule: either setup percentage above 10 % discards the trial.
inline constexpr double kSetupDiscardPct = 10.0;
bool SetupDiscarded(const PoseError& setup, double limit_pct = kSetupDiscardPct);
// Why: "setup error above 10 %: position 12.5 %, orientation 0.31 %" (position "n/a" without H_d).
std::string SetupDiscardReason(const std::optional<double>& err_pos_pct, double err_or_pct,
                               double limit_pct = kSetupDiscardPct);

}  // namespace ihm::scoring
