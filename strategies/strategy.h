#pragma once
// What a strategy is: it plans (timed by the wall clock) from a read-only view of the world, then
// acts every step of the execution phase (timed in simulated seconds) by commanding its hands.
#include <memory>
#include <optional>
#include <random>
#include <string>

#include <nlohmann/json.hpp>

#include "core/task.h"
#include "core/task_assets.h"
#include "sim/world.h"

namespace ihm::strategies {

// What a strategy plans with: the task, the world read-only (the scene at the start of
// execution: poses, fixtures, the hands' grippers and arms, gravity) and the trial's generator.
struct PlanContext {
  const Task& task;
  const sim::WorldView& world;
  double grip_force_n;  // the trial's grip (N)
  MeshCache& meshes;    // the trial's, so a plan loads the object's mesh once a process
  // The trial's planning stream (seeded from the trial's seed and index): every random choice a
  // plan makes, a motion planner's seed included, draws from it, so a trial replays exactly.
  std::mt19937_64& rng;
};

// What a strategy sees at each step of execution.
struct Observation {
  double t_s;  // since execution began
  const sim::WorldView& world;
};

// What a strategy may do while it acts: command its hands (the world holds each command within
// the hardware's limits), or intervene.
class CommandSink {
 public:
  virtual ~CommandSink() = default;
  virtual void Command(int hand, const sim::HandCommand& command) = 0;
  // Moves the object to X_WO at once: the intervention the protocol forbids (R-intervene). It
  // exists so the rule checker can be shown to catch it (scenes/cheats/); the trial record lists
  // every use under "interventions".
  virtual void Intervene(const Pose& X_WO) = 0;
};

class Strategy {
 public:
  virtual ~Strategy() = default;
  virtual std::string name() const = 0;
  // Before execution; the trial times it as planning. Returns why the strategy cannot attempt
  // the task's change (the trial's outcome is then `infeasible`), or nothing.
  virtual std::optional<std::string> Plan(const PlanContext& context) {
    (void)context;
    return std::nullopt;
  }
  // One step of execution: command the hands through `commands`, return false when done.
  virtual bool Act(const Observation& now, CommandSink& commands) = 0;
  // Of Plan's time, what was offline work (a graph built or read once per object); the trial
  // reports it as times.offline_s and the rest as times.plan_s.
  virtual double offline_s() const { return 0.0; }
  // Planning done while acting (a move planned when it starts, from the grasp observed then), in
  // wall seconds; the trial adds it to times.plan_s.
  virtual double execution_plan_s() const { return 0.0; }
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
// (strategies/pivot_strategy.h), "push" (strategies/push_strategy.h), "bimanual"
// (strategies/bimanual_strategy.h), "toss" (strategies/toss_strategy.h), "auto"
// (strategies/auto_strategy.h) or "dmg" (strategies/dmg_strategy.h). Throws InputError naming
// `where` and the field for an unknown name or bad params.
std::unique_ptr<Strategy> MakeStrategy(const std::string& name,
                                       const nlohmann::ordered_json& params,
                                       const std::string& where);

}  // namespace ihm::strategies
