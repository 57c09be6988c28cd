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

// The tasks `pattern` names, each a Level I one (hand poses only): a task file or a folder of them
// (a user's own), else a pattern over the shipped tasks' names.
std::vector<Task> SourceTasks(const std::string& pattern) {
  const bool own = fs::exists(pattern);
  std::vector<Task> out;
  for (const auto& [name, task] :
       LoadTaskIndex({own ? pattern : (DataRoot() / "scenes" / "tasks").string()})) {
    if (!own && fnmatch(pattern.c_str(), name.c_str(), 0) != 0) continue;
    if (task.level != 1) {
      throw InputError("--tasks", pattern,
                       name + " is a Level " + std::to_string(task.level) +
                           " task: adapt takes Level I tasks, whose change is the hand pose alone");
    }
    out.push_back(task);
  }
  if (out.empty())
    throw InputError("--tasks", pattern, own ? "holds no task file" : "matches no shipped task");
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

// The Level II version of an adapted task (paper Sec. II-A): C_i and C_d are discs of
// kRegionRadius_m round the pads' contacts at H_i^rob and T · H_i^rob; H_i stays as the grasp the
// setup makes, the hand pose at the goal is free. Named "adapted/<preset>/level2/...", written
// beside the Level I one as level2-<...>.json.
constexpr double kRegionRadius_m = 0.01;  // as the paper's own Level III tasks (paper-tasks.md)

Task RegionTaskOf(const Task& adapted, const planning::Adaptation& a, const fs::path& file) {
  Task task = adapted;
  task.level = 2;
  const std::string level1 = "/level1/";
  const std::size_t at = task.name.find(level1);
  if (at != std::string::npos) {
    task.name.replace(at, level1.size(), "/level2/");
  } else {
    task.name += "-level2";  // a user's own Level I task
  }
  task.file = file;
  ContactRegion disc;
  disc.kind = ContactRegion::Kind::kAroundContacts;
  disc.radius_m = kRegionRadius_m;
  task.initial.contacts_O = {a.contacts_initial_O[0], a.contacts_initial_O[1]};
  task.initial.contact_region = disc;
  task.desired = GraspSpec{};
  task.desired.contacts_O = {a.contacts_desired_O[0], a.contacts_desired_O[1]};
  task.desired.contact_region = disc;
  task.notes = "The Level II version of " + adapted.name +
               ": C_i and C_d are discs of 1 cm round the pads' contacts at H_i and at T * H_i; "
               "the goal is C_d, the hand pose there is free, and H_i is kept as the grasp the "
               "setup makes. " +
               adapted.notes;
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
    const Task adapted = AdaptedTask(source, *result.adaptation, options.gripper, file);
    WriteTask(adapted, file);
    const std::string region_stem =
        stem.rfind("level1-", 0) == 0 ? "level2-" + stem.substr(7) : stem + "-level2";
    const fs::path region_file =
        FileInFolder(out, region_stem + ".json", source.file.string(), "name");
    WriteTask(RegionTaskOf(adapted, *result.adaptation, region_file), region_file);
    ++written;
  }
  std::ofstream list(out / "unserved.txt");
  list << "# Tasks `ihmbench tasks adapt --gripper " << options.gripper << " --tasks '"
       << options.tasks << "'` could not adapt, and why.\n";
  for (const auto& [name, why] : unserved) list << name << ": " << why << "\n";
  if (!list) throw InputError((out / "unserved.txt").string(), "", "cannot be written");
  std::printf(
      "adapted %d of %zu tasks to the %s in %s, each also as a Level II task; %zu "
      "unserved, listed in %s\n",
      written, sources.size(), options.gripper.c_str(), out.string().c_str(), unserved.size(),
      (out / "unserved.txt").string().c_str());
  return 0;
}

}  // namespace ihm::apps
