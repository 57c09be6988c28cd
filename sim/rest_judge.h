#pragma once
// When a world may stop integrating (PhysicsSettings::sleep_at_rest_s): judged on where the bodies
// are, not on their speed. A firm grasp's contact solver jitters: bodies shake by tens of
// micrometres around a pose they keep, at speeds above any useful threshold. Rest is when the
// means of each watched pose over the window's two halves differ by at most half its drift (a
// drift a window), and no pose strays farther than kJitterTimesDrift drifts from where it was
// when the window began. A slip or a creep moves the mean; the jitter does not.
#include <vector>

#include <Eigen/Core>

#include "core/pose.h"

namespace ihm::sim {

class RestJudge {
 public:
  // How far the mean of a watched pose may move in a window and still count as resting.
  struct Drift {
    double position_m;
    double rotation_rad;
  };
  static constexpr double kJitterTimesDrift = 3.0;

  // `window_s` > 0: the rest window (two halves); `drifts`: one per watched pose.
  RestJudge(std::vector<Drift> drifts, double window_s, double dt_s);

  // The watched poses at the end of a step; true when they have been at rest for a window.
  bool Observe(double t_s, const std::vector<Pose>& poses);
  // Starts over (a command changed, or a body was moved by hand).
  void Restart() { anchors_.clear(); }

 private:
  void StartWindow(double t_s, const std::vector<Pose>& poses);

  std::vector<Drift> drifts_;
  double half_s_;
  double dt_s_;
  std::vector<Pose> anchors_;  // the poses when the window began
  double half_start_s_ = 0.0;
  // Per pose, the sums of its offsets from its anchor over the current half (position, rotation
  // vector), and the mean of the half before (none yet after a restart).
  std::vector<Eigen::Vector3d> sum_m_, sum_rad_, previous_mean_m_, previous_mean_rad_;
  int samples_ = 0;
  bool has_previous_ = false;
};

}  // namespace ihm::sim
