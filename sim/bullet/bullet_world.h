#pragma once
// The Bullet 3.24 implementation of sim::World (single precision, Debian's default build). Bullet
// types stay inside bullet_world.cc.
#include <functional>
#include <memory>

#include "sim/world.h"

namespace ihm::sim {

std::unique_ptr<World> MakeBulletWorld(const WorldSpec& spec);

// Makes Bullet worlds like MakeBulletWorld, which share the object's collision shapes with the
// worlds it made before from the same hulls, mass properties and margin: a worker's trials of one
// object build its shapes once (the toy airplane's 1,184 hull pieces take 55 ms, a fifth of its
// trial). Copies share the shapes; worlds that share them must step one at a time.
std::function<std::unique_ptr<World>(const WorldSpec&)> BulletWorldMaker();

// sizeof(btScalar): the precision this adapter was built against (4 for float).
int BulletScalarBytes();

}  // namespace ihm::sim
