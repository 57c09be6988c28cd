#pragma once
// The world of a scene's engine: Bullet (3-D) or Box2D (the planar mode).
#include <functional>
#include <memory>

#include "core/scene.h"
#include "sim/world.h"

namespace ihm::sim {

// Makes the worlds of one worker's trials. Its Bullet worlds share the object's collision shapes
// with those it made before from the same hulls (BulletWorldMaker), so keep one for as long as
// the worker runs trials; its worlds must step one at a time.
class WorldMaker {
 public:
  WorldMaker();
  std::unique_ptr<World> Make(Engine engine, const WorldSpec& spec) const;

 private:
  std::function<std::unique_ptr<World>(const WorldSpec&)> bullet_;
};

}  // namespace ihm::sim
