#pragma once
// The world of a scene's engine: Bullet (3-D) or Box2D (the planar mode).
#include <memory>

#include "core/scene.h"
#include "sim/world.h"

namespace ihm::sim {

std::unique_ptr<World> MakeWorld(Engine engine, const WorldSpec& spec);

}  // namespace ihm::sim
