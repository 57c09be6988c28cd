#pragma once
// Collision geometry for an object: a few convex hulls whose union stays within a tolerance of
// the scanned surface. The solid is split in two (the worst piece, across an axis, at a quarter,
// half or three quarters of it or through its worst point) until every piece's hull bridges no
// concavity deeper than the tolerance; each hull is then thinned to the points that matter.
// Deterministic: the same mesh and options give the same hulls. Implemented with Bullet's hull
// computer (sim/bullet/convex_decomposition.cc).
#include <vector>

#include "core/mesh.h"

namespace ihm::sim {

struct DecompositionOptions {
  double tolerance_m = 0.0015;  // largest gap a hull may bridge over a concavity
  int max_pieces = 2048;        // a bound on the work; the tolerance decides
  int max_hull_vertices = 128;
  double simplify_m = 0.0005;    // a thinned hull leaves no piece point further out than this
  double cut_spacing_m = 0.002;  // sampling of the solid's cross-section on each cut
};

struct DecompositionPiece {
  TriangleMesh hull;     // closed, outward wound, in the mesh's frame
  double error_m = 0.0;  // deepest concavity its hull bridges (estimated on samples)
};

// `mesh` must be closed and outward wound (the YCB scans are).
std::vector<DecompositionPiece> DecomposeConvex(const TriangleMesh& mesh,
                                                const DecompositionOptions& options = {});

}  // namespace ihm::sim
