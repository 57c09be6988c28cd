#include "trial/protocol.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <set>

#include "core/format.h"
#include "core/input_error.h"
#include "fixtures/arm_model.h"
#include "planning/antipodal_grasps.h"
#include "scoring/pose_errors.h"
#include "sim/object_spec.h"

namespace ihm::trial {
namespace {

// A strategy's commands, passed on to the world; an intervention is applied and written down,
// so that the record says the trial was tampered with.
class WorldCommands final : public strategies::CommandSink {
 public:
  explicit WorldCommands(sim::World& world) : world_(world) {}
  void Command(int hand, const sim::HandCommand& command) override {
    world_.Command(hand, command);
  }
  void Intervene(const Pose& X_WO) override {
    interventions_.push_back({{"t_s", world_.time_s()}, {"kind", "teleport"}});
    world_.TeleportObject(X_WO);
  }
  const nlohmann::ordered_json& interventions() const { return interventions_; }

 private:
  sim::World& world_;
  nlohmann::ordered_json interventions_ = nlohmann::ordered_json::array();
};

// A placement error drawn from the trial's own generator (no global RNG).
Pose SetupNoise(std::mt19937_64& rng, double sigma_position_m, double sigma_rotation_rad) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::Vector3d dp(normal(rng), normal(rng), normal(rng));
  Eigen::Vector3d axis(normal(rng), normal(rng), normal(rng));
  const double angle = std::abs(normal(rng)) * sigma_rotation_rad;
  if (axis.norm() < 1e-12) axis = Eigen::Vector3d::UnitX();
  return Pose(dp * sigma_position_m,
              Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis.normalized())));
}

// Where a planar trial's object goes: the scene's placement turned about the hand's origin so that
// the hand's closing axis lies along the world's ±y (the nearer one), made square to gravity (the
// world's x where gravity is along y). The task's plane is then the scene's x–z plane, vertical,
// where a planar scene's fixtures stand across it.
Pose PlanarPlacement(const Pose& X_WO_scene, const Pose& X_OH_i, const Eigen::Vector3d& gravity_W) {
  const Pose X_WH = X_WO_scene * X_OH_i;
  const Eigen::Vector3d z = X_WH.rotation() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d down =
      gravity_W.norm() > 1e-9 ? Eigen::Vector3d(gravity_W.normalized()) : Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitY() - down * down.y();
  if (axis.norm() < 0.1) axis = Eigen::Vector3d::UnitX() - down * down.x();
  axis.normalize();
  if (z.dot(axis) < 0.0) axis = -axis;
  const Eigen::Quaterniond turn = Eigen::Quaterniond::FromTwoVectors(z, axis);
  const Pose X_WH_planar(X_WH.translation(), (turn * X_WH.rotation()).normalized());
  return X_WH_planar * X_OH_i.inverse();
}

std::string FormatMm(double m) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f mm", m * 1000.0);
  return text;
}

// The setup's grasp has settled when, over the last 50 ms, the object moved in the hand by at
// most 0.1 mm and 0.1° (2 mm/s, 2°/s: a firm grasp's contact jitter stays well under it).
constexpr double kSettleWindow_s = 0.05;
constexpr double kSettledShift_m = 1e-4;
constexpr double kSettledTurn_rad = 0.1 * M_PI / 180.0;

// How much wider than the object the pads start at setup (m).
constexpr double kSetupClearance_m = 0.004;
// An object touching nothing this far from every hand has fallen away: in open air nothing
// would stop its fall (a toss's hand stays within a few centimetres of it).
constexpr double kFellAway_m = 1.0;

// By default an arm stands this share of its reach behind the palm of the hand's start (along
// the hand frame's −x), so that the hand can move as far every way before it meets the reach;
// and no farther than kObjectWithin of it from the object's place, moved towards it where it
// would be (a second hand that waits aside must still come under the object).
constexpr double kBaseBehind = 0.5;
constexpr double kObjectWithin = 0.6;

