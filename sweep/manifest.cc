#include "sweep/manifest.h"

#include <fstream>

#include "core/input_error.h"
#include "core/internal/json_node.h"

namespace ihm::sweep {

using internal::Json;
using internal::JsonNode;

Manifest MakeManifest(const SweepPlan& plan, const std::filesystem::path& suite_file,
                      const SweepOptions& options, const std::vector<std::string>& vary_texts,
                      const RunnerOptions& runner) {
  Manifest m;
  m.sweep_id = plan.sweep_id;
  m.suite_file = std::filesystem::absolute(suite_file).lexically_normal();
  m.strategies = options.strategies;
  m.trials = options.trials;
  if (options.engine) m.engine = EngineName(*options.engine);
  m.vary = vary_texts;
  m.shard_index = options.shard_index;
  m.shard_count = options.shard_count;
  m.keep_logs = runner.keep_logs;
  m.trial_limit_s = runner.trial_limit_s;
  m.total_trials = plan.total_trials;
  m.shard_trials = static_cast<int>(plan.trials.size());
  m.inputs = plan.inputs;
  return m;
}

void WriteManifest(const Manifest& m, const std::filesystem::path& file) {
  Json j = Json::object();
  j["format"] = kManifestFormat;
  j["sweep_id"] = m.sweep_id;
  j["suite"] = m.suite_file.string();
  j["strategies"] = m.strategies;
  if (m.trials) j["trials"] = *m.trials;
  if (m.engine) j["engine"] = *m.engine;
  j["vary"] = m.vary;
  j["shard"] = std::to_string(m.shard_index) + "/" + std::to_string(m.shard_count);
  j["keep_logs"] = m.keep_logs;
  j["trial_limit_s"] = m.trial_limit_s;
  j["total_trials"] = m.total_trials;
  j["shard_trials"] = m.shard_trials;
  Json inputs = Json::array();
  for (const auto& in : m.inputs) {
    inputs.push_back({{"role", in.role},
                      {"file", std::filesystem::absolute(in.file).lexically_normal().string()},
                      {"sha256", in.sha256}});
  }
  j["inputs"] = inputs;
  // Written aside and renamed: a kill never leaves half a manifest.
  const std::filesystem::path temporary = file.string() + ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary);
    out << j.dump(2) << "\n";
    if (!out) throw InputError(temporary.string(), "", "cannot write");
  }
  std::filesystem::rename(temporary, file);
}

Manifest ReadManifest(const std::filesystem::path& file) {
  const Json doc = internal::ReadJsonFile(file);
  internal::CheckFormat(doc, "ihmbench.sweep", 1, file.string());
  const JsonNode root(doc, file.string());
  Manifest m;
  m.sweep_id = root.At("sweep_id").NonEmptyString();
  m.suite_file = root.At("suite").NonEmptyString();
  for (const auto& s : root.At("strategies").Elements()) m.strategies.push_back(s.NonEmptyString());
  if (const auto trials = root.Find("trials")) m.trials = trials->Int();
  if (const auto engine = root.Find("engine")) {
    m.engine = engine->String();
    if (!EngineFromName(*m.engine))
      engine->Fail("unknown engine \"" + *m.engine + "\" (expected bullet or box2d)");
  }
  for (const auto& v : root.At("vary").Elements()) m.vary.push_back(v.NonEmptyString());
  SweepOptions shard;
  ParseShard(root.At("shard").String(), &shard);
  m.shard_index = shard.shard_index;
  m.shard_count = shard.shard_count;
  m.keep_logs = root.At("keep_logs").Bool();
  if (const auto limit = root.Find("trial_limit_s"))
    m.trial_limit_s = limit->PositiveNumber();  // absent before it existed
  m.total_trials = root.At("total_trials").Int();
  m.shard_trials = root.At("shard_trials").Int();
  for (const auto& in : root.At("inputs").Elements()) {
    m.inputs.push_back(
        {in.At("role").String(), in.At("file").NonEmptyString(), in.At("sha256").NonEmptyString()});
  }
  return m;
}

SweepOptions OptionsOf(const Manifest& m) {
  SweepOptions o;
  o.strategies = m.strategies;
  o.trials = m.trials;
  if (m.engine) o.engine = EngineFromName(*m.engine);
  for (const auto& v : m.vary) o.vary.push_back(ParseVariation(v));
  o.shard_index = m.shard_index;
  o.shard_count = m.shard_count;
  return o;
}

void CheckSameInputs(const Manifest& m, const SweepPlan& plan, const std::string& where) {
  for (const auto& before : m.inputs) {
    bool found = false;
    for (const auto& now : plan.inputs) {
      if (std::filesystem::absolute(now.file).lexically_normal() != before.file) continue;
      found = true;
      if (now.sha256 != before.sha256) {
        throw InputError(where, "inputs",
                         before.file.string() + " changed since the sweep began (sha256 " +
                             before.sha256.substr(0, 12) + "… then, " + now.sha256.substr(0, 12) +
                             "… now); start a new sweep in another folder");
      }
    }
    if (!found)
      throw InputError(where, "inputs",
                       before.file.string() + " is no longer among the sweep's inputs");
  }
  if (m.sweep_id != plan.sweep_id) {
    throw InputError(where, "sweep_id",
                     "the suite now expands to other trials than when the sweep began");
  }
}

}  // namespace ihm::sweep
