#pragma once
// Toss and catch (the paper's rules allow free flight caught again): for a turn of the grasp
// about its axis by θ, the hand throws the object up while spinning it about the grasp axis,
// opens, follows the grasp point along the flight the release state predicts (ballistic centre
// of mass, constant spin), and closes when the object has turned θ in the open hand, led by the
// pads' closing time; then it brakes to rest for the final hold.
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "core/pose.h"
#include "strategies/strategy.h"

namespace ihm::strategies {

class TossStrategy final : public Strategy {
 public:
  struct Params {
    double flight_s = 0.25;   // the planned time in the air
    double throw_s = 0.2;     // accelerating to the release speed and spin
    double lead_s = 0.02;     // closing starts this long before the turn is reached
    double brake_s = 0.4;     // from the catch to rest
  };
  explicit TossStrategy(Params params) : params_(params) {}
  static std::unique_ptr<TossStrategy> FromParams(const nlohmann::ordered_json& params, const std::string& where);

  std::string name() const override { return "toss"; }
  std::optional<std::string> Plan(const TrialContext& context) override;
  bool Act(const TrialContext& context, double t_s) override;

 private:
  enum class Stage { kThrow, kFlight, kCatch, kBrake, kDone };
  // Where the object is predicted t seconds after the release, from its state then.
  Pose PredictedObject(double t) const;

  Params params_;
  Stage stage_ = Stage::kThrow;
  double stage_start_s_ = 0.0;
  double target_turn_rad_ = 0.0;  // of the object in the hand frame, about z
  Eigen::Vector3d com_O_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d throw_velocity_W_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d spin_axis_W_ = Eigen::Vector3d::UnitZ();
  double spin_rad_s_ = 0.0;
  Pose X_WH_start_;
  // The release: the object's pose and velocities, and where the hand was in the object frame.
  Pose X_WO_release_, X_WH_release_, X_HO_release_;
  Eigen::Vector3d v_com_W_ = Eigen::Vector3d::Zero(), omega_W_ = Eigen::Vector3d::Zero();
  Pose X_WO_previous_;
  double previous_t_s_ = -1.0;
  double last_turn_rad_ = 0.0;
  double release_t_s_ = 0.0;
  Eigen::Vector3d catch_position_W_ = Eigen::Vector3d::Zero(), catch_velocity_W_ = Eigen::Vector3d::Zero();
};

}  // namespace ihm::strategies
