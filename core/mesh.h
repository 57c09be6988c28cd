#pragma once
#include <array>
#include <random>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/pose.h"

namespace ihm {

// An indexed triangle mesh in the frame of its file (M), metres. Faces keep the file's triangle
// order, so a task's {"faces": [...]} indices stay valid; they wind counter-clockwise seen from
// outside for the YCB scans.
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> faces;

  bool empty() const { return faces.empty(); }
};

// Unit normal of face f (zero for a degenerate face).
Eigen::Vector3d FaceNormal(const TriangleMesh& mesh, int f);
double FaceArea(const TriangleMesh& mesh, int f);
// Area-weighted unit vertex normals, one per vertex.
std::vector<Eigen::Vector3d> VertexNormals(const TriangleMesh& mesh);

Eigen::AlignedBox3d BoundingBox(const TriangleMesh& mesh);
double SurfaceArea(const TriangleMesh& mesh);
// Signed enclosed volume by the divergence theorem: positive for a closed, outward-wound mesh.
double EnclosedVolume(const TriangleMesh& mesh);
// Centroid of the enclosed volume (uniform density). Requires a non-zero enclosed volume.
Eigen::Vector3d VolumeCentroid(const TriangleMesh& mesh);

// Inertia tensor (kg·m²) of the enclosed volume at uniform density with total `mass_kg`, about
// VolumeCentroid, in the mesh frame. Requires a non-zero enclosed volume.
Eigen::Matrix3d VolumeInertia(const TriangleMesh& mesh, double mass_kg);

// A point drawn uniformly over the surface: a face with probability proportional to its area,
// then uniformly inside it.
struct SurfaceSample {
  Eigen::Vector3d point;
  int face = -1;
};
std::vector<SurfaceSample> SampleSurface(const TriangleMesh& mesh, int count, std::mt19937_64& rng);

// Closed, outward-wound surfaces of a box (full extents, centred on the origin; 12 triangles) and
// of a cylinder along z (centred; `sides` facets round it), as the logs' box_m and cylinder_m.
TriangleMesh BoxSurface(const Eigen::Vector3d& size);
TriangleMesh CylinderSurface(double diameter, double length, int sides = 32);

// The mesh with every vertex mapped from its frame M into A by X_AM.
TriangleMesh Transformed(const TriangleMesh& mesh, const Pose& X_AM);

}  // namespace ihm
