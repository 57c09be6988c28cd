#pragma once
// What a strategy is: it plans (timed by the wall clock) and then acts on the world every step
// of the execution phase (timed in simulated seconds), through sim::World only.
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "core/task.h"
#include "core/task_assets.h"
#include "sim/world.h"

namespace ihm::strategies {

// What a strategy knows about its trial.
struct TrialContext {
  const Task* task = nullptr;
  sim::World* world = nullptr;
  Pose X_WO_setup;  // the object's pose at the start of execution
  double grip_force_n = 0.0;
  MeshCache* meshes = nullptr;  // the trial's, so a plan loads the object's mesh once a process
  Eigen::Vector3d gravity_W{0.0, 0.0, -9.81};  // the scene's (m/s², world frame)
};

class Strategy {
 public:
  virtual ~Strategy() = default;
  virtual std::string name() const = 0;
  // Before execution; the runner times it as planning. Returns why the strategy cannot attempt
  // the task's change (the trial's outcome is then `infeasible`), or nothing.
  virtual std::optional<std::string> Plan(const TrialContext& context) {
    (void)context;
    return std::nullopt;
  }
  // One step of execution at t_s seconds since it began: command the world, return false when done.
  virtual bool Act(const TrialContext& context, double t_s) = 0;
  // Of Plan's time, what was offline work (a graph built or read once per object); the trial
  // reports it as times.offline_s and the rest as times.plan_s.
  virtual double offline_s() const { return 0.0; }
  // What the strategy did, for the trial record's extra "strategy_report" (null: nothing to say).
  virtual nlohmann::ordered_json report() const { return nullptr; }
  // Every parameter the strategy takes with the value in force, given or default (null: chosen
  // when planning); what `ihmbench strategies` lists.
  const nlohmann::ordered_json& parameters() const { return parameters_; }

 protected:
  nlohmann::ordered_json parameters_ = nlohmann::ordered_json::object();
};

// The strategies MakeStrategy knows, in the order `ihmbench strategies` lists them.
inline constexpr const char* kStrategyNames[] = {"hold",     "scripted", "pivot", "push",
                                                 "bimanual", "toss",     "auto",  "dmg"};

// "hold" (does nothing), "scripted" (timed hand and finger commands from params), "pivot"
// (strategies/pivot_strategy.h), "push" or "bimanual" (strategies/push_strategy.h), "toss"
// (strategies/toss_strategy.h), "auto" (strategies/auto_strategy.h) or "dmg"
// (strategies/dmg_strategy.h). Throws
// InputError naming `where` and the field for an unknown name or bad params.
std::unique_ptr<Strategy> MakeStrategy(const std::string& name,
                                       const nlohmann::ordered_json& params,
                                       const std::string& where);

}  // namespace ihm::strategies
