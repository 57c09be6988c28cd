#pragma once
// Collision-free hand motions: the hand with its grasped object as a rigid set of boxes, planned
// among box obstacles by OMPL's RRT-Connect in SE(3), then shortened. Deterministic for a seed:
// the sampler draws from the trial's own generator, never OMPL's process-wide one.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/pose.h"

namespace ihm::strategies {

struct Box {
  Pose X_FB;  // the box centre and axes in its frame F (world for obstacles, hand for the load)
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();
};

// Do two boxes overlap once grown by `clearance_m` (separating-axis test)?
bool BoxesOverlap(const Box& a_W, const Box& b_W, double clearance_m);
// Does the hand's load (boxes in the hand frame) at X_WH come within `clearance_m` of an obstacle?
bool LoadCollides(const Pose& X_WH, const std::vector<Box>& load_H,
                  const std::vector<Box>& obstacles_W, double clearance_m);

struct MotionPlanOptions {
  double clearance_m = 0.01;
  // The search stops after this many planner iterations: a count, not a time, so that whether a
  // path is found never depends on how busy the machine is. time_limit_s only guards against a
  // search that would run far longer than any should.
  int max_iterations = 100000;  // condition checks, a few per RRT-Connect step
  double time_limit_s = 60.0;
  double margin_m = 0.3;        // the search space: the box around start and goal, grown by this
  double check_step_m = 0.004;  // motions are checked every this much (translation or arc at 10 cm)
  std::uint64_t seed = 0;
};

struct MotionPlan {
  bool solved = false;
  std::string why;                 // when not solved
  std::vector<Pose> waypoints_WH;  // start first, goal last
  int iterations = 0;              // of the planner (0 when the straight motion was clear)
};

MotionPlan PlanHandMotion(const Pose& start_WH, const Pose& goal_WH, const std::vector<Box>& load_H,
                          const std::vector<Box>& obstacles_W, const MotionPlanOptions& options);

// Whether the straight motion between two hand poses (position lerped, rotation slerped) stays
// clear, checked every options.check_step_m.
bool MotionClear(const Pose& a_WH, const Pose& b_WH, const std::vector<Box>& load_H,
                 const std::vector<Box>& obstacles_W, const MotionPlanOptions& options);

}  // namespace ihm::strategies
