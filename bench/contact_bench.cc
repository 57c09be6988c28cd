// The separating axis test of a finger pad against one hull piece in contact: Bullet's
// (btPolyhedralContactClipping::findSeparatingAxis) against the world's own
// (sim::FindPenetrationAxis), on hulls of 24 to 128 random points (the decomposition's pieces
// have up to 128 vertices), at 1,000 poses where they overlap.
//   build/release/bin/contact_bench
#include <memory>
#include <random>
#include <vector>

#include <BulletCollision/NarrowPhaseCollision/btPolyhedralContactClipping.h>
#include <benchmark/benchmark.h>

#include "sim/bullet/box_hull_collision.h"

namespace {

using ihm::sim::FeaturesOf;
using ihm::sim::FindPenetrationAxis;
using ihm::sim::PolyhedronFeatures;

struct NoContacts : btDiscreteCollisionDetectorInterface::Result {
  void setShapeIdentifiersA(int, int) override {}
  void setShapeIdentifiersB(int, int) override {}
  void addContactPoint(const btVector3&, const btVector3&, btScalar) override {}
};

// A YuMi pad and a hull piece, and poses of the pad where the two overlap.
struct Pair {
  btBoxShape pad{btVector3(0.0225f, 0.006f, 0.003f)};
  btConvexHullShape hull;
  std::vector<btTransform> X_WPad;

  explicit Pair(int points) {
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> uniform(-1.0, 1.0);
    std::normal_distribution<double> normal(0.0, 1.0);
    for (int i = 0; i < points; ++i) {
      const btVector3 v(btScalar(normal(rng)), btScalar(normal(rng)), btScalar(normal(rng)));
      hull.addPoint(v.normalized() * btVector3(0.02f, 0.015f, 0.01f),
                    false);  // on an ellipsoid: every point a vertex
    }
    pad.setMargin(0.0005f);
    pad.initializePolyhedralFeatures();
    hull.setMargin(0.0005f);
    hull.recalcLocalAabb();
    hull.initializePolyhedralFeatures();
    while (X_WPad.size() < 1000) {
      const btTransform X(btQuaternion(btScalar(normal(rng)), btScalar(normal(rng)),
                                       btScalar(normal(rng)), btScalar(normal(rng)))
                              .normalized(),
                          btVector3(btScalar(0.025 * uniform(rng)), btScalar(0.02 * uniform(rng)),
                                    btScalar(0.014 * uniform(rng))));
      btVector3 axis;
      NoContacts contacts;
      if (btPolyhedralContactClipping::findSeparatingAxis(
              *pad.getConvexPolyhedron(), *hull.getConvexPolyhedron(), X,
              btTransform::getIdentity(), axis, contacts)) {
        X_WPad.push_back(X);
      }
    }
  }
};

void BM_BulletSat(benchmark::State& state) {
  Pair pair(static_cast<int>(state.range(0)));
  std::size_t k = 0;
  for (auto _ : state) {
    btVector3 axis;
    NoContacts contacts;
    benchmark::DoNotOptimize(btPolyhedralContactClipping::findSeparatingAxis(
        *pair.pad.getConvexPolyhedron(), *pair.hull.getConvexPolyhedron(),
        pair.X_WPad[k++ % pair.X_WPad.size()], btTransform::getIdentity(), axis, contacts));
  }
  state.counters["vertices"] = pair.hull.getConvexPolyhedron()->m_vertices.size();
}
BENCHMARK(BM_BulletSat)->Arg(24)->Arg(64)->Arg(128);

void BM_OwnSat(benchmark::State& state) {
  Pair pair(static_cast<int>(state.range(0)));
  const PolyhedronFeatures pad = FeaturesOf(*pair.pad.getConvexPolyhedron()),
                           hull = FeaturesOf(*pair.hull.getConvexPolyhedron());
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(FindPenetrationAxis(pad, pair.X_WPad[k++ % pair.X_WPad.size()], hull,
                                                 btTransform::getIdentity()));
  }
  state.counters["vertices"] = pair.hull.getConvexPolyhedron()->m_vertices.size();
}
BENCHMARK(BM_OwnSat)->Arg(24)->Arg(64)->Arg(128);

}  // namespace

BENCHMARK_MAIN();
