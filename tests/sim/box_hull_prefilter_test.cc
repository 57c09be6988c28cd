#include "sim/bullet/box_hull_prefilter.h"

#include <cmath>
#include <random>

#include <BulletCollision/CollisionShapes/btConvexPolyhedron.h>
#include <BulletCollision/NarrowPhaseCollision/btPolyhedralContactClipping.h>
#include <gtest/gtest.h>

namespace ihm::sim {
namespace {

struct NoContacts : btDiscreteCollisionDetectorInterface::Result {
  void setShapeIdentifiersA(int, int) override {}
  void setShapeIdentifiersB(int, int) override {}
  void addContactPoint(const btVector3&, const btVector3&, btScalar) override {}
};

btQuaternion RandomRotation(std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  btQuaternion q(btScalar(normal(rng)), btScalar(normal(rng)), btScalar(normal(rng)), btScalar(normal(rng)));
  return q.normalized();
}

// A YuMi finger pad (45 × 12 × 6 mm, 0.5 mm margin as the world builds it) against a flattened
// hull of 24 random points, a piece like the decomposition's, at random poses around it: every
// pair the test calls apart, Bullet's SAT finds apart too, and it calls apart most of those
// Bullet finds apart.
TEST(BoxHullPrefilter, CallsApartOnlyWhatBulletsSatFindsApart) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  btBoxShape box(btVector3(0.0225f, 0.006f, 0.003f));
  box.setMargin(0.0005f);
  box.initializePolyhedralFeatures();
  btConvexHullShape hull;
  for (int i = 0; i < 24; ++i) {
    hull.addPoint(btVector3(btScalar(0.015 * uniform(rng)), btScalar(0.01 * uniform(rng)), btScalar(0.004 * uniform(rng))), false);
  }
  hull.recalcLocalAabb();
  hull.setMargin(0.0005f);
  hull.initializePolyhedralFeatures();
  ASSERT_NE(hull.getConvexPolyhedron(), nullptr);

  int bullet_apart = 0, called_apart = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const btTransform X_WBox(RandomRotation(rng), btVector3(0, 0, 0));
    const btTransform X_WHull(RandomRotation(rng),
                              btVector3(btScalar(0.04 * uniform(rng)), btScalar(0.025 * uniform(rng)), btScalar(0.02 * uniform(rng))));
    btVector3 axis;
    NoContacts contacts;
    const bool bullet_overlap = btPolyhedralContactClipping::findSeparatingAxis(*box.getConvexPolyhedron(), *hull.getConvexPolyhedron(),
                                                                                X_WBox, X_WHull, axis, contacts);
    const bool apart = BoxApartFromHull(box, X_WBox, hull, X_WHull, 1e-5);
    if (apart) {
      EXPECT_FALSE(bullet_overlap) << "trial " << trial;
    }
    bullet_apart += !bullet_overlap;
    called_apart += apart;
  }
  ASSERT_GT(bullet_apart, 5000);  // the poses span both outcomes
  EXPECT_GT(called_apart, 0.8 * bullet_apart);
}

// Apart only across an edge-edge axis: two edges crossing at right angles, 1 mm apart, the box's
// top edge under the hull's bottom edge. No face axis separates them, so Bullet decides.
TEST(BoxHullPrefilter, LeavesAnEdgeEdgeSeparationToBullet) {
  btBoxShape box(btVector3(0.01f, 0.01f, 0.01f));
  box.setMargin(0.0005f);
  box.initializePolyhedralFeatures();
  btConvexHullShape hull;  // a box of 2 cm
  for (int i = 0; i < 8; ++i) hull.addPoint(btVector3(i & 1 ? 0.01f : -0.01f, i & 2 ? 0.01f : -0.01f, i & 4 ? 0.01f : -0.01f), false);
  hull.recalcLocalAabb();
  hull.setMargin(0.0005f);
  hull.initializePolyhedralFeatures();
  // The box turned 45° about x puts an edge on top at z = 0.01·√2; the hull turned 45° about y
  // puts an edge at the bottom, 1 mm above it.
  const btTransform X_WBox(btQuaternion(btVector3(1, 0, 0), btScalar(SIMD_PI / 4)), btVector3(0, 0, 0));
  const btScalar r = btScalar(0.01 * std::sqrt(2.0));
  const btTransform X_WHull(btQuaternion(btVector3(0, 1, 0), btScalar(SIMD_PI / 4)), btVector3(0, 0, 2 * r + 0.001f));
  btVector3 axis;
  NoContacts contacts;
  ASSERT_FALSE(btPolyhedralContactClipping::findSeparatingAxis(*box.getConvexPolyhedron(), *hull.getConvexPolyhedron(), X_WBox, X_WHull,
                                                               axis, contacts));
  EXPECT_FALSE(BoxApartFromHull(box, X_WBox, hull, X_WHull, 1e-5));
  // Lifted 2 cm clear, a face axis shows it.
  const btTransform X_WHullHigh(X_WHull.getRotation(), X_WHull.getOrigin() + btVector3(0, 0, 0.02f));
  EXPECT_TRUE(BoxApartFromHull(box, X_WBox, hull, X_WHullHigh, 1e-5));
}

// A scaled shape is left to Bullet, however far apart.
TEST(BoxHullPrefilter, LeavesScaledShapesToBullet) {
  btBoxShape box(btVector3(0.01f, 0.01f, 0.01f));
  box.initializePolyhedralFeatures();
  btConvexHullShape hull;
  for (int i = 0; i < 8; ++i) hull.addPoint(btVector3(i & 1 ? 0.01f : -0.01f, i & 2 ? 0.01f : -0.01f, i & 4 ? 0.01f : -0.01f), false);
  hull.recalcLocalAabb();
  hull.initializePolyhedralFeatures();
  const btTransform X_WBox = btTransform::getIdentity(), X_WHull(btQuaternion::getIdentity(), btVector3(0, 0, 0.5f));
  ASSERT_TRUE(BoxApartFromHull(box, X_WBox, hull, X_WHull, 1e-5));
  hull.setLocalScaling(btVector3(2, 2, 2));
  EXPECT_FALSE(BoxApartFromHull(box, X_WBox, hull, X_WHull, 1e-5));
}

}  // namespace
}  // namespace ihm::sim
