#pragma once
// A task planned on the manipulation graph: the gripper chosen, the graph of its object (cached),
// and the in-hand plan from the task's initial to its desired grasp. Shared by `ihmbench plan`
// and the "dmg" strategy.
#include <filesystem>
#include <memory>
#include <string>

#include "core/task.h"
#include "fixtures/gripper_model.h"
#include "planning/graph_cache.h"
#include "planning/manipulation_graph.h"

namespace ihm::planning {

struct ChosenGripper {
  fixtures::GripperModel gripper;
  std::string note;  // why "auto" chose it
};
// `name`: a preset, its short form (yumi, franka, robotiq), or "auto": the smallest stroke that
// fits the initial grasp's width (its contacts' distance) with the graph's clearance. Throws
// InputError naming `where` for an unknown name.
ChosenGripper ChooseGripper(const Task& task, const std::string& name, const GraphOptions& options,
                            const std::string& where);

struct TaskPlan {
  std::unique_ptr<CachedGraph> graph;
  InHandPlan plan;
  std::string gripper_note;
};
// The in-hand plan to the desired grasp H_d, or (a Level II task, no H_d) to its region C_d.
TaskPlan PlanTask(const Task& task, const ChosenGripper& gripper, const GraphOptions& options,
                  const std::filesystem::path& cache_dir);

}  // namespace ihm::planning
