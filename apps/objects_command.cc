// `ihmbench objects`: the shipped objects with their collision geometry, and how far that
// geometry is from the visual mesh (two-sided Hausdorff distance), the check that the simulated
// contacts happen where the scored mesh says they do.
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "apps/commands.h"
#include "apps/paths.h"
#include "core/input_error.h"
#include "core/mesh_io.h"
#include "scoring/surface_distance.h"
#include "sim/convex_decomposition.h"
#include "sim/object_spec.h"

namespace ihm::apps {

int RunObjects(const ObjectsOptions& options) {
  namespace fs = std::filesystem;
  const fs::path ycb =
      options.ycb_dir.empty() ? DataRoot() / "data" / "ycb" : fs::path(options.ycb_dir);
  if (!fs::is_directory(ycb)) throw InputError(ycb.string(), "", "not a folder of YCB objects");
  std::vector<fs::path> folders;
  for (const auto& entry : fs::directory_iterator(ycb)) {
    if (entry.is_directory() && fs::exists(entry.path() / "textured.obj"))
      folders.push_back(entry.path());
  }
  std::sort(folders.begin(), folders.end());
  if (!options.json) {
    std::printf("%-26s %8s %5s %9s %10s %10s %8s\n", "object", "faces", "hulls", "hull_vtx",
                "vis->col", "col->vis", "mean");
    std::printf("%-26s %8s %5s %9s %10s %10s %8s\n", "", "", "", "", "max mm", "max mm", "mm");
  }
  for (const fs::path& folder : folders) {
    const fs::path mesh_file = folder / "textured.obj";
    const TriangleMesh visual = LoadMesh(mesh_file);
    if (options.generate_hulls) {
      for (const fs::path& old : sim::CollisionHullFiles(mesh_file)) {
        if (old.filename().string().rfind(sim::kGeneratedHullPrefix, 0) == 0) fs::remove(old);
      }
      const auto pieces = sim::DecomposeConvex(visual);
      for (std::size_t k = 0; k < pieces.size(); ++k) {
        WriteStl(pieces[k].hull, folder / (sim::kGeneratedHullPrefix + std::to_string(k) + ".stl"));
      }
    }
    std::vector<TriangleMesh> hulls;
    std::size_t hull_vertices = 0;
    for (const fs::path& file : sim::CollisionHullFiles(mesh_file)) {
      hulls.push_back(LoadMesh(file));
      hull_vertices += hulls.back().vertices.size();
    }
    if (hulls.empty())
      throw InputError(
          mesh_file.string(), "",
          "no collision hulls (collision_ihm_K.stl or collision_coacd_K.stl) beside it");
    const scoring::SurfaceDistance d =
        scoring::VisualToHullsDistance(visual, hulls, options.samples);
    const std::string id = folder.filename().string();
    if (options.json) {
      const nlohmann::ordered_json line = {
          {"object", id},
          {"faces", visual.faces.size()},
          {"hulls", hulls.size()},
          {"hull_vertices", hull_vertices},
          {"visual_to_collision_max_m", d.visual_to_collision_max_m},
          {"collision_to_visual_max_m", d.collision_to_visual_max_m},
          {"hausdorff_m", d.hausdorff_m()},
          {"mean_m", d.mean_m},
          {"sample_spacing_m", d.sample_spacing_m}};
      std::printf("%s\n", line.dump().c_str());
    } else {
      std::printf("%-26s %8zu %5zu %9zu %10.2f %10.2f %8.2f\n", id.c_str(), visual.faces.size(),
                  hulls.size(), hull_vertices, d.visual_to_collision_max_m * 1000,
                  d.collision_to_visual_max_m * 1000, d.mean_m * 1000);
    }
    std::fflush(stdout);
  }
  return 0;
}

}  // namespace ihm::apps