// Places hand `k`'s arm (scene entry `g`, field `field`): at the scene's base_pose, else behind
// the hand's nominal start X_WH_nominal, within reach of the object at p_WO. Throws InputError
// when the hand starts out of its reach.
void PlaceArm(sim::HandSpec& hand, const GripperSpec& g, const Pose& X_WH_nominal,
              const Eigen::Vector3d& p_WO, const std::string& scene_file,
              const std::string& field) {
  Eigen::Vector3d base_W = X_WH_nominal * Eigen::Vector3d(-kBaseBehind * hand.arm.reach_m, 0, 0);
  const Eigen::Vector3d to_object = p_WO - base_W;
  if (to_object.norm() > kObjectWithin * hand.arm.reach_m)
    base_W += to_object.normalized() * (to_object.norm() - kObjectWithin * hand.arm.reach_m);
  hand.arm.X_WBase = g.arm.X_WBase.value_or(Pose(base_W, Eigen::Quaterniond::Identity()));
  const double from_base = (hand.X_WH.translation() - hand.arm.X_WBase.translation()).norm();
  if (from_base > hand.arm.reach_m &&
      (X_WH_nominal.translation() - hand.arm.X_WBase.translation()).norm() <= hand.arm.reach_m) {
    // Within reach as the task places it: the setup noise took it out.
    throw InputError("setup_noise_m", "",
                     "a setup error of " +
                         FormatMm((hand.X_WH.translation() - X_WH_nominal.translation()).norm()) +
                         " puts the hand " + FormatMm(from_base) +
                         " from its arm's base, beyond the " + hand.arm.preset + "'s reach of " +
                         FormatMm(hand.arm.reach_m));
  }
  if (from_base > hand.arm.reach_m) {
    const Eigen::Vector3d p = hand.arm.X_WBase.translation();
    throw InputError(scene_file, field + ".arm.base_pose",
                     "the hand starts " + FormatMm(from_base) + " from the base at [" +
                         FormatNumber(p.x()) + ", " + FormatNumber(p.y()) + ", " +
                         FormatNumber(p.z()) + "], beyond the " + hand.arm.preset + "'s reach of " +
                         FormatMm(hand.arm.reach_m));
  }
}

// Why the arm of hand 0 cannot carry the object with its gripper, or nothing.
std::optional<std::string> OverPayload(const sim::HandSpec& hand, double object_kg) {
  if (object_kg + hand.model.mass_kg <= hand.arm.payload_kg) return std::nullopt;
  char text[200];
  std::snprintf(
      text, sizeof text,
      "the %s arm carries %.2f kg; the %s gripper (%.2f kg) and the object (%.3f kg) weigh more",
      hand.arm.preset.c_str(), hand.arm.payload_kg, hand.model.preset.c_str(), hand.model.mass_kg,
      object_kg);
  return std::string(text);
}

// Which of hand 0's fingers press on the object.
std::set<sim::HandLink> PadsPressing(const sim::World& world) {
  std::set<sim::HandLink> pads;
  for (const sim::ObjectTouch& touch : sim::ObjectTouches(world)) {
    if (touch.is_finger() && touch.hand == 0 && touch.normal_force_n > 0.0) pads.insert(touch.link);
  }
  return pads;
}

bool FellAway(const sim::World& world) {
  const Eigen::Vector3d p_W = world.object_pose().translation();
  for (int k = 0; k < world.hand_count(); ++k) {
    if ((world.hand_pose(k).translation() - p_W).norm() < kFellAway_m) return false;
  }
  return world.object_contacts().empty();
}

