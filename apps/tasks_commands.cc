#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>

#include "apps/commands.h"
#include "apps/paths.h"
#include "apps/task_index.h"
#include "core/input_error.h"
#include "core/paper_import.h"
#include "core/task.h"
#include "core/task_assets.h"

namespace ihm::apps {
namespace {

const char* LevelName(int level) { return level == 1 ? "I" : level == 2 ? "II" : "III"; }

EulerOrder ParseEuler(const std::string& text) {
  if (text == "rx-ry-rz") return EulerOrder::kRxRyRz;
  if (text == "rz-ry-rx") return EulerOrder::kRzRyRx;
  throw InputError("--euler", "",
                   "unknown Euler convention \"" + text + "\" (expected rx-ry-rz or rz-ry-rx)");
}

}  // namespace

int RunTasksList(const TasksListOptions& options) {
  std::vector<std::string> paths = options.paths;
  if (paths.empty()) paths.push_back((DataRoot() / "scenes" / "tasks").string());
  const auto files = ExpandJsonPaths(paths);
  std::printf("%-44s %-5s %-26s %s\n", "name", "level", "object", "file");
  for (const auto& file : files) {
    const Task task = ReadTask(file);
    std::printf("%-44s %-5s %-26s %s\n", task.name.c_str(), LevelName(task.level),
                task.object.id.c_str(), file.string().c_str());
  }
  std::printf("%zu tasks\n", files.size());
  return 0;
}

int RunTasksValidate(const TasksValidateOptions& options) {
  const auto files = ExpandJsonPaths(options.paths);
  if (files.empty())
    throw InputError(options.paths.empty() ? "" : options.paths[0], "", "no task files found");
  MeshCache meshes;
  std::map<std::string, std::string> file_of_name;
  int bad = 0;
  for (const auto& file : files) {
    try {
      const Task task = ReadTask(file);
      CheckTaskAssets(task, meshes);
      const auto [it, inserted] = file_of_name.emplace(task.name, file.string());
      if (!inserted) {
        throw InputError(file.string(), "name",
                         "\"" + task.name + "\" is also the name of " + it->second);
      }
    } catch (const InputError& e) {
      // One line per bad file; the others are still checked.
      std::fprintf(stderr, "%s\n", e.what());
      ++bad;
    }
  }
  std::printf("validated %zu task files: %zu ok, %d invalid\n", files.size(), files.size() - bad,
              bad);
  return bad == 0 ? 0 : 2;
}

int RunTasksImportPaper(const TasksImportPaperOptions& options) {
  PaperImportOptions import;
  import.euler_level1 = ParseEuler(options.euler.empty() ? options.euler_level1 : options.euler);
  import.euler_level3 = ParseEuler(options.euler.empty() ? options.euler_level3 : options.euler);
  import.ycb_dir = options.ycb_dir;
  import.out_dir = options.out_dir;
  import.region_radius_m = options.region_radius_m;
  import.friction = options.friction;
  std::vector<std::filesystem::path> csv_files(options.csv_files.begin(), options.csv_files.end());

  MakeOutputFolder(import.out_dir, "--out");
  const PaperImport result = ImportPaperTasks(csv_files, import);
  int count[4] = {0, 0, 0, 0};
  for (const Task& task : result.tasks) {
    WriteTask(task, task.file);
    ++count[task.level];
  }
  for (const auto& reg : result.registrations) {
    std::printf(
        "registered %-22s X_MO = translation (%.5f, %.5f, %.5f) m from the %s; contacts to "
        "surface:",
        reg.object_id.c_str(), reg.X_MO.translation().x(), reg.X_MO.translation().y(),
        reg.X_MO.translation().z(), reg.candidate.c_str());
    for (double d : reg.contact_distance_m) std::printf(" %.2f", d * 1000);
    std::printf(" mm; fingertips facing (cos):");
    for (double c : reg.facing_cos) std::printf(" %.3f", c);
    std::printf("\n");
  }
  for (const auto& finding : result.findings) std::printf("note: %s\n", finding.c_str());
  std::printf("wrote %d Level I, %d Level II and %d Level III tasks to %s\n", count[1], count[2],
              count[3], import.out_dir.string().c_str());
  return 0;
}

int RunTasksPlanar(const TasksPlanarOptions& options) {
  // All tasks first: a bad one writes nothing.
  std::vector<Task> planar;
  for (const std::string& name : options.tasks) {
    const Task task = ReadTaskFileOrName(name, "--task");
    planar.push_back(
        PlanarVersion(task, options.max_offset_m, options.max_tilt_deg * M_PI / 180.0));
  }
  for (Task& task : planar) {
    // "planar/<object>/<change>" goes to <out>/<object>/<change>.json.
    const std::string relative = task.name.substr(std::string("planar/").size());
    const std::filesystem::path dir = options.out_dir.empty()
                                          ? DataRoot() / "scenes" / "tasks" / "planar"
                                          : std::filesystem::path(options.out_dir);
    const std::filesystem::path file =
        std::filesystem::absolute(FileInFolder(dir, relative + ".json", task.file.string(), "name"))
            .lexically_normal();
    // Paths inside a task are relative to it: re-anchor them at the new file.
    const std::filesystem::path mesh =
        std::filesystem::absolute(task.mesh_path()).lexically_normal();
    for (GraspSpec* grasp : {&task.initial, &task.desired}) {
      if (grasp->contact_region && grasp->contact_region->kind == ContactRegion::Kind::kMesh) {
        const auto region = std::filesystem::absolute(task.ResolvePath(grasp->contact_region->mesh))
                                .lexically_normal();
        grasp->contact_region->mesh = region.lexically_relative(file.parent_path());
      }
    }
    task.object.mesh = mesh.lexically_relative(file.parent_path());
    MakeOutputFolder(file.parent_path(), "--out");
    WriteTask(task, file);
    std::printf("%s -> %s\n", task.name.c_str(), file.string().c_str());
  }
  return 0;
}

}  // namespace ihm::apps
