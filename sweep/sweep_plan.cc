#include "sweep/sweep_plan.h"

#include <fnmatch.h>

#include <cstdio>
#include <set>

#include "core/input_error.h"
#include "core/sha256.h"
#include "strategies/strategy.h"

namespace ihm::sweep {
namespace {

using Json = nlohmann::ordered_json;

const std::set<std::string> kVariationKeys = {"friction",     "mass_scale",    "pad_friction",
                                              "grip_force_n", "setup_noise_m", "setup_noise_rad"};

double ParseNumber(const std::string& text, const std::string& whole) {
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(value)) {
    throw InputError("--vary", "", "\"" + text + "\" is not a number in \"" + whole + "\"");
  }
  return value;
}

// Every combination of the variations' values, the first variation slowest.
std::vector<std::map<std::string, double>> Combinations(const std::vector<Variation>& vary) {
  double count = 1.0;
  for (const Variation& v : vary) count *= double(v.values.size());
  if (count > kMaxVariationCombinations) {
    throw InputError("--vary", "",
                     "the variations make " + std::to_string((long long)count) +
                         " combinations, more than " + std::to_string(kMaxVariationCombinations) +
                         " (use fewer values, or several sweeps)");
  }
  std::vector<std::map<std::string, double>> out = {{}};
  for (const Variation& v : vary) {
    std::vector<std::map<std::string, double>> next;
    for (const auto& partial : out) {
      for (double value : v.values) {
        auto combo = partial;
        combo[v.key] = value;
        next.push_back(combo);
      }
    }
    out = std::move(next);
  }
  return out;
}

// `params` with the combination's params.NAME values set.
Json WithVariedParams(Json params, const std::map<std::string, double>& combo) {
  for (const auto& [key, value] : combo) {
    if (key.rfind("params.", 0) == 0) params[key.substr(7)] = value;
  }
  return params;
}

std::string Hex16(const std::string& text) { return Sha256Hex(text).substr(0, 16); }

}  // namespace

Variation ParseVariation(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw InputError("--vary", "", "expected KEY=LO:HI:N or KEY=VALUE, got \"" + text + "\"");
  }
  Variation v;
  v.text = text;
  v.key = text.substr(0, eq);
  const bool param = v.key.rfind("params.", 0) == 0 && v.key.size() > 7;
  if (!param && !kVariationKeys.count(v.key)) {
    throw InputError("--vary", "",
                     "unknown key \"" + v.key +
                         "\" (expected friction, mass_scale, pad_friction, "
                         "grip_force_n, setup_noise_m, setup_noise_rad or params.NAME)");
  }
  const std::string range = text.substr(eq + 1);
  std::vector<std::string> parts;
  for (std::size_t start = 0;;) {
    const auto colon = range.find(':', start);
    parts.push_back(range.substr(start, colon - start));
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  if (parts.size() == 1) {
    v.values = {ParseNumber(parts[0], text)};
  } else if (parts.size() == 3) {
    const double lo = ParseNumber(parts[0], text), hi = ParseNumber(parts[1], text);
    const double n = ParseNumber(parts[2], text);
    if (n < 1 || n > 1000 || n != std::floor(n)) {
      throw InputError("--vary", "", "N must be a whole number from 1 to 1000 in \"" + text + "\"");
    }
    for (int i = 0; i < int(n); ++i) v.values.push_back(n == 1 ? lo : lo + (hi - lo) * i / (n - 1));
  } else {
    throw InputError("--vary", "", "expected KEY=LO:HI:N or KEY=VALUE, got \"" + text + "\"");
  }
  // A mass or a grip must be there to vary; friction and noise may be none, never negative.
  const bool positive = v.key == "mass_scale" || v.key == "grip_force_n";
  for (double value : v.values) {
    if (param || (positive ? value > 0.0 : value >= 0.0)) continue;
    char number[32];
    std::snprintf(number, sizeof number, "%g", value);
    throw InputError("--vary", "",
                     v.key + " must be " + (positive ? "positive" : "non-negative") + ", got " +
                         number + " in \"" + text + "\"");
  }
  return v;
}

void ParseShard(const std::string& text, SweepOptions* options) {
  int k = -1, n = 0;
  char slash = 0, rest = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &k, &slash, &n, &rest) != 3 || slash != '/' || n < 1 ||
      k < 0 || k >= n) {
    throw InputError("--shard", "", "expected K/N with 0 <= K < N, got \"" + text + "\"");
  }
  options->shard_index = k;
  options->shard_count = n;
}

