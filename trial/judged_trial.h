#pragma once
// One trial as ihmbench runs it everywhere (run, sweep, demo): the protocol in a simulated world
// with its log kept, the rule checker on that log, the metrics, and the judge's outcome.
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "core/scene.h"
#include "core/task.h"
#include "core/task_assets.h"
#include "core/trial.h"
#include "scoring/trial_scorer.h"
#include "sim/world_factory.h"
#include "trial/protocol.h"

namespace ihm::trial {

// Runs, checks, scores and judges one trial in a world `worlds` makes. Throws InputError for bad
// input (scene, params); the trial's own failures are outcomes.
TrialRecord RunJudgedTrial(const Task& task, const Scene& scene, const std::string& strategy,
                           const nlohmann::ordered_json& params, const TrialOptions& options,
                           MeshCache& meshes, const sim::WorldMaker& worlds,
                           scoring::TrialScorer& scorer);

}  // namespace ihm::trial
