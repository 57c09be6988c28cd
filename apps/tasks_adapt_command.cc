// ihmbench tasks adapt: the paper's tasks adapted to a parallel gripper
// (planning/task_adaptation.h).
#include <fnmatch.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "apps/commands.h"
#include "apps/paths.h"
#include "apps/task_index.h"
#include "core/input_error.h"
#include "core/mesh.h"
#include "core/mesh_io.h"
#include "core/task.h"
#include "fixtures/gripper_model.h"
#include "planning/task_adaptation.h"

namespace ihm::apps {
namespace {

namespace fs = std::filesystem;

// The shipped tasks the pattern names, each a Level I one (hand poses only).
std::vector<Task> SourceTasks(const std::string& pattern) {
  std::vector<Task> out;
  for (const auto& [name, task] : LoadTaskIndex({(DataRoot() / "scenes" / "tasks").string()})) {
    if (fnmatch(pattern.c_str(), name.c_str(), 0) != 0) continue;
    if (task.level != 1) {
      throw InputError("--tasks", pattern,
                       name + " is a Level " + std::to_string(task.level) +
                           " task: adapt takes Level I tasks, whose change is the hand pose alone");
    }
    out.push_back(task);
  }
  if (out.empty()) throw InputError("--tasks", pattern, "matches no shipped task");
  return out;
}

// "paper/level1/013_apple-i1-d1" becomes "adapted/<preset>/level1/013_apple-i1-d1", written to
// <out>/level1-013_apple-i1-d1.json.
Task AdaptedTask(const Task& source, const planning::Adaptation& a, const std::string& preset,
                 const fs::path& file) {
  std::string rest = source.name;
  if (rest.rfind("paper/", 0) == 0) rest = rest.substr(6);
  Task task = source;
  task.name = "adapted/" + preset + "/" + rest;
  task.file = file;
  task.object.mesh = fs::absolute(source.mesh_path())
                         .lexically_normal()
                         .lexically_relative(fs::absolute(file).parent_path());
  task.initial = GraspSpec{};
  task.initial.X_OH = a.X_OH_initial;
  task.desired = GraspSpec{};
  task.desired.X_OH = a.X_OH_desired;
  task.notes = "Adapted to the " + preset +
               " by `ihmbench tasks adapt` (the paper's Sec. II-C): H_i is the pinch nearest the "
               "source's H_i, H_d = T * H_i with the source's T = H_d * inverse(H_i) "
               "(docs/paper-tasks.md). The source's notes: " +
               source.notes;
  TaskAdaptation provenance;
  provenance.from = source.name;
  provenance.gripper = preset;
  provenance.T = a.T;
  provenance.X_OH_source = *source.initial.X_OH;
  provenance.distance_m = a.position_m;
  provenance.rotation_deg = a.rotation_rad * 180.0 / M_PI;
  task.adaptation = provenance;
  return task;
}

}  // namespace

int RunTasksAdapt(const TasksAdaptOptions& options) {
  GripperSpec spec;
  spec.preset = options.gripper;
  const fixtures::GripperModel gripper = fixtures::GripperFromSpec(spec, "--gripper", "");
  const std::vector<Task> sources = SourceTasks(options.tasks);
  const fs::path out = options.out_dir.empty()
                           ? DataRoot() / "scenes" / "tasks" / "adapted" / options.gripper
                           : fs::path(options.out_dir);
  MakeOutputFolder(out, "--out");

  // Each object's mesh in O and its pinches, shared by its tasks.
  struct Object {
    TriangleMesh mesh_O;
    std::unique_ptr<TriangleBvh> bvh;
    Eigen::Vector3d com_O;
    planning::PinchCandidates candidates;
  };
  std::map<std::string, Object> objects;
  std::map<std::string, std::string> unserved;  // by source name: why
  int written = 0;
  for (const Task& source : sources) {
    planning::AdaptationOptions adapt;
    adapt.sampling.seed = static_cast<std::uint64_t>(options.seed);
    adapt.sampling.friction = source.object.friction;
    adapt.sampling.mass_kg = source.object.mass_kg;
    const std::string key = source.object.id + "|" + source.mesh_path().string();
    auto [it, first] = objects.try_emplace(key);
    Object& object = it->second;
    if (first) {
      object.mesh_O = Transformed(LoadMesh(source.mesh_path()), source.object.X_MO.inverse());
      object.bvh = std::make_unique<TriangleBvh>(object.mesh_O);
      object.com_O = VolumeCentroid(object.mesh_O);
    }
    adapt.sampling.bvh = object.bvh.get();
    if (first)
      object.candidates = planning::CandidatePinches(object.mesh_O, object.com_O, gripper, adapt);
    const planning::AdaptationResult result =
        planning::AdaptChange(*source.initial.X_OH, *source.desired.X_OH, object.candidates,
                              object.mesh_O, object.com_O, gripper, adapt);
    if (!result.adaptation) {
      unserved[source.name] = result.why_not;
      continue;
    }
    std::string stem = source.file.stem().string();
    const fs::path file = FileInFolder(out, stem + ".json", source.file.string(), "name");
    WriteTask(AdaptedTask(source, *result.adaptation, options.gripper, file), file);
    ++written;
  }
  std::ofstream list(out / "unserved.txt");
  list << "# Tasks `ihmbench tasks adapt --gripper " << options.gripper << " --tasks '"
       << options.tasks << "'` could not adapt, and why.\n";
  for (const auto& [name, why] : unserved) list << name << ": " << why << "\n";
  if (!list) throw InputError((out / "unserved.txt").string(), "", "cannot be written");
  std::printf("adapted %d of %zu tasks to the %s in %s; %zu unserved, listed in %s\n", written,
              sources.size(), options.gripper.c_str(), out.string().c_str(), unserved.size(),
              (out / "unserved.txt").string().c_str());
  return 0;
}

}  // namespace ihm::apps
