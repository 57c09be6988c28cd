#pragma once
// "dmg": Level III in-hand manipulation planned on the Dexterous Manipulation Graph
// (planning/manipulation_graph.h) and executed move by move with the other strategies: a
// rotation about the grasp axis by gravity pivoting (toss-and-catch when pivoting cannot attempt
// it), a translation of the contact by pushing against a support (the second hand when the scene
// has no support). Each move starts from the grasp observed when the one before it ended and aims
// at the planned grasp after it: a rotation turns the remaining angle about the current grasp
// axis, a translation slides by the remaining displacement across it, so errors do not pile up.
// Moves under 2° or 2 mm are skipped (reported); at the end the object is carried clear of the
// fixtures for the final hold.
//
// The graph is the offline step (the trial's times.offline_s, cached on disk, see
// planning/graph_cache.h); the graph search and the first move's plan are the trial's plan time;
// each later move plans when it starts, inside the execution, and that time is added to plan_s.
// Parameters (JSON, all optional): area_size_m 0.01, angle_steps 36, max_turn_deg 60 (longer
// rotations run as several pivots: a gravity swing overshoots and slips in the pads on large
// turns), cache_dir (default planning::DefaultCacheDir(); "" builds without the cache).
#include <functional>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "planning/manipulation_graph.h"
#include "strategies/strategy.h"

namespace ihm::strategies {

class DmgStrategy final : public Strategy {
 public:
  struct Params {
    double area_size_m = 0.01;
    int angle_steps = 36;
    double max_turn_deg = 60.0;            // longer rotations run as several pivots
    std::optional<std::string> cache_dir;  // nullopt: the default folder
  };
  explicit DmgStrategy(Params params) : params_(std::move(params)) {}
  static std::unique_ptr<DmgStrategy> FromParams(const nlohmann::ordered_json& params,
                                                 const std::string& where);

  std::string name() const override { return "dmg"; }
  std::optional<std::string> Plan(const PlanContext& context) override;
  bool Act(const Observation& now, CommandSink& commands) override;
  double offline_s() const override { return offline_s_; }
  double execution_plan_s() const override { return execution_plan_s_; }
  nlohmann::ordered_json report() const override;

  const planning::InHandPlan& plan() const { return plan_; }

 private:
  // Starts move `index`: a rotation first carries the object clear of the fixtures; then
  // ChooseExecutor. Why it cannot be attempted, or nothing.
  std::optional<std::string> StartMove(std::size_t index, const sim::WorldView& world, double t_s);
  // Plans move `index` from the grasp observed now with the first executor that accepts it.
  std::optional<std::string> ChooseExecutor(std::size_t index, const sim::WorldView& world,
                                            double t_s);
  // The hand raised until the object and hand, turning in place, clear every fixture.
  Pose ClearPose(const sim::WorldView& world) const;
  // Starts carrying the object up to ClearPose; false when it is there already.
  bool BeginTransfer(const sim::WorldView& world, double t_s);
  // After the last move (or one that cannot start): clear of the fixtures for the final hold.
  bool Finish(const sim::WorldView& world, double t_s);
  // Runs a move's planning inside the execution, adding its wall time to execution_plan_s_.
  std::optional<std::string> PlanTimed(const std::function<std::optional<std::string>()>& plan);

  Params params_;
  planning::InHandPlan plan_;
  std::vector<planning::InHandStep> moves_;  // what is executed: the plan's steps, long turns cut
  double offline_s_ = 0.0;
  double execution_plan_s_ = 0.0;  // planning the later moves, inside the execution
  // From the trial's plan: what each move's own plan is made with.
  const Task* task_ = nullptr;
  MeshCache* meshes_ = nullptr;
  double grip_force_n_ = 0.0;
  std::mt19937_64 move_rng_;  // seeded from the trial's planning stream
  std::size_t move_ = 0;
  double move_start_s_ = 0.0;
  Task move_task_;  // the move's own task: from the observed grasp to the planned one
  std::unique_ptr<Strategy> executor_;
  std::vector<Eigen::Vector3d> object_vertices_O_;
  bool transferring_ = false;  // carrying the object clear before a rotation or the final hold
  bool finishing_ = false;     // that transfer ends the execution
  Pose transfer_from_, transfer_to_;
  double transfer_start_s_ = 0.0, transfer_s_ = 0.0;
  std::vector<std::string> executed_;  // "rotate +41.7 deg by pivot, observed +38.2 deg", ...
  std::vector<std::string> skipped_;   // planned moves too small to execute
  std::string stopped_;                // why execution stopped before the last move
};

}  // namespace ihm::strategies
