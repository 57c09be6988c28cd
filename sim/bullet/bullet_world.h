#pragma once
// The Bullet 3.24 implementation of sim::World (single precision, Debian's default build). Bullet
// types stay inside bullet_world.cc.
#include <memory>

#include "sim/world.h"

namespace ihm::sim {

std::unique_ptr<World> MakeBulletWorld(const WorldSpec& spec);

// sizeof(btScalar): the precision this adapter was built against (4 for float).
int BulletScalarBytes();

}  // namespace ihm::sim
