// ihmbench plan: the Level III in-hand path of a task on the Dexterous Manipulation Graph, with
// the paper's metrics between the planned and the desired grasp (its Table III).
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "apps/commands.h"
#include "apps/paths.h"
#include "apps/task_index.h"
#include "core/input_error.h"
#include "core/internal/json_node.h"
#include "core/trial.h"
#include "planning/dmg_task.h"
#include "scoring/trial_scorer.h"

namespace ihm::apps {
namespace {

nlohmann::ordered_json Optional(const std::optional<double>& v) {
  return v ? nlohmann::ordered_json(*v) : nlohmann::ordered_json(nullptr);
}

std::string Cm(const std::optional<double>& m) {
  if (!m) return "null";
  char text[32];
  std::snprintf(text, sizeof text, "%.3f cm", *m * 100.0);
  return text;
}

std::string Pct(const std::optional<double>& v) {
  if (!v) return "null";
  char text[32];
  std::snprintf(text, sizeof text, "%.3f", *v);
  return text;
}

}  // namespace

int RunPlan(const PlanCommandOptions& options) {
  const Task task = ReadTaskFileOrName(options.task_file, "--task");
  planning::GraphOptions graph_options;
  graph_options.area_size_m = options.area_size_m;
  graph_options.angle_steps = options.angle_steps;
  const std::filesystem::path cache = options.no_cache ? std::filesystem::path()
                                      : options.cache_dir.empty()
                                          ? planning::DefaultCacheDir()
                                          : std::filesystem::path(options.cache_dir);
  const planning::TaskPlan result = planning::PlanTask(
      task, planning::ChooseGripper(task, options.gripper, graph_options, "--gripper"),
      graph_options, cache);
  const planning::ManipulationGraph& graph = result.graph->graph;
  const planning::InHandPlan& plan = result.plan;

  // The planned grasp scored like a trial's reached one: contacts as points.
  std::optional<TrialMetrics> metrics;
  if (plan.found) {
    TrialRecord record;
    record.task = task.name;
    record.setup.X_OH = task.initial.X_OH;
    record.reached = TrialReached{};
    record.reached->X_OH = plan.X_OH_final;
    record.reached->contacts = {
        {"hand0/finger_left", std::nullopt, std::nullopt, {plan.contacts_final_O[0]}},
        {"hand0/finger_right", std::nullopt, std::nullopt, {plan.contacts_final_O[1]}}};
    scoring::TrialScorer scorer;
    scorer.Score(task, &record, std::filesystem::current_path());
    metrics = record.metrics;
  }

  if (options.json) {
    nlohmann::ordered_json j;
    j["task"] = task.name;
    j["gripper"] = graph.gripper().preset;
    j["graph"] = {{"areas", graph.areas().size()},
                  {"nodes", graph.node_count()},
                  {"area_size_m", graph.options().area_size_m},
                  {"angle_steps", graph.options().angle_steps},
                  {"offline_s", result.graph->offline_s},
                  {"from_cache", result.graph->from_cache},
                  {"file", result.graph->file.string()}};
    j["found"] = plan.found;
    j["reason"] = plan.reason;
    j["plan_s"] = plan.plan_s;
    nlohmann::ordered_json steps = nlohmann::ordered_json::array();
    for (const auto& step : plan.steps) {
      nlohmann::ordered_json s;
      if (step.kind == planning::InHandStep::Kind::kRotate) {
        s = {{"move", "rotate"}, {"angle_deg", step.angle_rad * 180.0 / M_PI}};
      } else {
        s = {{"move", "translate"},
             {"distance_m", step.displacement_O.norm()},
             {"displacement_m", internal::Vec3ToJson(step.displacement_O)}};
      }
      s["hand_pose"] = internal::PoseToJson(step.X_OH_after);
      steps.push_back(s);
    }
    j["steps"] = steps;
    if (plan.found) {
      j["planned"] = {{"hand_pose", internal::PoseToJson(plan.X_OH_final)},
                      {"contacts",
                       {internal::Vec3ToJson(plan.contacts_final_O[0]),
                        internal::Vec3ToJson(plan.contacts_final_O[1])}}};
      j["metrics"] = {{"err_pos_m", Optional(metrics->err_pos_m)},
                      {"err_pos_pct", Optional(metrics->err_pos_pct)},
                      {"err_or_pct", Optional(metrics->err_or_pct)},
                      {"g_euc_m", Optional(metrics->g_euc_m)},
                      {"g_geo_m", Optional(metrics->g_geo_m)},
                      {"g_min_m", Optional(metrics->g_min_m)},
                      {"geodesic", metrics->geodesic}};
    }
    std::printf("%s\n", j.dump().c_str());
    return plan.found ? 0 : 3;
  }

  std::printf("%s: %s, graph of %zu areas and %d nodes (%s in %.3f s%s%s)\n", task.name.c_str(),
              graph.gripper().preset.c_str(), graph.areas().size(), graph.node_count(),
              result.graph->from_cache ? "read from the cache" : "built", result.graph->offline_s,
              result.graph->file.empty() ? "" : ": ", result.graph->file.string().c_str());
  if (!result.graph->note.empty()) std::printf("  note: %s\n", result.graph->note.c_str());
  if (!result.gripper_note.empty()) std::printf("  note: %s\n", result.gripper_note.c_str());
  if (!plan.found) {
    std::printf("no plan: %s\n", plan.reason.c_str());
    return 3;
  }
  std::printf("plan in %.3f ms: %zu moves\n", plan.plan_s * 1000.0, plan.steps.size());
  for (std::size_t i = 0; i < plan.steps.size(); ++i) {
    const auto& step = plan.steps[i];
    if (step.kind == planning::InHandStep::Kind::kRotate) {
      std::printf("  %zu. rotate %+.1f deg about the grasp axis\n", i + 1,
                  step.angle_rad * 180.0 / M_PI);
    } else {
      const Eigen::Vector3d d = step.displacement_O;
      std::printf("  %zu. translate %.2f cm along the surface (in O: %+.4f %+.4f %+.4f m)\n", i + 1,
                  d.norm() * 100.0, d.x(), d.y(), d.z());
    }
  }
  const Eigen::Vector3d s = plan.X_OH_final.translation();
  const Eigen::Quaterniond q = plan.X_OH_final.rotation();
  std::printf(
      "planned grasp: position [%.4f, %.4f, %.4f] m, orientation_wxyz [%.4f, %.4f, %.4f, %.4f]\n",
      s.x(), s.y(), s.z(), q.w(), q.x(), q.y(), q.z());
  std::printf(
      "planned errors: err_pos %s, err_pos%% %s, err_or%% %s, G_euc %s, G_geo %s (%s), G_min %s\n",
      Cm(metrics->err_pos_m).c_str(), Pct(metrics->err_pos_pct).c_str(),
      Pct(metrics->err_or_pct).c_str(), Cm(metrics->g_euc_m).c_str(), Cm(metrics->g_geo_m).c_str(),
      metrics->geodesic.c_str(), Cm(metrics->g_min_m).c_str());
  return 0;
}

}  // namespace ihm::apps
