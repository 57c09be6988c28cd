#pragma once
// Test helper: a trial run by the protocol alone (no rules, no metrics), its record carrying the
// outcome the protocol's stop gives by itself (trial::OutcomeOf), none when it ran to the end.
#include <utility>

#include "core/trial.h"
#include "trial/judge.h"
#include "trial/protocol.h"

namespace ihm::testing {

inline TrialRecord RunProtocolRecord(const Task& task, const Scene& scene,
                                     strategies::Strategy& strategy,
                                     const nlohmann::ordered_json& params,
                                     const trial::WorldFactory& make_world,
                                     const trial::TrialOptions& options, MeshCache& meshes,
                                     trial::TrialLog* kept = nullptr) {
  trial::ProtocolRun run =
      trial::RunProtocol(task, scene, strategy, params, make_world, options, meshes, kept);
  if (run.stop) {
    run.record.outcome = trial::OutcomeOf(run.stop->stop);
    run.record.cause = run.stop->why;
  }
  return std::move(run.record);
}

}  // namespace ihm::testing
