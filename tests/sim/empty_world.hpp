#pragma once
// A Bullet dynamics world with nothing in it, built as sim::World builds its own (the solver
// does not matter to the tests that use it): for the sim modules that add bodies to a world.

#include <btBulletDynamicsCommon.h>

namespace crawlbench::sim::testing {

struct EmptyWorld {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
};

}  // namespace crawlbench::sim::testing
