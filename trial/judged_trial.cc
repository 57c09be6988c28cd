#include "trial/judged_trial.h"

#include "rules/rule_checker.h"
#include "strategies/strategy.h"
#include "trial/judge.h"

namespace ihm::trial {

TrialRecord RunJudgedTrial(const Task& task, const Scene& scene, const std::string& strategy_name,
                           const nlohmann::ordered_json& params, const TrialOptions& options,
                           MeshCache& meshes, const sim::WorldMaker& worlds,
                           scoring::TrialScorer& scorer) {
  auto strategy = strategies::MakeStrategy(strategy_name, params, "strategy");
  auto make_world = [&](const sim::WorldSpec& spec) { return worlds.Make(scene.engine, spec); };
  // The rules read the log as written, kept in memory: reading the file back cost a Box2D
  // trial a third of its time and a Bullet trial a fifth.
  TrialLog log;
  ProtocolRun run = RunProtocol(task, scene, *strategy, params, make_world, options, meshes, &log);
  // A trial stopped before its holds has nothing for the rules to judge (a fall is judged).
  const bool judged_by_rules = !run.stop || run.stop->stop == Stop::kFellAway;
  const rules::Verdict verdict =
      judged_by_rules ? rules::CheckSteps(log.header, log.steps) : rules::Verdict{};
  scorer.Score(task, &run.record, std::filesystem::current_path());
  Judge(run.stop, verdict, &run.record);
  return std::move(run.record);
}

}  // namespace ihm::trial
