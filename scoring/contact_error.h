#pragma once
// The paper's Algorithm 1: the contact-region error max_d = max_{v ∈ P_r} min_{p ∈ V_c} G(v, p),
// with G Euclidean (G_euc, Eq. 4) or geodesic (G_geo, Eq. 5).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/task.h"
#include "core/task_assets.h"
#include "core/trial.h"
#include "scoring/object_model.h"

namespace ihm::scoring {

// Distance under which a link (or region) surface counts as touching the object without
// penetrating it; docs/scoring.md explains the choice.
inline constexpr double kTouchTolerance_m = 0.001;

// V_c: the object vertices of a contact region (lines 4–6). A region mesh is in the object mesh's
// file frame M (like the object mesh) and is resolved against the task file.
std::vector<int> RegionVertices(ObjectModel& object, const Task& task, const GraspSpec& grasp,
                                MeshCache& meshes, double tolerance_m = kTouchTolerance_m);

// A contact point farther than this from every object vertex is reported: likely a wrong frame.
inline constexpr double kFarContact_m = 0.01;

// P_r: the object vertices nearest to where the listed links touch the object (lines 7–10). Link
// meshes are in their link frame, posed by pose_in_object, and resolved against `base_dir`.
// *remarks gets one sentence per link that touches nothing and per far-off contact point.
std::vector<int> ReachedVertices(ObjectModel& object, const std::vector<LinkContact>& contacts,
                                 const std::filesystem::path& base_dir, MeshCache& meshes,
                                 std::vector<std::string>* remarks,
                                 double tolerance_m = kTouchTolerance_m);

struct ContactError {
  std::optional<double> g_euc_m;
  std::optional<double> g_geo_m;
  std::string g_euc_reason;
  std::string g_geo_reason;
};

// A desired region prepared for scoring many trials against it.
struct PreparedRegion {
  std::vector<int> vertices;  // V_c
  SourceField field;
  std::vector<Eigen::Vector3d> points;  // their positions, for G_euc
};
PreparedRegion PrepareRegion(ObjectModel& object, std::vector<int> region_vertices);

// Lines 11–19 with both metrics; the geodesic one with `method`.
ContactError ContactRegionError(const ObjectModel& object, const PreparedRegion& region,
                                const std::vector<int>& reached_vertices, GeodesicMethod method);
ContactError ContactRegionError(ObjectModel& object, const std::vector<int>& region_vertices,
                                const std::vector<int>& reached_vertices, GeodesicMethod method);

}  // namespace ihm::scoring