SweepPlan MakePlan(const Suite& suite, const SweepOptions& options,
                   const std::map<std::string, Task>& task_index,
                   const std::filesystem::path& data_root) {
  const std::filesystem::path root = std::filesystem::absolute(data_root).lexically_normal();
  SweepPlan plan;
  plan.inputs.push_back({"suite", suite.file, Sha256OfFile(suite.file)});
  const int trials = options.trials.value_or(suite.trials);
  const auto combinations = Combinations(options.vary);
  std::set<std::string> wanted(options.strategies.begin(), options.strategies.end());
  std::set<std::string> used_strategies;
  std::set<std::filesystem::path> hashed;
  auto hash_input = [&](const std::string& role, const std::filesystem::path& file) {
    if (hashed.insert(file).second) plan.inputs.push_back({role, file, Sha256OfFile(file)});
  };
  std::map<std::string, int> task_slot, scene_slot;
  Sha256 sweep_hash;

  for (std::size_t e = 0; e < suite.entries.size(); ++e) {
    const SuiteEntry& entry = suite.entries[e];
    const std::string where = suite.file.string();
    const std::string field = "entries[" + std::to_string(e) + "]";
    Scene scene = ReadScene(entry.scene_file);
    if (options.engine) scene.engine = *options.engine;
    hash_input("scene", entry.scene_file);
    const std::filesystem::path relative = entry.scene_file.lexically_relative(root);
    if (!relative.empty() && *relative.begin() != "..") scene.file = relative;

    std::set<std::string> names;  // sorted: the canonical task order
    for (std::size_t g = 0; g < entry.task_globs.size(); ++g) {
      const std::string& glob = entry.task_globs[g];
      bool matched = false;
      for (const auto& [name, task] : task_index) {
        if (fnmatch(glob.c_str(), name.c_str(), 0) == 0) {
          names.insert(name);
          matched = true;
        }
      }
      if (!matched)
        throw InputError(where, field + ".tasks[" + std::to_string(g) + "]",
                         "\"" + glob + "\" matches no task");
    }

    std::vector<StrategyConfig> configs;
    for (const auto& s : entry.strategies) {
      if (wanted.empty() || wanted.count(s.name)) configs.push_back(s);
    }
    if (entry.strategies.empty()) {
      for (const auto& name : options.strategies) configs.push_back({name, Json::object()});
    }
    if (configs.empty() && !entry.strategies.empty())
      continue;  // --strategies keeps none of this entry's
    if (configs.empty())
      throw InputError(where, field + ".strategies",
                       "no strategy to run: list some, or pass --strategies");
    for (const auto& c : configs) {
      // A bad name or params, varied ones too: now, not mid-sweep.
      const std::string strategy_where = where + ": " + field;
      for (const auto& combo : combinations)
        strategies::MakeStrategy(c.name, WithVariedParams(c.params, combo), strategy_where);
      used_strategies.insert(c.name);
    }

    for (const std::string& name : names) {
      const Task& base_task = task_index.at(name);
      hash_input("task", base_task.file);
      hash_input("mesh", base_task.mesh_path());
      for (const StrategyConfig& config : configs) {
        for (const auto& combo : combinations) {
          // The varied task and scene, shared by every trial that varies them the same way.
          Task task = base_task;
          Scene varied_scene = scene;
          StrategyConfig strategy = config;
          trial::TrialOptions trial_options;
          trial_options.setup_noise_position_m = suite.setup_noise_m;
          trial_options.setup_noise_orientation_rad = suite.setup_noise_rad;
          for (const auto& [key, value] : combo) {
            if (key == "friction") task.object.friction = value;
            if (key == "mass_scale") task.object.mass_kg *= value;
            if (key == "pad_friction") {
              for (auto& g : varied_scene.grippers) g.pad_friction = value;
            }
            if (key == "grip_force_n") trial_options.grip_force_n = value;
            if (key == "setup_noise_m") trial_options.setup_noise_position_m = value;
            if (key == "setup_noise_rad") trial_options.setup_noise_orientation_rad = value;
          }
          strategy.params = WithVariedParams(config.params, combo);
          Json vary_json = Json::object();
          for (const auto& [key, value] : combo) vary_json[key] = value;
          const std::string task_key = name + "|" + vary_json.dump();
          const std::string scene_key = entry.scene_file.string() + "|" + vary_json.dump();
          if (!task_slot.count(task_key)) {
            task_slot[task_key] = static_cast<int>(plan.tasks.size());
            plan.tasks.push_back(task);
          }
          if (!scene_slot.count(scene_key)) {
            scene_slot[scene_key] = static_cast<int>(plan.scenes.size());
            plan.scenes.push_back(varied_scene);
          }
          if (plan.total_trials + trials > kMaxSweepTrials) {
            throw InputError(where, "",
                             "the sweep plans more than " + std::to_string(kMaxSweepTrials) +
                                 " trials (fewer trials, tasks or variations, or several sweeps)");
          }
          for (int t = 0; t < trials; ++t) {
            PlannedTrial p;
            p.index = plan.total_trials++;
            p.task = task_slot[task_key];
            p.scene = scene_slot[scene_key];
            p.strategy = strategy;
            p.vary = combo;
            p.options = trial_options;
            p.options.trial = t;
            p.options.seed = suite.seed + t;  // the same noise for every strategy and variation
            p.key = {{"task", name},
                     {"scene", scene.file.generic_string()},
                     {"strategy", strategy.name},
                     {"params", strategy.params},
                     {"vary", vary_json},
                     {"trial", t},
                     {"seed", p.options.seed}};
            if (options.engine) p.key["engine"] = EngineName(*options.engine);
            const std::string key_text = std::to_string(p.index) + " " + p.key.dump();
            sweep_hash.Update(key_text + "\n");
            p.id = Hex16(key_text);
            if (p.index % options.shard_count == options.shard_index)
              plan.trials.push_back(std::move(p));
          }
        }
      }
    }
  }
  for (const auto& s : options.strategies) {
    if (!used_strategies.count(s))
      throw InputError("--strategies", "",
                       "\"" + s + "\" is in no entry of " + suite.file.string());
  }
  plan.sweep_id = sweep_hash.HexDigest();
  return plan;
}

}  // namespace ihm::sweep
