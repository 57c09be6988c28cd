#pragma once
// Scenes changed for tests.
#include <Eigen/Core>

#include "core/scene.h"

namespace ihm::testing {

// `scene` with a 2 cm thick ledge of `side_m` square whose underside lies `height_m` over the
// object's setup position: room above the object, for a throw, is then that much.
inline Scene WithLedgeOver(Scene scene, double height_m, double side_m = 0.6) {
  FixtureSpec ledge;
  ledge.name = "ledge";
  ledge.type = "ledge";
  ledge.size_m = Eigen::Vector3d(side_m, side_m, 0.02);
  ledge.X_WF = Pose::FromTranslation(scene.X_WO_setup.translation() +
                                     Eigen::Vector3d(0, 0, height_m + 0.01));
  scene.fixtures.push_back(ledge);
  return scene;
}

}  // namespace ihm::testing
