#include "sweep/checked_trial.h"

#include "strategies/strategy.h"

namespace ihm::sweep {

void ApplyVerdict(const rules::Verdict& verdict, TrialRecord* record) {
  if (record->outcome &&
      (*record->outcome == Outcome::kError || *record->outcome == Outcome::kDiscarded ||
       *record->outcome == Outcome::kInfeasible)) {
    return;
  }
  for (const auto& v : verdict.violations)
    record->violations.push_back({v.rule, v.t_start_s, v.sentence});
  if (!verdict.violations.empty()) {
    record->outcome = Outcome::kViolation;
    record->cause = verdict.violations.front().rule + ": " + verdict.violations.front().sentence;
  } else if (verdict.dropped_at_s) {
    record->outcome = Outcome::kDropped;
    record->cause = "the object left the hand at " + std::to_string(*verdict.dropped_at_s) + " s";
  } else {
    record->outcome = Outcome::kSuccess;
  }
}

TrialRecord RunCheckedTrial(const Task& task, const Scene& scene, const std::string& strategy_name,
                            const nlohmann::ordered_json& params,
                            const strategies::TrialOptions& options, MeshCache& meshes,
                            const sim::WorldMaker& worlds, scoring::TrialScorer& scorer) {
  auto strategy = strategies::MakeStrategy(strategy_name, params, "strategy");
  auto make_world = [&](const sim::WorldSpec& spec) { return worlds.Make(scene.engine, spec); };
  // The rules read the log as written, kept in memory: reading the file back cost a Box2D
  // trial a third of its time and a Bullet trial a fifth.
  strategies::TrialLog log;
  TrialRecord record =
      strategies::RunTrial(task, scene, *strategy, params, make_world, options, meshes, &log);
  ApplyVerdict(rules::CheckSteps(log.header, log.steps), &record);
  scorer.Score(task, &record, std::filesystem::current_path());
  return record;
}

}  // namespace ihm::sweep
