#include "rules/hardware_audit.h"

#include <cmath>
#include <map>
#include <vector>

#include <Eigen/Geometry>

namespace ihm::rules {
namespace {

// A hand's figures as the header gives them; unlimited ones (null) stay absent.
struct HandLimits {
  std::optional<double> speed_m_s, accel_m_s2, angular_speed_rad_s, finger_speed_m_s, reach_m;
  std::optional<Eigen::Vector3d> base_W;
};

std::optional<double> Figure(const nlohmann::ordered_json& hand, const char* key) {
  if (!hand.contains(key) || !hand[key].is_number()) return std::nullopt;
  return hand[key].get<double>();
}

std::map<int, HandLimits> LimitsOf(const nlohmann::ordered_json& hands) {
  std::map<int, HandLimits> out;
  for (std::size_t k = 0; k < hands.size(); ++k) {
    const auto& h = hands[k];
    if (!h.is_object()) continue;
    HandLimits l;
    l.speed_m_s = Figure(h, "speed_m_s");
    l.accel_m_s2 = Figure(h, "accel_m_s2");
    l.angular_speed_rad_s = Figure(h, "angular_speed_rad_s");
    l.finger_speed_m_s = Figure(h, "finger_speed_m_s");
    l.reach_m = Figure(h, "reach_m");
    if (h.contains("base_pose") && h["base_pose"].is_object() &&
        h["base_pose"].contains("position")) {
      const auto& p = h["base_pose"]["position"];
      if (p.is_array() && p.size() == 3 && p[0].is_number() && p[1].is_number() &&
          p[2].is_number()) {
        l.base_W = Eigen::Vector3d(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
      }
    }
    out[static_cast<int>(k)] = l;
  }
  return out;
}

// Keeps the largest value seen and when.
struct Peak {
  double value = 0.0, t_s = 0.0;
  void See(double v, double t) {
    if (v > value) value = v, t_s = t;
  }
};

}  // namespace

HardwareAudit AuditHardware(const LogHeader& header, const std::vector<LogStep>& steps,
                            const AuditTolerance& tolerance) {
  HardwareAudit audit;
  const auto found = header.extra.find("hardware");
  if (found == header.extra.end() || !found->is_object() || !found->contains("hands") ||
      !(*found)["hands"].is_array()) {
    audit.unaudited =
        "the log's header gives no hardware figures (\"hardware\"): nothing to audit against";
    return audit;
  }
  audit.ideal = found->contains("limits") && (*found)["limits"] == "none";
  const std::map<int, HandLimits> limits = LimitsOf((*found)["hands"]);
  for (const auto& [index, l] : limits) {
    const int hand =
        index;  // a copy: lambdas may not capture a structured binding before C++20's clang 16
    const std::string palm = "hand" + std::to_string(hand) + "/palm";
    Peak speed, accel, turn, pads, reach;
    // The palm's velocity between consecutive steps, at the middle of each interval.
    struct Velocity {
      double t_s;
      Eigen::Vector3d v_W;
    };
    std::vector<Velocity> velocities;
    const LogStep* previous = nullptr;
    for (const LogStep& step : steps) {
      // From the initial hold on: at setup a person places the object in the hand (and holds it
      // while real pads close), which the rules do not judge either.
      if (step.phase == Phase::kSetup) continue;
      const auto at = step.X_WB.find(palm);
      if (at == step.X_WB.end()) continue;
      const Pose& X = at->second;
      if (l.base_W) reach.See((X.translation() - *l.base_W).norm(), step.t_s);
      if (previous != nullptr && step.t_s > previous->t_s) {
        const double dt = step.t_s - previous->t_s;
        const Pose& X_prev = previous->X_WB.at(palm);
        const Eigen::Vector3d v = (X.translation() - X_prev.translation()) / dt;
        speed.See(v.norm(), step.t_s);
        velocities.push_back({step.t_s - dt / 2, v});
        turn.See(X.rotation().angularDistance(X_prev.rotation()) / dt, step.t_s);
        // The pads' rate the way the drive moves them: closing while gripping, opening while open
        // (an object knocking gripping pads apart is the object's doing, as a force-controlled
        // drive yields to it).
        for (const GripperState& g : step.grippers) {
          if (g.hand != hand) continue;
          for (const GripperState& g0 : previous->grippers) {
            if (g0.hand != hand) continue;
            const double closing_m_s = (g0.width_m - g.width_m) / dt;
            pads.See(g0.force_n > 0.0 ? closing_m_s : -closing_m_s, step.t_s);
          }
        }
      }
      previous = &step;
    }
    // The acceleration over three intervals (30 ms at a log's 100 Hz): a contact's jolt of one
    // step is the contact's, not the arm's motion.
    for (std::size_t k = 3; k < velocities.size(); ++k) {
      const double span_s = velocities[k].t_s - velocities[k - 3].t_s;
      if (span_s > 0.0)
        accel.See((velocities[k].v_W - velocities[k - 3].v_W).norm() / span_s,
                  velocities[k].t_s - span_s / 2);
    }
    HandPeaks peaks;
    peaks.hand = hand;
    peaks.speed_m_s = speed.value;
    peaks.accel_m_s2 = accel.value;
    peaks.angular_speed_rad_s = turn.value;
    peaks.finger_speed_m_s = pads.value;
    if (l.base_W) peaks.from_base_m = reach.value;
    audit.hands.push_back(peaks);
    const auto check = [&](const char* name, const Peak& p, const std::optional<double>& allowed,
                           double share) {
      if (allowed && p.value > *allowed * (1.0 + share))
        audit.excesses.push_back({hand, name, p.value, *allowed, p.t_s});
    };
    check("speed", speed, l.speed_m_s, tolerance.speed);
    check("accel", accel, l.accel_m_s2, tolerance.accel);
    check("angular_speed", turn, l.angular_speed_rad_s, tolerance.angular_speed);
    check("finger_speed", pads, l.finger_speed_m_s, tolerance.finger_speed);
    check("reach", reach, l.reach_m, tolerance.reach);
  }
  return audit;
}

}  // namespace ihm::rules
