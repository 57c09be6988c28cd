#include "strategies/scripted_strategy.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

#include "core/input_error.h"
#include "core/json_keys.h"

namespace ihm::strategies {

std::unique_ptr<ScriptedStrategy> ScriptedStrategy::FromParams(const nlohmann::ordered_json& params,
                                                               const std::string& where) {
  auto fail = [&](const std::string& field, const std::string& problem) {
    throw InputError(where, "strategy.params." + field, problem);
  };
  if (!params.is_object() || !params.contains("keyframes") || !params["keyframes"].is_array()) {
    fail("keyframes", "missing (expected a list of {t_s, translate_m, rotate_deg, grip_force_n})");
  }
  RejectUnknownKeys(params, {"keyframes"}, where, "strategy.params");
  std::vector<Keyframe> keyframes;
  const auto& list = params["keyframes"];
  for (std::size_t i = 0; i < list.size(); ++i) {
    const auto& k = list[i];
    const std::string field = "keyframes[" + std::to_string(i) + "]";
    if (!k.is_object()) fail(field, "expected an object");
    RejectUnknownKeys(k, {"hand", "t_s", "translate_m", "rotate_deg", "teleport_m", "grip_force_n"},
                      where, "strategy.params." + field);
    Keyframe frame;
    if (k.contains("hand")) {
      const auto& hand = k["hand"];
      // Read as an integer only when it is one in range: 4294967296 would wrap to hand 0.
      if (!hand.is_number_unsigned() ||
          hand.get<std::uint64_t>() > std::uint64_t(std::numeric_limits<int>::max())) {
        fail(field + ".hand", "expected a hand index >= 0, got " + hand.dump());
      }
      frame.hand = hand.get<int>();
    }
    if (!k.contains("t_s") || !k["t_s"].is_number() || !std::isfinite(k["t_s"].get<double>()))
      fail(field + ".t_s", "expected a number");
    frame.t_s = k["t_s"].get<double>();
    if (frame.t_s < 0) fail(field + ".t_s", "must be >= 0");
    auto vec3 = [&](const char* key, Eigen::Vector3d* out) {
      if (!k.contains(key)) return;
      const auto& v = k[key];
      if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() ||
          !v[2].is_number()) {
        fail(field + "." + key, "expected an array of 3 numbers");
      }
      *out = {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
      if (!out->allFinite()) fail(field + "." + key, "not finite");
    };
    vec3("translate_m", &frame.translate_m);
    Eigen::Vector3d deg = Eigen::Vector3d::Zero();
    vec3("rotate_deg", &deg);
    const Eigen::Vector3d rad = deg * std::numbers::pi / 180.0;
    frame.rotate = Eigen::AngleAxisd(rad.z(), Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(rad.y(), Eigen::Vector3d::UnitY()) *
                   Eigen::AngleAxisd(rad.x(), Eigen::Vector3d::UnitX());
    if (k.contains("teleport_m")) {
      Eigen::Vector3d jump = Eigen::Vector3d::Zero();
      vec3("teleport_m", &jump);
      frame.teleport_m = jump;
    }
    if (k.contains("grip_force_n")) {
      if (!k["grip_force_n"].is_number() || k["grip_force_n"].get<double>() < 0)
        fail(field + ".grip_force_n", "expected a number >= 0");
      frame.grip_force_n = k["grip_force_n"].get<double>();
    }
    keyframes.push_back(frame);
  }
  if (keyframes.empty()) fail("keyframes", "must list at least one keyframe");
  // Per hand, keyframes must not go back in time; the teleports fire in time order.
  std::map<int, double> last_t;
  for (std::size_t i = 0; i < keyframes.size(); ++i) {
    if (keyframes[i].t_s < last_t[keyframes[i].hand]) {
      fail("keyframes[" + std::to_string(i) + "].t_s",
           "keyframes of one hand must not go back in time");
    }
    last_t[keyframes[i].hand] = keyframes[i].t_s;
  }
  std::stable_sort(keyframes.begin(), keyframes.end(),
                   [](const Keyframe& a, const Keyframe& b) { return a.t_s < b.t_s; });
  return std::make_unique<ScriptedStrategy>(std::move(keyframes));
}

std::optional<std::string> ScriptedStrategy::Plan(const PlanContext& context) {
  tracks_.clear();
  tracks_[0];  // hand 0 always follows, even without keyframes of its own
  for (const Keyframe& k : keyframes_) tracks_[k.hand].keyframes.push_back(k);
  for (auto& [hand, track] : tracks_) {
    if (hand >= context.world.hand_count()) {
      throw InputError("scripted", "strategy.params.keyframes",
                       "a keyframe moves hand " + std::to_string(hand) + ", but the scene has " +
                           std::to_string(context.world.hand_count()) + " hand(s)");
    }
    track.X_WH_start = context.world.hand_pose(hand);
    track.grip_force_n = hand == 0 ? context.grip_force_n : 0.0;
  }
  teleports_done_ = 0;
  return std::nullopt;
}

void ScriptedStrategy::Follow(CommandSink& commands, int hand, Track& track, double t_s) const {
  if (track.keyframes.empty()) {
    commands.Command(hand, {track.X_WH_start, track.grip_force_n});
    return;
  }
  // The keyframe pair around t (a virtual keyframe at t = 0 holds the start pose).
  Keyframe before;
  const Keyframe* after = nullptr;
  for (const Keyframe& k : track.keyframes) {
    if (k.t_s <= t_s) {
      before = k;
      if (k.grip_force_n) track.grip_force_n = *k.grip_force_n;
    } else if (after == nullptr) {
      after = &k;
    }
  }
  double alpha = 1.0;
  const Keyframe& to = after != nullptr ? *after : track.keyframes.back();
  if (after != nullptr && after->t_s > before.t_s)
    alpha = (t_s - before.t_s) / (after->t_s - before.t_s);
  if (after == nullptr) before = to;
  const Eigen::Vector3d translate =
      before.translate_m + alpha * (to.translate_m - before.translate_m);
  const Eigen::Quaterniond rotate = before.rotate.slerp(alpha, to.rotate);
  // Move about the hand's own origin: rotate it in place, then translate, both in world axes.
  const Pose X_WH(track.X_WH_start.translation() + translate, rotate * track.X_WH_start.rotation());
  commands.Command(hand, {X_WH, track.grip_force_n});
}

bool ScriptedStrategy::Act(const Observation& now, CommandSink& commands) {
  const double t_s = now.t_s;
  // Teleports fire once, in keyframe order, at the first step at or after their time.
  for (std::size_t i = teleports_done_; i < keyframes_.size() && keyframes_[i].t_s <= t_s;
       ++i, ++teleports_done_) {
    if (keyframes_[i].teleport_m) {
      const Pose X_WO = now.world.object_pose();
      commands.Intervene(Pose(X_WO.translation() + *keyframes_[i].teleport_m, X_WO.rotation()));
    }
  }
  for (auto& [hand, track] : tracks_) Follow(commands, hand, track, t_s);
  double last = 0.0;
  for (const Keyframe& k : keyframes_) last = std::max(last, k.t_s);
  return t_s < last;
}

}  // namespace ihm::strategies
