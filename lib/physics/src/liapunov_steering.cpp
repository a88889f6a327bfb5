#include "findpath/physics/liapunov_steering.hpp"

#include <stdexcept>

namespace findpath {

namespace {

double sphereRadius(const btCollisionObject& o, const std::string& name) {
  const btCollisionShape* shape = o.getCollisionShape();
  if (shape == nullptr || shape->getShapeType() != SPHERE_SHAPE_PROXYTYPE) {
    throw std::invalid_argument(
        "LiapunovSteering: " + name +
        " must have a btSphereShape (or, for an obstacle, a btBvhTriangleMeshShape)");
  }
  return static_cast<const btSphereShape*>(shape)->getRadius();
}

Eigen::Vector3d toEigen(const btVector3& v) {
  return {v.x(), v.y(), v.z()};
}

}  // namespace

void requireSameBuild(unsigned programBuild) {
  requireSameBuild(programBuild, buildWord(), "findpath's plug-in");
}

LiapunovSteering::LiapunovSteering(btDiscreteDynamicsWorld& world, SteeringParams params,
                                   unsigned build)
    : world_(world), params_(std::move(params)) {
  requireSameBuild(build);
  scenario_.name = "bullet";
  scenario_.alpha = params_.alpha;
  scenario_.beta = params_.beta;
  scenario_.controller = params_.controller;
  scenario_.avoidance = params_.avoidance;
  scenario_.pairs = params_.pairs;
  scenario_.gyroscopic = params_.gyroscopic;
  scenario_.maxSpeed = params_.maxSpeed;
  scenario_.maxAcceleration = params_.maxAcceleration;
  // Duration and step belong to whoever steps the world; the model only needs them positive.
  scenario_.duration = 1.0;
  scenario_.step = 1.0;
}

LiapunovSteering::LiapunovSteering(btDiscreteDynamicsWorld& world, const Model& model,
                                   std::vector<btRigidBody*> bodies, ThreadPool* pool,
                                   unsigned build)
    : world_(world), bodies_(std::move(bodies)), model_(&model) {
  requireSameBuild(build);
  if (static_cast<int>(bodies_.size()) != model.objectCount()) {
    throw std::invalid_argument("LiapunovSteering: " + std::to_string(bodies_.size()) +
                                " bodies for a model of " + std::to_string(model.objectCount()) +
                                " objects");
  }
  attach(pool);
}

LiapunovSteering::~LiapunovSteering() {
  if (data_) world_.setInternalTickCallback(nullptr, nullptr, true);
}

int LiapunovSteering::addObject(btRigidBody& body, const std::string& name,
                                const btVector3& targetCenter, double targetRadius,
                                const btVector3& convergence, const std::string& targetName,
                                double maxSpeed, double maxAcceleration) {
  if (data_) throw std::logic_error("LiapunovSteering: addObject after start()");
  ObjectSpec o;
  o.name = name;
  o.radius = sphereRadius(body, name);
  o.mass = body.getInvMass() > 0 ? 1.0 / body.getInvMass() : 0.0;
  if (o.mass <= 0.0) throw std::invalid_argument("LiapunovSteering: " + name + " must be dynamic");
  o.target.name = targetName.empty() ? "T" + std::to_string(bodies_.size() + 1) : targetName;
  o.target.center = toEigen(targetCenter);
  o.target.radius = targetRadius;
  o.convergence = toEigen(convergence);
  o.maxSpeed = maxSpeed;
  o.maxAcceleration = maxAcceleration;
  scenario_.objects.push_back(o);
  bodies_.push_back(&body);
  return static_cast<int>(bodies_.size()) - 1;
}

namespace {

// Collects a concave shape's triangles in world coordinates.
struct TriangleCollector : btTriangleCallback {
  btTransform transform;
  std::vector<Eigen::Vector3d> corners;
  void processTriangle(btVector3* t, int, int) override {
    for (int c = 0; c < 3; ++c) corners.push_back(toEigen(transform * t[c]));
  }
};

}  // namespace

int LiapunovSteering::addObstacle(btCollisionObject& obstacle, const std::string& name,
                                  double coverRadius) {
  if (data_) throw std::logic_error("LiapunovSteering: addObstacle after start()");
  const btCollisionShape* shape = obstacle.getCollisionShape();
  if (shape != nullptr && shape->getShapeType() == TRIANGLE_MESH_SHAPE_PROXYTYPE) {
    TriangleCollector collect;
    collect.transform = obstacle.getWorldTransform();
    const btVector3 huge(1e30, 1e30, 1e30);
    static_cast<const btConcaveShape*>(shape)->processAllTriangles(&collect, -huge, huge);
    ObstacleSpec ob;
    ob.name = name;
    ob.coverRadius = coverRadius;
    const int tris = static_cast<int>(collect.corners.size() / 3);
    ob.mesh.vertices.resize(3 * tris, 3);
    ob.mesh.triangles.resize(tris, 3);
    for (int k = 0; k < 3 * tris; ++k) ob.mesh.vertices.row(k) = collect.corners[k].transpose();
    for (int t = 0; t < tris; ++t) ob.mesh.triangles.row(t) << 3 * t, 3 * t + 1, 3 * t + 2;
    scenario_.obstacles.push_back(std::move(ob));
  } else {
    scenario_.obstacles.push_back(ObstacleSpec::sphere(
        name, toEigen(obstacle.getWorldTransform().getOrigin()), sphereRadius(obstacle, name)));
  }
  return static_cast<int>(scenario_.obstacles.size()) - 1;
}

void LiapunovSteering::readState(Points& x, Points& v) const {
  const int n = static_cast<int>(bodies_.size());
  x.resize(n, 3);
  v.resize(n, 3);
  for (int i = 0; i < n; ++i) {
    const btVector3& p = bodies_[i]->getWorldTransform().getOrigin();
    const btVector3& r = bodies_[i]->getLinearVelocity();
    for (int a = 0; a < 3; ++a) {
      x(i, a) = p[a];
      v(i, a) = r[a];
    }
  }
}

void LiapunovSteering::start(ThreadPool* pool) {
  if (data_) throw std::logic_error("LiapunovSteering: start() twice");
  Points x, v;
  readState(x, v);
  for (size_t i = 0; i < bodies_.size(); ++i) {
    scenario_.objects[i].position = x.row(i).transpose();
    scenario_.objects[i].velocity = v.row(i).transpose();
  }
  owned_ = std::make_unique<Model>(scenario_);
  model_ = owned_.get();
  attach(pool);
}

void LiapunovSteering::attach(ThreadPool* pool) {
  data_ = std::make_unique<Data>(*model_, pool);
  world_.setInternalTickCallback(&LiapunovSteering::preTick, this, true);
}

void LiapunovSteering::preTick(btDynamicsWorld* world, btScalar timeStep) {
  static_cast<LiapunovSteering*>(world->getWorldUserInfo())->steer(timeStep);
}

void LiapunovSteering::evaluateNow() {
  if (fresh_) return;
  Data& d = *data_;
  readState(d.x, d.v);
  d.now = d.evaluate(d.x, d.v, d.u);
  fresh_ = true;
  if (substeps_ == 0) steered_ = d.u;
}

// Runs before the substep integrates: its force is exactly m_i u_i of the substep's start state
// (evaluated here, unless evaluateNow() already did at this state). Bullet clears forces only
// after the last substep of stepSimulation, so the force is replaced, not added to.
void LiapunovSteering::steer(double h) {
  Data& d = *data_;
  if (!fresh_) {
    readState(d.x, d.v);
    d.now = d.evaluate(d.x, d.v, d.u);
  }
  if (model_->speedLimited()) guardSpeed(h);
  for (size_t i = 0; i < bodies_.size(); ++i) {
    btRigidBody& b = *bodies_[i];
    b.clearForces();
    b.applyCentralForce(btVector3(d.u(i, 0), d.u(i, 1), d.u(i, 2)) / b.getInvMass());
  }
  // The substep moves the bodies: what was evaluated belongs to the state before it.
  steered_ = d.u;
  fresh_ = false;
  ++substeps_;
}

// The velocity after the substep is v + u h exactly (semi-implicit Euler): where that would reach
// a top speed (a substep too long for the state, which findpath's own driver never takes), u is
// shortened along itself until it does not, and the substep counted.
void LiapunovSteering::guardSpeed(double h) {
  Data& d = *data_;
  const Eigen::VectorXd& top = model_->maxSpeed();
  bool guarded = false;
  for (int i = 0; i < d.u.rows(); ++i) {
    if (!std::isfinite(top(i))) continue;
    const Eigen::Vector3d v = d.v.row(i).transpose(), step = h * d.u.row(i).transpose();
    const double limit = top(i) * (1.0 - 1e-9);
    if ((v + step).squaredNorm() < limit * limit) continue;
    // The largest s in [0, 1] with |v + s step| <= limit.
    const double a = step.squaredNorm(), b = v.dot(step), c = v.squaredNorm() - limit * limit;
    const double s = a > 0.0 && c <= 0.0 ? (-b + std::sqrt(b * b - a * c)) / a : 0.0;
    d.u.row(i) *= std::clamp(s, 0.0, 1.0);
    guarded = true;
  }
  guardedSubsteps_ += guarded;
}

}  // namespace findpath
