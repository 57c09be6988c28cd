#pragma once
// One trial as ihmbench runs it everywhere (run, sweep, demo): simulated in Bullet with its log,
// judged by the rule checker on that log, then scored.
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "core/scene.h"
#include "core/task.h"
#include "core/task_assets.h"
#include "core/trial.h"
#include "rules/rule_checker.h"
#include "scoring/trial_scorer.h"
#include "sim/world_factory.h"
#include "strategies/trial_runner.h"

namespace ihm::sweep {

// The verdict becomes the outcome: violation beats dropped beats success. An error, a discarded
// setup or an infeasible plan stays what it was.
void ApplyVerdict(const rules::Verdict& verdict, TrialRecord* record);

// Runs, checks and scores one trial in a world `worlds` makes. Throws InputError for bad input
// (scene, params); the trial's own failures are outcomes.
TrialRecord RunCheckedTrial(const Task& task, const Scene& scene, const std::string& strategy,
                            const nlohmann::ordered_json& params,
                            const strategies::TrialOptions& options, MeshCache& meshes,
                            const sim::WorldMaker& worlds, scoring::TrialScorer& scorer);

}  // namespace ihm::sweep
