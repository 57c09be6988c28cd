#include "sim/world_factory.h"

#include "sim/box2d/box2d_world.h"
#include "sim/bullet/bullet_world.h"

namespace ihm::sim {

std::unique_ptr<World> MakeWorld(Engine engine, const WorldSpec& spec) {
  return engine == Engine::kBox2d ? MakeBox2dWorld(spec) : MakeBulletWorld(spec);
}

}  // namespace ihm::sim
