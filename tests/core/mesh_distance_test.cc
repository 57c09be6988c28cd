// Signed distances to a mesh: exact on a box, the BVH's nearest point the same as a scan over
// every face, and the sign the winding number's on a scanned YCB mesh.
#include "core/mesh_distance.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "core/mesh_io.h"
#include "core/mesh_query.h"

namespace ihm {
namespace {

const std::filesystem::path kRoot = IHM_SOURCE_ROOT;

// A box's signed distance in closed form (Quilez): the reference for the mesh's.
double BoxDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& half) {
  const Eigen::Vector3d q = p.cwiseAbs() - half;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

TEST(MeshDistance, IsABoxsSignedDistanceInsideAndOut) {
  const Eigen::Vector3d size(0.045, 0.012, 0.006);
  const MeshDistance box(BoxSurface(size));
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-0.04, 0.04);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d p(u(rng), u(rng) / 2, u(rng) / 4);
    const double expected = BoxDistance(p, size / 2);
    const auto hit = box.Closest(p, 1.0);
    ASSERT_TRUE(hit.has_value());
    EXPECT_NEAR(hit->distance, expected, 1e-12) << p.transpose();
    EXPECT_NEAR((hit->point - p).norm(), std::abs(expected), 1e-12);
  }
}

TEST(MeshDistance, AnswersNothingBeyondItsReachOutsideButADeepPointInside) {
  const MeshDistance box(BoxSurface(Eigen::Vector3d(0.1, 0.1, 0.1)));
  EXPECT_FALSE(box.Closest(Eigen::Vector3d(0.06, 0, 0), 0.005).has_value());  // 1 cm out
  const auto deep = box.Closest(Eigen::Vector3d::Zero(), 0.005);              // 5 cm in
  ASSERT_TRUE(deep.has_value());
  EXPECT_DOUBLE_EQ(deep->distance, -0.005);  // at least the reach
}

TEST(MeshDistance, ACylinderIsMeasuredAsItsFacets) {
  const MeshDistance cylinder(CylinderSurface(0.04, 0.1));
  const auto side = cylinder.Closest(Eigen::Vector3d(0.03, 0, 0), 1.0);
  EXPECT_NEAR(side->distance, 0.01, 1e-12);  // one of its 32 edges lies on +x
  const auto top = cylinder.Closest(Eigen::Vector3d(0, 0, 0.045), 1.0);
  EXPECT_NEAR(top->distance, -0.005, 1e-12);
}

TEST(MeshDistance, MatchesAScanAndTheWindingNumberOnAScannedMesh) {
  const TriangleMesh mesh = LoadMesh(kRoot / "data" / "ycb" / "011_banana" / "textured.obj");
  const MeshDistance distance(mesh);
  const Eigen::AlignedBox3d box = distance.bounds();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int inside = 0;
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector3d p =
        box.min() + (box.max() - box.min()).cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng)));
    const SurfacePoint scan = ClosestSurfacePoint(mesh, p);
    const auto hit = distance.Closest(p, 1.0);
    ASSERT_TRUE(hit.has_value());
    EXPECT_NEAR(std::abs(hit->distance), scan.distance, 1e-12);
    const bool winding_inside = WindingNumber(mesh, p) > 0.5;
    EXPECT_EQ(hit->distance < 0, winding_inside) << p.transpose();
    inside += winding_inside;
  }
  EXPECT_GT(inside, 20);  // the test saw both sides
}

}  // namespace
}  // namespace ihm
