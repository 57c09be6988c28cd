// ihmbench compare: are two result sets the same trials with the same results? Records pair up by
// their sweep id (else task, scene, strategy, seed and trial); the planner's wall-clock times
// (times.plan_s, and times.offline_s: a graph built or read from the cache) are the fields allowed
// to differ, since no two runs measure them alike.
#include <cstdio>
#include <map>

#include "apps/commands.h"
#include "core/input_error.h"
#include "core/trial.h"
#include "sweep/results_file.h"

namespace ihm::apps {
namespace {

std::string KeyOf(const TrialRecord& r) {
  const std::string id = sweep::SweepIdOf(r);
  if (!id.empty()) return id;
  return r.task + "|" + r.scene + "|" + r.strategy_name + "|" + r.strategy_params.dump() + "|" +
         std::to_string(r.seed.value_or(-1)) + "|" + std::to_string(r.trial.value_or(-1));
}

std::map<std::string, std::string> Load(const std::string& file) {
  std::map<std::string, std::string> out;
  std::vector<int> lines;
  const std::vector<TrialRecord> records = ReadTrials(file, &lines);
  for (std::size_t i = 0; i < records.size(); ++i) {
    TrialRecord r = records[i];
    r.times.plan_s.reset();
    r.times.offline_s.reset();
    const auto [it, inserted] = out.emplace(KeyOf(r), TrialToJsonLine(r));
    if (!inserted)
      throw InputError(file + ":" + std::to_string(lines[i]), "", "the same trial twice");
  }
  return out;
}

}  // namespace

int RunCompare(const CompareCommandOptions& options) {
  const auto a = Load(options.a), b = Load(options.b);
  int only_a = 0, only_b = 0, differ = 0;
  for (const auto& [key, line] : a) {
    const auto it = b.find(key);
    if (it == b.end()) {
      ++only_a;
    } else if (it->second != line) {
      if (++differ <= 3)
        std::printf("differs: %s\n  %s\n  %s\n", key.c_str(), line.substr(0, 300).c_str(),
                    it->second.substr(0, 300).c_str());
    }
  }
  for (const auto& [key, line] : b) only_b += !a.count(key);
  if (only_a + only_b + differ == 0) {
    std::printf("same: %zu trials with the same results (times.plan_s and offline_s aside)\n",
                a.size());
    return 0;
  }
  std::printf("%d trials differ, %d only in %s, %d only in %s\n", differ, only_a, options.a.c_str(),
              only_b, options.b.c_str());
  return 3;
}

}  // namespace ihm::apps
