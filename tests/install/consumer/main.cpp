// Two spheres swap places past a pillar in a Bullet world of their own, steered by findpath's
// plug-in: the gradient controller with solid avoidance. Prints where each ended and exits 0 if
// both are inside their targets.
#include <btBulletDynamicsCommon.h>

#include <cstdio>
#include <memory>
#include <vector>

#include "findpath/physics/liapunov_steering.hpp"
#include "world.hpp"

int main() {
  OwnWorld own;
  btDiscreteDynamicsWorld& world = own.world;

  // Bodies get their start in the construction info, as Bullet intends.
  btSphereShape ball(1.0);
  std::vector<std::unique_ptr<btRigidBody>> bodies;
  for (const btVector3& start : {btVector3(-20, 3, 0), btVector3(20, -3, 0)}) {
    btRigidBody::btRigidBodyConstructionInfo info(1.0, nullptr, &ball);
    info.m_startWorldTransform.setOrigin(start);
    bodies.push_back(std::make_unique<btRigidBody>(info));
    bodies.back()->setActivationState(DISABLE_DEACTIVATION);
    world.addRigidBody(bodies.back().get());
  }
  btSphereShape pillarShape(2.0);
  btCollisionObject pillar;
  pillar.setCollisionShape(&pillarShape);
  pillar.setWorldTransform(btTransform(btQuaternion::getIdentity(), btVector3(0, 0, 0)));
  world.addCollisionObject(&pillar);

  findpath::LiapunovSteering steering(
      world, {/*alpha*/ 4.0, /*beta*/ 4.0, findpath::ControllerKind::Gradient,
              findpath::AvoidanceKind::Solid, /*pairs*/ {}});
  // Each body to a target sphere (centre, radius), with its convergence (rho, gamma, upsilon).
  steering.addObject(*bodies[0], "A1", btVector3(20, 3, 0), 1.5, btVector3(1, 1, 1));
  steering.addObject(*bodies[1], "A2", btVector3(-20, -3, 0), 1.5, btVector3(1, 1, 1));
  steering.addObstacle(pillar, "pillar");
  steering.start();  // throws findpath::ScenarioError if a start is outside D(L)
  // 40 s at 60 frames a second, every internal substep of 1/240 s steered.
  for (int frame = 0; frame < 40 * 60; ++frame) world.stepSimulation(1.0 / 60, 8, 1.0 / 240);

  findpath::Points x, v;
  steering.readState(x, v);
  bool home = true;
  for (int i = 0; i < 2; ++i) {
    const double d = (x.row(i) - steering.model().targetCenter().row(i)).norm();
    std::printf("%s ends %.3g from its target (%lld substeps steered)\n",
                steering.model().objectName(i).c_str(), d, steering.substeps());
    home = home && d <= steering.model().targetRadius()(i);
  }
  for (auto& b : bodies) world.removeRigidBody(b.get());
  world.removeCollisionObject(&pillar);
  return home ? 0 : 1;
}