class Recorder {
 public:
  Recorder(sim::World& world, const TrialOptions& options, const LogHeader& header, TrialLog* kept)
      : world_(world), every_(options.log_every_steps), kept_(kept) {
    if (options.log_file) writer_.emplace(*options.log_file, header, options.log_compression);
    if (kept_) kept_->header = header;
  }
  void Record(Phase phase) {
    if ((!writer_ && !kept_) || (count_++ % std::max(1, every_)) != 0) return;
    LogStep step;
    step.t_s = world_.time_s();
    step.phase = phase;
    step.X_WB = world_.body_poses();
    for (int k = 0; k < world_.hand_count(); ++k)
      step.grippers.push_back({k, world_.finger_width_m(k), world_.grip_force_n(k)});
    step.contacts = interval_steps_ > 0 ? IntervalContacts() : world_.object_contacts();
    interval_.clear();
    interval_steps_ = 0;
    step.limited = std::move(limited_);
    limited_.clear();
    if (writer_) writer_->Write(step);
    if (kept_) kept_->steps.push_back(std::move(step));
  }
  // After a step: what the hardware held back in it, kept until the next logged step (the
  // largest ask of each limit of each hand).
  void Gather() {
    if (!writer_ && !kept_) return;
    GatherContacts();
    for (int k = 0; k < world_.hand_count(); ++k) {
      for (const LogLimit& l : world_.limited(k)) {
        const auto same = std::find_if(limited_.begin(), limited_.end(), [&](const LogLimit& m) {
          return m.hand == l.hand && m.limit == l.limit;
        });
        if (same == limited_.end()) {
          limited_.push_back(l);
        } else {
          same->asked = std::max(same->asked, l.asked);
        }
      }
    }
  }
  void Close() {
    if (writer_) writer_->Close();
  }

 private:
  // A recorded step stands for the steps since the last one, so that a contact that chatters at
  // the physics rate is not lost between samples: each body pair that touched in any of them, with
  // its points from the last step it touched in and its normal force the mean over the interval.
  struct PairContacts {
    std::string a, b;
    std::vector<LogContact> last;  // the pair's points in the last step it touched in
    long long last_step = -1;      // that step, counted over the interval
    double force_sum_n = 0.0;      // its total normal force, summed over the interval's steps
  };

  void GatherContacts() {
    const long long step = interval_steps_++;
    for (LogContact& c : world_.object_contacts()) {
      auto seen = std::find_if(interval_.begin(), interval_.end(),
                               [&](const PairContacts& p) { return p.a == c.a && p.b == c.b; });
      if (seen == interval_.end()) {
        seen = interval_.insert(interval_.end(), PairContacts{});
        seen->a = c.a;
        seen->b = c.b;
      }
      if (seen->last_step != step) seen->last.clear();
      seen->last_step = step;
      seen->force_sum_n += c.normal_force_n;
      seen->last.push_back(std::move(c));
    }
  }

  std::vector<LogContact> IntervalContacts() const {
    std::vector<LogContact> out;
    for (const PairContacts& seen : interval_) {
      const double mean_n = seen.force_sum_n / interval_steps_;
      double last_n = 0.0;
      for (const LogContact& c : seen.last) last_n += c.normal_force_n;
      for (LogContact c : seen.last) {
        // The mean shared among the last points as their forces were (evenly where all were 0).
        c.normal_force_n = last_n > 0.0 ? c.normal_force_n * mean_n / last_n
                                        : mean_n / static_cast<double>(seen.last.size());
        out.push_back(std::move(c));
      }
    }
    return out;
  }

  sim::World& world_;
  int every_;
  long long count_ = 0;
  std::vector<PairContacts> interval_;  // in the order the pairs first touched
  int interval_steps_ = 0;              // the steps gathered since the last recorded step
  std::vector<LogLimit> limited_;
  std::optional<LogWriter> writer_;
  TrialLog* kept_;
};

// What a trial starts from: the world's spec (the object where the scene puts it, hand 0 at H_i
// with the setup error, every hand on its arm), and the strategy's planning stream.
struct TrialSetup {
  sim::WorldSpec spec;
  std::uint64_t plan_seed = 0;
  bool ideal = false;  // the scene's "limits": "none"
};

