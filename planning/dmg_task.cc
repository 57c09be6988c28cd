#include "planning/dmg_task.h"

#include <cstdio>

#include "core/input_error.h"

namespace ihm::planning {
namespace {

fixtures::GripperModel Preset(const std::string& preset) {
  GripperSpec spec;
  spec.preset = preset;
  return fixtures::GripperFromSpec(spec, "gripper presets", "preset");
}

}  // namespace

ChosenGripper ChooseGripper(const Task& task, const std::string& name, const GraphOptions& options,
                            const std::string& where) {
  const std::string preset = name == "yumi"      ? "yumi_smart_gripper"
                             : name == "franka"  ? "franka_hand"
                             : name == "robotiq" ? "robotiq_2f85"
                                                 : name;
  if (preset != "auto") {
    GripperSpec spec;
    spec.preset = preset;
    return {fixtures::GripperFromSpec(spec, where, "gripper"), ""};
  }
  const auto& contacts = task.initial.contacts_O;
  if (contacts.size() < 2) return {Preset(fixtures::GripperPresetNames().front()), ""};
  const double width = (contacts[0] - contacts[1]).norm();
  std::string skipped;
  for (const std::string& candidate : fixtures::GripperPresetNames()) {
    fixtures::GripperModel g = Preset(candidate);
    if (width + options.clearance_m <= g.max_width_m) {
      char note[256];
      std::snprintf(note, sizeof note,
                    "gripper auto: %s (the initial contacts are %.1f mm apart%s%s)",
                    candidate.c_str(), width * 1000.0,
                    skipped.empty() ? "" : ", beyond the stroke of ", skipped.c_str());
      return {g, skipped.empty() ? "" : note};
    }
    skipped += (skipped.empty() ? "" : " and ") + candidate;
  }
  return {Preset(fixtures::GripperPresetNames().back()),
          "gripper auto: no preset's stroke fits the initial grasp"};
}

TaskPlan PlanTask(const Task& task, const ChosenGripper& gripper, const GraphOptions& options,
                  const std::filesystem::path& cache_dir) {
  TaskPlan out;
  out.graph =
      std::make_unique<CachedGraph>(GraphForTask(task, gripper.gripper, options, cache_dir));
  const ManipulationGraph& graph = out.graph->graph;
  // A Level II task's goal is its region alone: the hand pose there is free.
  out.plan = !task.desired.X_OH && task.desired.contact_region
                 ? graph.PlanToRegion(task.initial, RegionGoalOf(task, task.desired, graph.mesh()))
                 : graph.Plan(task.initial, task.desired);
  out.gripper_note = gripper.note;
  return out;
}

}  // namespace ihm::planning
