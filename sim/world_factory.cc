#include "sim/world_factory.h"

#include "sim/box2d/box2d_world.h"
#include "sim/bullet/bullet_world.h"

namespace ihm::sim {

WorldMaker::WorldMaker() : bullet_(BulletWorldMaker()) {}

std::unique_ptr<World> WorldMaker::Make(Engine engine, const WorldSpec& spec) const {
  return engine == Engine::kBox2d ? MakeBox2dWorld(spec) : bullet_(spec);
}

}  // namespace ihm::sim
