#include "sim/rest_judge.h"

#include <utility>

#include <Eigen/Geometry>

#include "core/check.h"

namespace ihm::sim {

RestJudge::RestJudge(std::vector<Drift> drifts, double window_s, double dt_s)
    : drifts_(std::move(drifts)), half_s_(window_s / 2), dt_s_(dt_s) {
  IHM_DEMAND(window_s > 0.0 && dt_s > 0.0);
}

void RestJudge::StartWindow(double t_s, const std::vector<Pose>& poses) {
  anchors_ = poses;
  half_start_s_ = t_s;
  const std::size_t n = poses.size();
  sum_m_.assign(n, Eigen::Vector3d::Zero());
  sum_rad_.assign(n, Eigen::Vector3d::Zero());
  previous_mean_m_.assign(n, Eigen::Vector3d::Zero());
  previous_mean_rad_.assign(n, Eigen::Vector3d::Zero());
  samples_ = 0;
  has_previous_ = false;
}

bool RestJudge::Observe(double t_s, const std::vector<Pose>& poses) {
  IHM_DEMAND(poses.size() == drifts_.size());
  if (anchors_.empty()) {
    StartWindow(t_s, poses);
    return false;
  }
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const Eigen::Vector3d offset_m = poses[i].translation() - anchors_[i].translation();
    const Eigen::AngleAxisd turn(anchors_[i].rotation().inverse() * poses[i].rotation());
    const Eigen::Vector3d offset_rad = turn.angle() * turn.axis();
    if (offset_m.norm() > kJitterTimesDrift * drifts_[i].position_m ||
        offset_rad.norm() > kJitterTimesDrift * drifts_[i].rotation_rad) {
      StartWindow(t_s, poses);  // it moved: rest begins again from here
      return false;
    }
    sum_m_[i] += offset_m;
    sum_rad_[i] += offset_rad;
  }
  ++samples_;
  if (t_s - half_start_s_ < half_s_ - 0.5 * dt_s_) return false;

  // A half is over: its mean against the half before.
  bool resting = has_previous_;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const Eigen::Vector3d mean_m = sum_m_[i] / samples_, mean_rad = sum_rad_[i] / samples_;
    resting = resting && (mean_m - previous_mean_m_[i]).norm() <= drifts_[i].position_m / 2 &&
              (mean_rad - previous_mean_rad_[i]).norm() <= drifts_[i].rotation_rad / 2;
    previous_mean_m_[i] = mean_m;
    previous_mean_rad_[i] = mean_rad;
    sum_m_[i].setZero();
    sum_rad_[i].setZero();
  }
  has_previous_ = true;
  samples_ = 0;
  half_start_s_ = t_s;
  return resting;
}

}  // namespace ihm::sim
