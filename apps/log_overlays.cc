#include "apps/log_overlays.h"

#include <cstdio>
#include <set>

#include "apps/paths.h"
#include "apps/task_index.h"
#include "core/input_error.h"
#include "core/task_assets.h"
#include "fixtures/gripper_model.h"
#include "rules/log_geometry.h"
#include "rules/rule_checker.h"
#include "scoring/contact_error.h"
#include "scoring/object_model.h"

namespace ihm::apps {

namespace fs = std::filesystem;

bool IsFile(const fs::path& path) {
  std::error_code ec;
  return !path.empty() && fs::is_regular_file(path, ec);
}

std::string LogExtraPath(const LogHeader& header, const char* key) {
  const auto it = header.extra.find(key);
  return it != header.extra.end() && it->is_string() ? it->get<std::string>() : std::string();
}

namespace {

// The task named by --task, else the log's task_file, else a shipped task of the log's name.
std::optional<Task> FindLogTask(const LogHeader& header, const std::string& task_option) {
  if (!task_option.empty()) {
    Task task = IsFile(task_option)
                    ? ReadTask(task_option)
                    : FindTask(LoadTaskIndex({(DataRoot() / "scenes" / "tasks").string()}),
                               task_option, "--task");
    // Another task's object and goal drawn over this log's motion would be a picture of nothing.
    if (task.name != header.task) {
      throw InputError("--task", "",
                       "\"" + task.name + "\" is not the log's task (\"" + header.task + "\")");
    }
    return task;
  }
  const std::string task_file = LogExtraPath(header, "task_file");
  if (IsFile(task_file)) return ReadTask(task_file);
  const auto tasks = LoadTaskIndex({(DataRoot() / "scenes" / "tasks").string()});
  const auto it = tasks.find(header.task);
  if (it != tasks.end()) return it->second;
  return std::nullopt;
}

// Triangles whose three corners are region vertices: the region as the object's mesh holds it.
std::vector<int> RegionFaces(scoring::ObjectModel& object, const Task& task, const GraspSpec& grasp,
                             MeshCache& meshes) {
  if (!grasp.contact_region) return {};
  const std::vector<int> vertices = scoring::RegionVertices(object, task, grasp, meshes);
  const std::set<int> in_region(vertices.begin(), vertices.end());
  std::vector<int> faces;
  const TriangleMesh& mesh = object.mesh();
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const auto& t = mesh.faces[f];
    if (in_region.count(t[0]) && in_region.count(t[1]) && in_region.count(t[2]))
      faces.push_back(static_cast<int>(f));
  }
  return faces;
}

std::string LoggedObjectMesh(const LogHeader& header) {
  for (const LogBody& b : header.bodies) {
    if (b.role == BodyRole::kObject && !b.shape.empty() &&
        b.shape[0].kind == ShapePart::Kind::kMesh) {
      return b.shape[0].mesh_file;
    }
  }
  return {};
}

}  // namespace

FallbackHand YumiFallbackHand() {
  GripperSpec spec;
  spec.preset = "yumi_smart_gripper";
  const fixtures::GripperModel yumi = fixtures::GripperFromSpec(spec, "", "");
  FallbackHand hand;
  hand.palm_H = fixtures::PalmShape(yumi);
  hand.finger_box_m = fixtures::FingerBoxSize(yumi);
  hand.finger_centre_x_m = fixtures::FingerCentreX(yumi);
  return hand;
}

ReadLogResult ReadWholeLog(const std::string& log_file, const char* doing) {
  LogReader reader(log_file);
  ReadLogResult out;
  out.header = reader.header();
  for (LogStep step; reader.Next(&step);) out.steps.push_back(step);
  if (reader.truncated_last_line()) {
    std::fprintf(stderr, "%s:%d: the last line is cut short; %s the %zu steps before it\n",
                 log_file.c_str(), *reader.truncated_last_line(), doing, out.steps.size());
  }
  return out;
}

LogOverlays OverlaysForLog(const LogHeader& header, const std::vector<LogStep>& steps,
                           const std::string& log_file, const std::string& task_option) {
  LogOverlays out;
  TrialOverlays& overlays = out.overlays;
  out.task = FindLogTask(header, task_option);
  if (const std::optional<Task>& task = out.task) {
    overlays.title = task->name;
    overlays.X_OH_desired = task->desired.X_OH;
    // The task's mesh is the one its region face indices refer to; it wins when named.
    if (!task_option.empty() || !IsFile(LoggedObjectMesh(header))) {
      out.object_mesh = task->mesh_path();
      out.X_OM = task->object.X_MO.inverse();
    }
    MeshCache meshes;
    scoring::ObjectModel object(*meshes.Get(task->mesh_path()), task->object.X_MO);
    overlays.initial_region_faces = RegionFaces(object, *task, task->initial, meshes);
    overlays.desired_region_faces = RegionFaces(object, *task, task->desired, meshes);
  } else {
    overlays.title = header.task;
    std::fprintf(stderr,
                 "%s: no task \"%s\" found (name it with --task); contact regions and the desired "
                 "pose are not drawn\n",
                 log_file.c_str(), header.task.c_str());
  }
  // The violations `ihmbench check` finds, the geometric cross-check included.
  std::string no_geometry;
  const auto geometry = rules::LoadLogGeometry(header, log_file, &no_geometry);
  for (const auto& v : rules::CheckSteps(header, steps, {}, geometry.get()).violations) {
    overlays.violations.push_back({v.t_start_s, v.t_end_s, v.rule + ": " + v.sentence});
  }
  return out;
}

}  // namespace ihm::apps
