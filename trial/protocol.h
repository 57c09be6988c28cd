#pragma once
// The paper's trial procedure (Sec. II-B, II-E) in a simulated world: setup (the object placed in
// the closed hand at H_i, with optional "human setup" noise; Ĥ_i recorded and the 10 % rule
// applied), the initial 5 s hold, the strategy (planning timed by the wall clock, execution in
// simulated time), the final 5 s hold, and the reached grasp. Every phase is written to an
// ihmbench.log/1 file when asked. The protocol sets no outcome: it says what stopped it early,
// and the judge decides (trial/judged_trial.h runs the two with the rules and metrics).
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>

#include "core/log.h"
#include "core/scene.h"
#include "core/task.h"
#include "core/task_assets.h"
#include "core/trial.h"
#include "sim/world.h"
#include "strategies/strategy.h"
#include "trial/judge.h"

namespace ihm::trial {

using WorldFactory = std::function<std::unique_ptr<sim::World>(const sim::WorldSpec&)>;

struct TrialOptions {
  int trial = 0;
  long long seed = 0;
  // The "human setup" placement error: standard deviations of a normal draw (m, rad).
  double setup_noise_position_m = 0.0;
  double setup_noise_orientation_rad = 0.0;
  double settle_s = 0.3;      // closing the grip at setup
  double max_settle_s = 1.5;  // and on until the object rests in the hand, at most this long
  // The protocol's holds are 5 s; shorter ones exist to stress-test the rule checker.
  double initial_hold_s = kProtocolHold_s;
  double final_hold_s = kProtocolHold_s;
  double max_execute_s = 90.0;  // a strategy still acting then is stopped (dmg runs several moves)
  int log_every_steps = 10;     // 100 Hz at the default 1 kHz step
  std::optional<std::filesystem::path> log_file;
  LogCompression log_compression = LogCompression::kNone;  // of log_file
  std::optional<double> grip_force_n;                      // default: the gripper's largest force
};

// The log of a trial as it was written: its header and every logged step.
struct TrialLog {
  LogHeader header;
  std::vector<LogStep> steps;
};

// A trial as the protocol ran it: the record's setup, reached grasp and times, and what stopped
// it before the end of the final hold, if anything.
struct ProtocolRun {
  TrialRecord record;  // no outcome yet
  std::optional<ProtocolStop> stop;
};

// Runs one trial. Throws InputError for a bad scene (e.g. no gripper) or task. `kept`, when given,
// also receives the log (as written to options.log_file, if any), so a caller can check it without
// reading the file back.
ProtocolRun RunProtocol(const Task& task, const Scene& scene, strategies::Strategy& strategy,
                        const nlohmann::ordered_json& params, const WorldFactory& make_world,
                        const TrialOptions& options, MeshCache& meshes, TrialLog* kept = nullptr);

}  // namespace ihm::trial