TrialSetup PlanSetup(const Task& task, const Scene& scene, const TrialOptions& options,
                     MeshCache& meshes) {
  if (scene.grippers.empty())
    throw InputError(scene.file.string(), "grippers", "the scene has no gripper");
  if (!task.initial.X_OH) {
    throw InputError(task.file.string(), "initial.hand_pose",
                     "a simulated trial needs the initial hand pose H_i");
  }
  if (scene.engine == Engine::kBox2d && !task.planar) {
    throw InputError(task.file.string(), "planar",
                     "the box2d engine runs planar tasks only (\"planar\": true); `ihmbench tasks "
                     "planar --task " +
                         task.name + "` derives one when the change lies in the pad plane");
  }
  std::mt19937_64 rng(static_cast<std::uint64_t>(options.seed) * 1000003ull +
                      static_cast<std::uint64_t>(options.trial));
  const Pose X_WO_setup =
      task.planar ? PlanarPlacement(scene.X_WO_setup, *task.initial.X_OH, scene.physics.gravity_W)
                  : scene.X_WO_setup;
  TrialSetup setup;
  setup.spec.physics = scene.physics;
  setup.spec.object = sim::ObjectFromTask(task, X_WO_setup, meshes);
  setup.spec.fixtures = scene.fixtures;
  Pose noise = SetupNoise(rng, options.setup_noise_position_m, options.setup_noise_orientation_rad);
  // A planar task's setup error stays in the hand's pad plane (SE(2)), so both engines start the
  // same planar trial.
  if (task.planar) noise = InPlanePart(noise);
  // The strategy's planning stream, drawn from the trial's after the setup noise.
  setup.plan_seed = rng();
  setup.ideal = scene.limits == HardwareLimits::kNone;
  const bool ideal = setup.ideal;
  for (std::size_t k = 0; k < scene.grippers.size(); ++k) {
    sim::HandSpec hand;
    const std::string field = "grippers[" + std::to_string(k) + "]";
    hand.model = fixtures::GripperFromSpec(scene.grippers[k], scene.file.string(), field);
    hand.arm = fixtures::ArmFromSpec(scene.grippers[k], scene.file.string(), field + ".arm");
    // Hand 0 takes the task's grasp (with the setup error); the others wait at their mounts.
    const Pose X_WH_nominal = k == 0 ? X_WO_setup * *task.initial.X_OH : scene.grippers[k].X_WMount;
    hand.X_WH = k == 0 ? X_WH_nominal * noise : X_WH_nominal;
    if (ideal) {
      hand.model = fixtures::Idealised(hand.model);
      hand.arm = fixtures::IdealArm();
    } else {
      PlaceArm(hand, scene.grippers[k], X_WH_nominal, X_WO_setup.translation(), scene.file.string(),
               field);
    }
    hand.initial_width_m = hand.model.max_width_m;
    if (k == 0) {
      // Open just wider than the object between the fingers, as a person placing it would: the
      // pads then close in a few milliseconds and the object barely moves under gravity.
      // The scan's vertices are dense where the hulls' are sparse (a box hull has its corners
      // only); the hulls stand off the scan by less than the clearance.
      const Pose X_OH = *task.initial.X_OH * noise;
      std::vector<Eigen::Vector3d> points_O;
      for (const auto& v : meshes.Get(task.mesh_path())->vertices)
        points_O.push_back(task.object.X_MO.inverse() * v);
      for (const auto& hull : setup.spec.object.hulls_O)
        points_O.insert(points_O.end(), hull.vertices.begin(), hull.vertices.end());
      const double width = planning::OpeningWidth(points_O, hand.model, X_OH);
      if (width > hand.model.max_width_m) {
        throw InputError(task.file.string(), "initial.hand_pose",
                         "the grasp is " + FormatMm(width) +
                             " wide across the pads, but the gripper " + scene.grippers[0].preset +
                             " of " + scene.file.string() + " opens to " +
                             FormatMm(hand.model.max_width_m));
      }
      hand.initial_width_m = std::min(hand.model.max_width_m, width + kSetupClearance_m);
    }
    setup.spec.hands.push_back(hand);
  }
  return setup;
}

