#include "planning/graph_cache.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <optional>

#include "core/input_error.h"
#include "core/mesh_io.h"
#include "core/sha256.h"

namespace ihm::planning {

std::filesystem::path DefaultCacheDir() {
  const auto env = [](const char* name) -> std::optional<std::filesystem::path> {
    const char* value = std::getenv(name);
    if (value == nullptr || *value == '\0') return std::nullopt;
    return std::filesystem::path(value);
  };
  if (auto dir = env("IHMBENCH_CACHE")) return *dir;
  if (auto dir = env("XDG_CACHE_HOME")) return *dir / "ihmbench";
  if (auto dir = env("HOME")) return *dir / ".cache" / "ihmbench";
  return ".ihmbench-cache";
}

std::string GraphKey(const Task& task, const fixtures::GripperModel& g, const GraphOptions& o) {
  std::string inputs =
      "ihmbench.dmg/1 mesh " + Sha256OfFile(task.mesh_path()) + " gripper " + g.preset;
  const auto add = [&](double value) {
    char text[32];
    std::snprintf(text, sizeof text, " %.17g", value);
    inputs += text;
  };
  const Pose& X = task.object.X_MO;
  const Eigen::Quaterniond q = X.rotation();
  for (double v :
       {X.translation().x(), X.translation().y(), X.translation().z(), q.w(), q.x(), q.y(), q.z()})
    add(v);
  for (double v : {g.max_width_m, g.pad_size_m.x(), g.pad_size_m.y(), g.pad_size_m.z(),
                   g.finger_length_m, g.palm_size_m.x(), g.palm_size_m.y(), g.palm_size_m.z()}) {
    add(v);
  }
  for (double v :
       {o.area_size_m, o.area_normal_deg, o.edge_normal_deg, static_cast<double>(o.angle_steps),
        o.friction, o.clearance_m, o.min_width_m, o.collision_tolerance_m, o.seat_tolerance_m}) {
    add(v);
  }
  return Sha256Hex(inputs);
}

CachedGraph GraphForTask(const Task& task, const fixtures::GripperModel& gripper,
                         const GraphOptions& options, const std::filesystem::path& cache_dir) {
  const auto started = std::chrono::steady_clock::now();
  TriangleMesh mesh_O = Transformed(LoadMesh(task.mesh_path()), task.object.X_MO.inverse());
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  };
  std::filesystem::path file;
  std::string note;
  if (!cache_dir.empty()) {
    file = cache_dir / "dmg" / (GraphKey(task, gripper, options) + ".json");
    if (std::filesystem::exists(file)) {
      try {
        ManipulationGraph graph = ManipulationGraph::Load(file, mesh_O);
        return {std::move(graph), true, elapsed(), file, ""};
      } catch (const InputError& e) {
        note = std::string("rebuilt the cached graph: ") + e.what();
      }
    }
  }
  ManipulationGraph graph = ManipulationGraph::Build(std::move(mesh_O), gripper, options);
  if (!file.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(file.parent_path(), ec);
    try {
      graph.Save(file);
    } catch (const std::exception& e) {  // a read-only cache costs time, not the plan
      note += std::string(note.empty() ? "" : "; ") + "could not cache the graph: " + e.what();
    }
  }
  return {std::move(graph), false, elapsed(), file, note};
}

}  // namespace ihm::planning
