// `ihmbench tasks generate`: the strategy task suite (scenes/tasks/primitives/): for each object,
// one task per primitive change (pivot, slide, flip), its grasps sampled on the mesh for the
// gripper that takes them (planning/primitive_tasks.h).
#include <cstdio>
#include <filesystem>

#include "apps/commands.h"
#include "apps/paths.h"
#include "core/input_error.h"
#include "core/mesh_io.h"
#include "core/paper_import.h"
#include "core/task.h"
#include "fixtures/gripper_model.h"
#include "planning/primitive_tasks.h"

namespace ihm::apps {
namespace {

namespace fs = std::filesystem;

GraspSpec GraspOf(const planning::AntipodalGrasp& g, double region_radius_m) {
  GraspSpec spec;
  spec.X_OH = g.X_OH;
  spec.contacts_O = {g.contact_O[0], g.contact_O[1]};
  ContactRegion region;
  region.kind = ContactRegion::Kind::kAroundContacts;
  region.radius_m = region_radius_m;
  spec.contact_region = region;
  return spec;
}

}  // namespace

int RunTasksGenerate(const TasksGenerateOptions& options) {
  const fs::path ycb =
      options.ycb_dir.empty() ? DataRoot() / "data" / "ycb" : fs::path(options.ycb_dir);
  const auto masses = ReadYcbMasses(ycb);
  const fs::path out = options.out_dir.empty() ? DataRoot() / "scenes" / "tasks" / "primitives"
                                               : fs::path(options.out_dir);
  std::vector<std::string> presets = fixtures::GripperPresetNames();  // smallest stroke first
  if (options.gripper != "auto") presets = {options.gripper};
  MakeOutputFolder(out, "--out");
  int written = 0, missing = 0;
  for (const std::string& id : options.objects) {
    const fs::path mesh_file = ycb / id / "textured.obj";
    const auto mass = masses.find(id);
    if (mass == masses.end())
      throw InputError((ycb / "masses.csv").string(), id, "no mass for this object");
    const TriangleMesh mesh = LoadMesh(mesh_file);
    const Eigen::Vector3d com = VolumeCentroid(mesh);
    planning::GraspSamplingOptions sampling;
    sampling.seed = options.seed;
    sampling.friction = options.friction;
    sampling.mass_kg = mass->second;  // grasps whose grip cannot hold it are left out
    const auto found = planning::GraspsForSmallestGripper(mesh, com, presets, sampling);
    const fixtures::GripperModel& gripper = found.gripper;
    const std::vector<planning::AntipodalGrasp>& grasps = found.grasps;
    const std::string& preset = gripper.preset;
    if (grasps.empty()) {
      std::printf(
          "%s: no antipodal grasp for any gripper tried (or none whose grip holds it); skipped\n",
          id.c_str());
      continue;
    }
    // The scene must have this gripper as hand 0: the grasps are for its stroke and grip.
    std::printf("%s: grasps for the %s gripper\n", id.c_str(), preset.c_str());
    for (const planning::Primitive& primitive : planning::DefaultPrimitives()) {
      const auto pair = planning::MakePrimitive(mesh, com, gripper, grasps, primitive, sampling,
                                                options.pushable_slides);
      if (!pair) {
        const bool push_wanted =
            options.pushable_slides && primitive.kind == planning::PrimitiveKind::kSlide;
        std::printf("%-24s %-12s no grasp allows it with %s%s\n", id.c_str(),
                    primitive.name().c_str(), preset.c_str(),
                    push_wanted ? " (as a slide a push can make)" : "");
        ++missing;
        continue;
      }
      Task task;
      task.name = "primitives/" + id + "/" + primitive.name();
      task.level = 3;
      task.source = "ihmbench tasks generate --seed " + std::to_string(options.seed) +
                    (options.pushable_slides ? " --pushable-slides" : "") +
                    " (antipodal grasps sampled on the google_16k mesh)";
      task.object.id = id;
      task.file = FileInFolder(out, id + "-" + primitive.name() + ".json", "--objects", "");
      task.object.mesh = fs::absolute(mesh_file).lexically_normal().lexically_relative(
          fs::absolute(out).lexically_normal());
      task.object.mass_kg = mass->second;
      task.object.friction = options.friction;
      task.initial = GraspOf(pair->initial, options.region_radius_m);
      task.desired = GraspOf(pair->desired, options.region_radius_m);
      char notes[256];
      std::snprintf(
          notes, sizeof notes,
          "%s for the %s gripper (grasp widths %.1f and %.1f mm). O is the mesh frame. Bimanual "
          "strategies attempt the same tasks in a two-hand scene.",
          primitive.name().c_str(), preset.c_str(), pair->initial.width_m * 1000,
          pair->desired.width_m * 1000);
      task.notes = notes;
      WriteTask(task, task.file);
      ++written;
      std::printf("%-24s %-12s %s\n", id.c_str(), primitive.name().c_str(),
                  task.file.string().c_str());
    }
  }
  std::printf("wrote %d tasks to %s (%d changes no sampled grasp allows)\n", written,
              out.string().c_str(), missing);
  return 0;
}

}  // namespace ihm::apps