// The record's identity: what ran, where, with which seed.
TrialRecord NewRecord(const Task& task, const Scene& scene, const strategies::Strategy& strategy,
                      const nlohmann::ordered_json& params, const TrialOptions& options) {
  TrialRecord record;
  record.task = task.name;
  record.scene = scene.file.empty() ? scene.name : scene.file.generic_string();
  record.strategy_name = strategy.name();
  record.strategy_params = params.is_object() ? params : nlohmann::ordered_json::object();
  record.engine = EngineName(scene.engine);
  record.limits = HardwareLimitsName(scene.limits);
  record.seed = options.seed;
  record.trial = options.trial;
  return record;
}

// The log's header: the bodies with their shapes, the hardware's limits, where the task and the
// scene came from.
LogHeader NewLogHeader(const sim::World& world, const Task& task, const Scene& scene,
                       const TrialOptions& options) {
  LogHeader header;
  header.task = task.name;
  header.engine = EngineName(scene.engine);
  header.dt_s = scene.physics.dt_s * std::max(1, options.log_every_steps);
  header.hold_s = kProtocolHold_s;  // the protocol's, even when a stress test runs shorter holds
  header.bodies = world.bodies();
  // The limits in force: the log's reader can audit the motions against them (rules/).
  nlohmann::ordered_json hardware_hands = nlohmann::ordered_json::array();
  for (int k = 0; k < world.hand_count(); ++k)
    hardware_hands.push_back(fixtures::HandHardwareJson(world.gripper(k), world.arm(k)));
  header.extra["hardware"] = {{"limits", HardwareLimitsName(scene.limits)},
                              {"hands", hardware_hands}};
  // What the object looks like, so a renderer needs nothing but the log (render/): the visual
  // mesh, placed in O. The task file lets it find the contact regions and the desired pose too.
  for (LogBody& body : header.bodies) {
    if (body.role != BodyRole::kObject) continue;
    ShapePart mesh;
    mesh.kind = ShapePart::Kind::kMesh;
    mesh.mesh_file = std::filesystem::absolute(task.mesh_path()).lexically_normal().string();
    mesh.X_BS = task.object.X_MO.inverse();
    body.shape = {mesh};
  }
  if (!task.file.empty()) {
    header.extra["task_file"] = std::filesystem::absolute(task.file).lexically_normal().string();
  }
  if (!scene.file.empty()) {
    header.extra["scene_file"] = std::filesystem::absolute(scene.file).lexically_normal().string();
  }
  return header;
}

// Steps the world through the protocol's phases, each step logged, watching for a fall away.
class PhaseRunner {
 public:
  PhaseRunner(sim::World& world, Recorder& recorder, double dt_s)
      : world_(world), recorder_(recorder), dt_s_(dt_s) {}
  // Steps `phase` for `seconds`, or until `act` says it is done; true when `act` was still acting
  // then.
  bool Run(Phase phase, double seconds, const std::function<bool(double)>& act) {
    const long long steps = std::llround(seconds / dt_s_);
    const double t0 = world_.time_s();
    for (long long i = 0; i < steps && !world_.divergence() && !fell_away_s_; ++i) {
      if (act && !act(world_.time_s() - t0)) return false;
      recorder_.Record(phase);
      world_.Step();
      recorder_.Gather();
      if (phase != Phase::kSetup && FellAway(world_)) fell_away_s_ = world_.time_s();
    }
    return act && !world_.divergence() && !fell_away_s_;
  }
  // When the object was found fallen away from every hand.
  const std::optional<double>& fell_away_s() const { return fell_away_s_; }

 private:
  sim::World& world_;
  Recorder& recorder_;
  double dt_s_;
  std::optional<double> fell_away_s_;
};

