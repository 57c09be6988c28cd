#include "strategies/scripted_strategy.h"

#include <cmath>
#include <numbers>

#include "core/input_error.h"

namespace ihm::strategies {

std::unique_ptr<ScriptedStrategy> ScriptedStrategy::FromParams(const nlohmann::ordered_json& params,
                                                               const std::string& where) {
  auto fail = [&](const std::string& field, const std::string& problem) {
    throw InputError(where, "strategy.params." + field, problem);
  };
  if (!params.is_object() || !params.contains("keyframes") || !params["keyframes"].is_array()) {
    fail("keyframes", "missing (expected a list of {t_s, translate_m, rotate_deg, grip_force_n})");
  }
  std::vector<Keyframe> keyframes;
  double last_t = 0.0;
  const auto& list = params["keyframes"];
  for (std::size_t i = 0; i < list.size(); ++i) {
    const auto& k = list[i];
    const std::string field = "keyframes[" + std::to_string(i) + "]";
    if (!k.is_object()) fail(field, "expected an object");
    Keyframe frame;
    if (!k.contains("t_s") || !k["t_s"].is_number() || !std::isfinite(k["t_s"].get<double>())) fail(field + ".t_s", "expected a number");
    frame.t_s = k["t_s"].get<double>();
    if (frame.t_s < last_t) fail(field + ".t_s", "keyframes must not go back in time");
    last_t = frame.t_s;
    auto vec3 = [&](const char* key, Eigen::Vector3d* out) {
      if (!k.contains(key)) return;
      const auto& v = k[key];
      if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number()) {
        fail(field + "." + key, "expected an array of 3 numbers");
      }
      *out = {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
      if (!out->allFinite()) fail(field + "." + key, "not finite");
    };
    vec3("translate_m", &frame.translate_m);
    Eigen::Vector3d deg = Eigen::Vector3d::Zero();
    vec3("rotate_deg", &deg);
    const Eigen::Vector3d rad = deg * std::numbers::pi / 180.0;
    frame.rotate = Eigen::AngleAxisd(rad.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rad.y(), Eigen::Vector3d::UnitY()) *
                   Eigen::AngleAxisd(rad.x(), Eigen::Vector3d::UnitX());
    if (k.contains("teleport_m")) {
      Eigen::Vector3d jump = Eigen::Vector3d::Zero();
      vec3("teleport_m", &jump);
      frame.teleport_m = jump;
    }
    if (k.contains("grip_force_n")) {
      if (!k["grip_force_n"].is_number() || k["grip_force_n"].get<double>() < 0) fail(field + ".grip_force_n", "expected a number >= 0");
      frame.grip_force_n = k["grip_force_n"].get<double>();
    }
    keyframes.push_back(frame);
  }
  if (keyframes.empty()) fail("keyframes", "must list at least one keyframe");
  return std::make_unique<ScriptedStrategy>(std::move(keyframes));
}

void ScriptedStrategy::Plan(const TrialContext& context) {
  X_WH_start_ = context.world->hand_pose(0);
  grip_force_n_ = context.grip_force_n;
  teleports_done_ = 0;
}

bool ScriptedStrategy::Act(const TrialContext& context, double t_s) {
  // The keyframe pair around t (a virtual keyframe at t = 0 holds the start pose).
  Keyframe before;
  const Keyframe* after = &keyframes_.front();
  for (const Keyframe& k : keyframes_) {
    if (k.t_s <= t_s) {
      before = k;
      if (k.grip_force_n) grip_force_n_ = *k.grip_force_n;
    }
  }
  for (const Keyframe& k : keyframes_) {
    if (k.t_s > t_s) {
      after = &k;
      break;
    }
  }
  // Teleports fire once, in keyframe order, at the first step at or after their time.
  for (std::size_t i = teleports_done_; i < keyframes_.size() && keyframes_[i].t_s <= t_s; ++i, ++teleports_done_) {
    if (keyframes_[i].teleport_m) {
      const Pose X_WO = context.world->object_pose();
      context.world->TeleportObject(Pose(X_WO.translation() + *keyframes_[i].teleport_m, X_WO.rotation()));
    }
  }
  const bool done = t_s >= keyframes_.back().t_s;
  double alpha = 1.0;
  if (!done && after->t_s > before.t_s) alpha = (t_s - before.t_s) / (after->t_s - before.t_s);
  const Keyframe& to = done ? keyframes_.back() : *after;
  const Eigen::Vector3d translate = before.translate_m + alpha * (to.translate_m - before.translate_m);
  const Eigen::Quaterniond rotate = before.rotate.slerp(alpha, to.rotate);
  // Move about the hand's own origin: rotate it in place, then translate, both in world axes.
  const Pose X_WH(X_WH_start_.translation() + translate, rotate * X_WH_start_.rotation());
  context.world->Command(0, {X_WH, grip_force_n_});
  return !done;
}

}  // namespace ihm::strategies
