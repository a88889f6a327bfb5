// A Bullet world of the program's own, empty and without gravity, as any Bullet program makes
// one: findpath's plug-in is handed this world, not the other way round.
#pragma once

#include <btBulletDynamicsCommon.h>

struct OwnWorld {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  OwnWorld() { world.setGravity(btVector3(0, 0, 0)); }
};