// Setup: close the hand on the object placed at H_i, and let the grasp settle: settle_s, and on
// while the object still moves in the hand by more than kSettledShift_m or kSettledTurn_rad in a
// window (a high force's pads jolt it into a turn that lasts longer), at most max_settle_s. Why
// the hand cannot hold the object there, or nothing.
std::optional<std::string> CloseAndSettle(sim::World& world, PhaseRunner& phases,
                                          const TrialSetup& setup, double grip,
                                          const TrialOptions& options) {
  world.Command(0, {setup.spec.hands[0].X_WH, grip});
  if (!setup.ideal) {
    // Real pads take tens of milliseconds to close the clearance, and the object would fall
    // meanwhile: the person setting it up holds it where it was placed until both press on it.
    const Pose X_WO_placed = world.object_pose();
    phases.Run(Phase::kSetup, options.max_settle_s, [&](double) {
      if (PadsPressing(world).size() >= 2) return false;
      world.TeleportObject(X_WO_placed);
      return true;
    });
  }
  const double settle_window_s = std::min(kSettleWindow_s, options.settle_s);
  phases.Run(Phase::kSetup, options.settle_s - settle_window_s, {});
  for (double settled_s = options.settle_s;; settled_s += settle_window_s) {
    const Pose X_OH_before = world.object_pose().inverse() * world.hand_pose(0);
    phases.Run(Phase::kSetup, settle_window_s, {});
    const Pose X_OH_after = world.object_pose().inverse() * world.hand_pose(0);
    const bool at_rest =
        (X_OH_after.translation() - X_OH_before.translation()).norm() <= kSettledShift_m &&
        X_OH_after.rotation().angularDistance(X_OH_before.rotation()) <= kSettledTurn_rad;
    if (at_rest || settled_s >= options.max_settle_s || world.divergence()) break;
  }
  // A pose whose pads do not both press on the object is no grasp: the person setting up the
  // trial would not start it (e.g. the paper's Level I poses are palms of a multi-fingered hand).
  // The task is infeasible for this hand; no setup pose is recorded (its error would be absurd).
  const std::set<sim::HandLink> pads_touching = PadsPressing(world);
  if (world.divergence()) {
    return "the hand at H_i cannot hold the object: during setup " + *world.divergence();
  }
  if (pads_touching.size() < 2) {
    return "at H_i the gripper's pads do not both press on the object (" +
           std::to_string(pads_touching.size()) +
           " of 2 after setup): not a grasp this gripper can hold";
  }
  return std::nullopt;
}

// The grasp as it is now (the reached one at the end): the hand pose in the object frame and the
// fingers' contact points.
TrialReached ReachedGrasp(const sim::World& world) {
  TrialReached reached;
  const Pose X_OW = world.object_pose().inverse();
  reached.X_OH = X_OW * world.hand_pose(0);
  std::map<std::string, LinkContact> links;
  for (const auto& c : world.object_contacts()) {
    const std::string& other = c.a == "object" ? c.b : c.a;
    if (other.rfind("hand", 0) != 0 || c.normal_force_n <= 0.0) continue;
    LinkContact& link = links[other];
    link.link = other;
    link.points_O.push_back(X_OW * c.point_W);
  }
  for (auto& [name, link] : links) reached.contacts.push_back(link);
  return reached;
}

}  // namespace

