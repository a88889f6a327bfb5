// The Liapunov controller as a Bullet plug-in: attach it to your own btDiscreteDynamicsWorld,
// register sphere bodies as controlled objects and static spheres as obstacles (or hand it a
// Model compiled from a scenario and the bodies that stand for its objects), and every internal
// substep steers the bodies with the force m_i u_i of eq. (4)-(6) (or -dL/dx_i).
#pragma once

#include <btBulletDynamicsCommon.h>

#include <memory>
#include <string>
#include <vector>

#include "findpath/core/model.hpp"
#include "findpath/core/data.hpp"
#include "findpath/physics/build.hpp"

namespace findpath {

struct SteeringParams {
  double alpha = 6.0;  // default alpha_ij (targets and obstacles), >= 0
  double beta = 6.0;   // default beta_ij (other objects), >= 0
  ControllerKind controller = ControllerKind::Gradient;
  AvoidanceKind avoidance = AvoidanceKind::Point;
  std::vector<PairOverride> pairs;  // per-pair overrides, by the names given below
  double gyroscopic = 0.0;          // gyroscopic steering's gain (controller.hpp); 0: off
  // Every object's top speed |r_i| and largest |u_i| (limits.hpp), held by construction; 0: none
  // (an object's own, given to addObject, overrides them).
  double maxSpeed = 0.0;
  double maxAcceleration = 0.0;
};

class LiapunovSteering {
 public:
  // Takes the world's internal pre-tick callback (and its world user info) until destroyed.
  // Register the objects and obstacles with add*, then start().
  // build: leave it (it is the caller's build settings; std::logic_error says what to change if
  // they are not the plug-in's).
  LiapunovSteering(btDiscreteDynamicsWorld& world, SteeringParams params,
                   unsigned build = buildWord());
  // Steers `bodies` (bodies[i] stands for object i of the model, its radius and mass those of
  // the model) by the already compiled model from the next substep on: no start() needed, and
  // nothing is compiled again. pool: the threads of the controller (null: the stepping thread).
  // The model, the bodies and the pool must outlive the steering. Throws std::invalid_argument
  // if there are not as many bodies as objects.
  LiapunovSteering(btDiscreteDynamicsWorld& world, const Model& model,
                   std::vector<btRigidBody*> bodies, ThreadPool* pool = nullptr,
                   unsigned build = buildWord());
  ~LiapunovSteering();
  LiapunovSteering(const LiapunovSteering&) = delete;
  LiapunovSteering& operator=(const LiapunovSteering&) = delete;

  // A dynamic body whose shape is a btSphereShape (its radius is rap_i), steered to the target
  // sphere (center, radius) with convergence (rho, gamma, upsilon). Returns its index.
  // maxSpeed and maxAcceleration: this object's limits (0: the params').
  int addObject(btRigidBody& body, const std::string& name, const btVector3& targetCenter,
                double targetRadius, const btVector3& convergence,
                const std::string& targetName = "", double maxSpeed = 0.0,
                double maxAcceleration = 0.0);
  // A static collision object avoided by every object: a btSphereShape, or a
  // btBvhTriangleMeshShape, whose triangles the controller avoids through a cover of spheres no
  // larger than coverRadius (Bullet still judges contact with the triangles).
  int addObstacle(btCollisionObject& obstacle, const std::string& name, double coverRadius = 0.5);

  // Compiles the model from what was registered and the bodies' current states; from the next
  // substep on it steers. Throws ScenarioError (for instance, a start outside D(L)).
  void start(ThreadPool* pool = nullptr);

  // Once steering: the model (names, radii, parameters).
  const Model& model() const { return *model_; }
  // Positions and velocities of the registered bodies now, row i = object i.
  void readState(Points& position, Points& velocity) const;
  long long substeps() const { return substeps_; }
  // Substeps in which a control would have carried an object to its top speed within the
  // substep (a fixed substep too long for the state) and was shortened along itself so that it
  // did not (the certificate is not held there): 0 under findpath's own automatic substep.
  long long guardedSubsteps() const { return guardedSubsteps_; }
  // The control of the last substep steered, row i = object i (empty before the first, unless
  // evaluateNow() was called before it).
  const Points& control() const { return steered_; }
  // Evaluates the controller at the bodies' current states: data() then holds them (x, v), the
  // control there and what the controller found there; the next substep steers with that control
  // without evaluating it again. (Before any substep, control() is that control too: what the
  // first substep will steer with, for choosing its length before it is taken.)
  void evaluateNow();
  // The steering's run data: the state and control of the last evaluation, the neighbour lists.
  Data& data() { return *data_; }
  const Data& data() const { return *data_; }

 private:
  static void preTick(btDynamicsWorld* world, btScalar timeStep);
  void steer(double h);
  void guardSpeed(double h);

  void attach(ThreadPool* pool);

  btDiscreteDynamicsWorld& world_;
  SteeringParams params_;
  Scenario scenario_;  // what add* registered
  std::vector<btRigidBody*> bodies_;
  std::unique_ptr<Model> owned_;  // compiled by start() from scenario_
  const Model* model_ = nullptr;
  std::unique_ptr<Data> data_;  // the controller, its lists and the last evaluated state
  Points steered_;                 // the control of the last substep
  bool fresh_ = false;             // data_'s control is the one at the bodies' current states
  long long substeps_ = 0;
  long long guardedSubsteps_ = 0;
};

}  // namespace findpath
