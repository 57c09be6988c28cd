#pragma once
#include <map>
#include <optional>
#include <vector>

#include "strategies/strategy.h"

namespace ihm::strategies {

// Timed keyframes for the hands (hand 0 unless a keyframe says "hand": k), from params:
//   {"keyframes": [{"t_s": 1.0, "translate_m": [0, 0, 0.05], "rotate_deg": [0, 0, 30],
//                   "grip_force_n": 15}, ...]}
// translate_m and rotate_deg (about the world x, y, z axes, applied in that order) move the hand
// from its pose at the start of execution; poses are interpolated linearly (slerp for rotation)
// between keyframes; grip_force_n (0 opens) holds from its keyframe on. "teleport_m": [dx, dy, dz]
// moves the object at once by that much (world axes) when its keyframe is reached: a forbidden
// intervention, for testing the rule checker. Each hand follows its own keyframes; a hand with
// none keeps its pose and grip. Execution ends at the last keyframe.
class ScriptedStrategy final : public Strategy {
 public:
  struct Keyframe {
    int hand = 0;
    double t_s = 0.0;
    Eigen::Vector3d translate_m = Eigen::Vector3d::Zero();
    Eigen::Quaterniond rotate = Eigen::Quaterniond::Identity();
    std::optional<double> grip_force_n;
    std::optional<Eigen::Vector3d> teleport_m;
  };

  ScriptedStrategy(std::vector<Keyframe> keyframes) : keyframes_(std::move(keyframes)) {}
  static std::unique_ptr<ScriptedStrategy> FromParams(const nlohmann::ordered_json& params,
                                                      const std::string& where);

  std::string name() const override { return "scripted"; }
  std::optional<std::string> Plan(const PlanContext& context) override;
  bool Act(const Observation& now, CommandSink& commands) override;

 private:
  // One hand's timeline: its keyframes in time order, its pose at the start, its current grip.
  struct Track {
    std::vector<Keyframe> keyframes;
    Pose X_WH_start;
    double grip_force_n = 0.0;
  };
  void Follow(CommandSink& commands, int hand, Track& track, double t_s) const;

  std::vector<Keyframe> keyframes_;
  std::map<int, Track> tracks_;
  std::size_t teleports_done_ = 0;  // keyframes whose teleport has happened
};

}  // namespace ihm::strategies
