#pragma once
// How far apart two surfaces are: the two-sided Hausdorff distance between an object's visual
// mesh and its collision geometry (a union of convex hulls), estimated on dense area-weighted
// samples of both: each sample's exact distance to the other surface's nearest face. The maxima
// can miss a worse spot between samples by about the sample spacing (reported with the result).
#include <cstdint>
#include <vector>

#include "core/mesh.h"

namespace ihm::scoring {

struct SurfaceDistance {
  double visual_to_collision_max_m = 0.0;  // worst visual point from the collision surface
  double collision_to_visual_max_m = 0.0;  // worst collision-surface point from the visual mesh
  double mean_m = 0.0;                     // mean over both sample sets
  double sample_spacing_m = 0.0;           // mean spacing of the samples: the estimate's resolution
  double hausdorff_m() const {
    return std::max(visual_to_collision_max_m, collision_to_visual_max_m);
  }
};

// `hulls` are closed convex meshes in the visual mesh's frame; the parts of a hull's surface
// inside another hull, or within a 0.6 mm seam of it, are not on the union's surface and are
// left out.
SurfaceDistance VisualToHullsDistance(const TriangleMesh& visual,
                                      const std::vector<TriangleMesh>& hulls, int samples = 40000,
                                      std::uint64_t seed = 1);

}  // namespace ihm::scoring