// The protocol end to end (paper Sec. II-B): setup (Ĥ_i, and the 10 % rule at once), the initial
// hold, the strategy's plan and execution, the final hold, the reached grasp. It sets no outcome:
// what stopped it early is in the run's stop, and trial/judge.h decides.
ProtocolRun RunProtocol(const Task& task, const Scene& scene, strategies::Strategy& strategy,
                        const nlohmann::ordered_json& params, const WorldFactory& make_world,
                        const TrialOptions& options, MeshCache& meshes, TrialLog* kept) {
  const TrialSetup setup = PlanSetup(task, scene, options, meshes);
  const double grip = options.grip_force_n.value_or(setup.spec.hands[0].model.max_force_n);
  ProtocolRun run_result;
  run_result.record = NewRecord(task, scene, strategy, params, options);
  TrialRecord& record = run_result.record;
  auto stopped = [&](Stop stop, std::string why) {
    run_result.stop = ProtocolStop{stop, std::move(why)};
    return run_result;
  };
  // A robot that cannot lift the object does not serve the task (and is never set up).
  if (const std::optional<std::string> over =
          OverPayload(setup.spec.hands[0], task.object.mass_kg)) {
    return stopped(Stop::kCannotHold, "setup: " + *over);
  }
  std::unique_ptr<sim::World> world;
  try {
    world = make_world(setup.spec);
  } catch (const std::invalid_argument& e) {  // a world its engine cannot build from this setup
    throw InputError(scene.file.string(), "engine", e.what());
  }
  Recorder recorder(*world, options, NewLogHeader(*world, task, scene, options), kept);
  PhaseRunner phases(*world, recorder, setup.spec.physics.dt_s);

  // 1. Setup: Ĥ_i is where the object came to rest in the closed hand.
  if (const std::optional<std::string> cannot =
          CloseAndSettle(*world, phases, setup, grip, options)) {
    recorder.Close();
    return stopped(Stop::kCannotHold, *cannot);
  }
  const Pose X_OH_setup = world->object_pose().inverse() * world->hand_pose(0);
  record.setup.X_OH = X_OH_setup;
  // Where the pads touch after setup, for G against C_i (and a Level II trial's progress).
  if (task.initial.contact_region) record.setup.contacts = ReachedGrasp(*world).contacts;
  // The paper's 10 % rule, as soon as Ĥ_i is known: a discarded trial runs no hold and no
  // motion. Its strategy is still asked for a plan, as an infeasible answer says more than the
  // setup's error (a change the strategy cannot make is one whatever the setup).
  const scoring::PoseError setup_error =
      scoring::SetupPoseError(*task.initial.X_OH, X_OH_setup, task.desired.X_OH);
  const bool discarded = scoring::SetupDiscarded(setup_error);
  if (discarded) record.setup.discarded = true;

  // 2. The initial hold, the strategy, the final hold.
  if (!discarded) phases.Run(Phase::kHoldInitial, options.initial_hold_s, {});
  std::mt19937_64 plan_rng(setup.plan_seed);
  const strategies::PlanContext context{task, *world, grip, meshes, plan_rng};
  const auto plan_start = std::chrono::steady_clock::now();
  const std::optional<std::string> infeasible = strategy.Plan(context);
  // Offline work inside Plan (a graph built or read once per object) is reported apart.
  record.times.offline_s = strategy.offline_s();
  record.times.plan_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - plan_start).count() -
      *record.times.offline_s;
  if (infeasible || discarded) {
    if (auto report = strategy.report(); !report.is_null())
      record.extra["strategy_report"] = report;
    recorder.Close();
    if (infeasible) return stopped(Stop::kInfeasible, *infeasible);
    return stopped(Stop::kSetupDiscarded,
                   scoring::SetupDiscardReason(setup_error.err_pos_pct, setup_error.err_or_pct));
  }
  const double exec_start = world->time_s();
  WorldCommands commands(*world);
  const bool cut_off = phases.Run(Phase::kExecute, options.max_execute_s, [&](double t) {
    return strategy.Act({t, *world}, commands);
  });
  record.times.exec_s = world->time_s() - exec_start;
  *record.times.plan_s += strategy.execution_plan_s();
  if (!commands.interventions().empty()) record.extra["interventions"] = commands.interventions();
  // Not a failure by itself (the rules and metrics judge the grasp it reached), but never hidden.
  if (cut_off) record.extra["execution_cut_off_s"] = options.max_execute_s;
  if (auto report = strategy.report(); !report.is_null()) record.extra["strategy_report"] = report;
  phases.Run(Phase::kHoldFinal, options.final_hold_s, {});
  recorder.Record(Phase::kHoldFinal);
  recorder.Close();

  // 3. The reached grasp.
  if (const auto diverged = world->divergence()) {
    return stopped(Stop::kDiverged, *diverged);
  }
  if (const std::optional<double>& fell_away_s = phases.fell_away_s()) {
    // No grasp was reached; the trial stopped there rather than let the object fall for ever.
    return stopped(Stop::kFellAway, "the object fell away from the hand: at " +
                                        FormatNumber(*fell_away_s) +
                                        " s it touched nothing and was 1 m from every hand");
  }
  record.reached = ReachedGrasp(*world);
  return run_result;
}

}  // namespace ihm::trial
