#include "findpath/physics/bullet_engine.hpp"

#include <btBulletDynamicsCommon.h>

#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>

#include "findpath/core/format.hpp"
#include "findpath/core/rk4.hpp"
#include "findpath/physics/liapunov_steering.hpp"

namespace findpath {

namespace {

// What a collision object stands for: its user index is its id (objects 0..n-1, then fixed
// antitargets n + k), its second user index its kind.
enum Kind { kObject = 1, kTarget = 2, kObstacle = 3 };

// Broadphase filter: an object's own target is where it is going, not an obstacle, and two
// static spheres never matter.
// Broadphase filter: only pairs a contact is about. Two static things never matter; an object's
// own target is where it is going, not an obstacle; another's target only where targets are
// avoided (Model::fixedOfInterest).
struct JudgeFilter : btOverlapFilterCallback {
  const Model* model = nullptr;
  bool needBroadphaseCollision(btBroadphaseProxy* p0, btBroadphaseProxy* p1) const override {
    const auto* a = static_cast<const btCollisionObject*>(p0->m_clientObject);
    const auto* b = static_cast<const btCollisionObject*>(p1->m_clientObject);
    const bool aObject = a->getUserIndex2() == kObject, bObject = b->getUserIndex2() == kObject;
    if (!aObject && !bObject) return false;
    if (aObject && bObject) return true;
    const btCollisionObject* object = aObject ? a : b;
    const btCollisionObject* fixed = aObject ? b : a;
    const int n = model->objectCount();
    return model->fixedOfInterest(object->getUserIndex(), fixed->getUserIndex() - n);
  }
};

struct ClosestDistance : btCollisionWorld::ContactResultCallback {
  double distance = std::numeric_limits<double>::infinity();
  btScalar addSingleResult(btManifoldPoint& cp, const btCollisionObjectWrapper*, int, int,
                           const btCollisionObjectWrapper*, int, int) override {
    distance = std::min(distance, static_cast<double>(cp.getDistance()));
    return 0;
  }
};

// The Bullet world of one scenario; owns every Bullet object it creates.
class World {
 public:
  World(const Model& m, bool response) : model_(m) {
    world_.setGravity(btVector3(0, 0, 0));
    world_.setForceUpdateAllAabbs(false);  // only the objects' AABBs move
    broadphase_.m_prediction = 4;
    filter_.model = &m;
    world_.getPairCache()->setOverlapFilterCallback(&filter_);
    const int n = m.objectCount();
    for (int i = 0; i < n; ++i) {
      btSphereShape* shape = sphere(m.objectRadius()(i));
      const auto& p = m.initialState().position;
      const auto& v = m.initialState().velocity;
      btRigidBody::btRigidBodyConstructionInfo info(m.mass()(i), nullptr, shape);
      shape->calculateLocalInertia(m.mass()(i), info.m_localInertia);
      // The start transform, not a later setWorldTransform: Bullet also keeps an interpolation
      // transform from construction, and the first AABB would span from the origin to the body
      // (590 000 broadphase pairs for 1000 spheres, cleaned up over many frames).
      info.m_startWorldTransform.setOrigin(btVector3(p(i, 0), p(i, 1), p(i, 2)));
      auto body = std::make_unique<btRigidBody>(info);
      body->setLinearVelocity(btVector3(v(i, 0), v(i, 1), v(i, 2)));
      body->setInterpolationLinearVelocity(body->getLinearVelocity());
      body->setDamping(0, 0);
      body->setActivationState(DISABLE_DEACTIVATION);
      if (!response)
        body->setCollisionFlags(body->getCollisionFlags() |
                                btCollisionObject::CF_NO_CONTACT_RESPONSE);
      body->setUserIndex(i);
      body->setUserIndex2(kObject);
      world_.addRigidBody(body.get());
      bodies_.push_back(std::move(body));
    }
    // Targets and sphere obstacles are spheres; a mesh obstacle is its own triangles, one object
    // standing for all the spheres of its cover: the judge sees the true geometry.
    for (int k = 0; k < m.fixedCount(); ++k) {
      const int q = m.fixedOwner(k);
      if (q >= 0 && m.obstacles()[q].isMesh() && k != m.obstacleFirst(q)) {
        fixed_.push_back(fixed_.back());
        continue;
      }
      auto o = std::make_unique<btCollisionObject>();
      if (q >= 0 && m.obstacles()[q].isMesh()) {
        const MeshData& mesh = m.obstacles()[q].mesh;
        auto tris = std::make_unique<btTriangleMesh>();
        for (int t = 0; t < mesh.triangles.rows(); ++t) {
          btVector3 v[3];
          for (int c = 0; c < 3; ++c) {
            const auto p = mesh.vertices.row(mesh.triangles(t, c));
            v[c] = btVector3(p(0), p(1), p(2));
          }
          tris->addTriangle(v[0], v[1], v[2], false);
        }
        meshShapes_.push_back(std::make_unique<btBvhTriangleMeshShape>(tris.get(), true));
        // No margin: the distance Bullet reports is to the triangles themselves.
        meshShapes_.back()->setMargin(0);
        triangles_.push_back(std::move(tris));
        o->setCollisionShape(meshShapes_.back().get());
        o->setWorldTransform(btTransform::getIdentity());
      } else {
        o->setCollisionShape(sphere(m.fixedRadius()(k)));
        const auto c = m.fixedCenter().row(k);
        o->setWorldTransform(btTransform(btQuaternion::getIdentity(), btVector3(c(0), c(1), c(2))));
      }
      int flags = o->getCollisionFlags() | btCollisionObject::CF_STATIC_OBJECT;
      if (!response) flags |= btCollisionObject::CF_NO_CONTACT_RESPONSE;
      o->setCollisionFlags(flags);
      // Asleep, as Bullet puts its own static bodies: its AABB is not updated every substep,
      // and so it stays in the broadphase's tree of fixed proxies (an update would move it
      // back to the tree of moving ones). Pairs with the objects, which never sleep, are still
      // detected.
      o->setActivationState(ISLAND_SLEEPING);
      o->setUserIndex(n + k);
      o->setUserIndex2(k < n ? kTarget : kObstacle);
      world_.addCollisionObject(o.get(), btBroadphaseProxy::StaticFilter,
                                btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter);
      fixed_.push_back(o.get());
      statics_.push_back(std::move(o));
    }
    // Closest-distance queries look this far: beyond the whole scene.
    Eigen::Vector3d lo = m.fixedCenter().colwise().minCoeff(),
                    hi = m.fixedCenter().colwise().maxCoeff();
    lo = lo.cwiseMin(m.initialState().position.colwise().minCoeff().transpose());
    hi = hi.cwiseMax(m.initialState().position.colwise().maxCoeff().transpose());
    reach_ = 10.0 * ((hi - lo).norm() + m.fixedRadius().maxCoeff() + 1.0);
  }

  ~World() {
    for (auto& b : bodies_) world_.removeRigidBody(b.get());
    for (auto& o : statics_) world_.removeCollisionObject(o.get());
  }

  btDiscreteDynamicsWorld& world() { return world_; }
  btRigidBody& body(int i) { return *bodies_[i]; }
  std::vector<btRigidBody*> bodies() {
    std::vector<btRigidBody*> out;
    for (auto& b : bodies_) out.push_back(b.get());
    return out;
  }
  // The Bullet object of fixed antitarget k (for a mesh's cover spheres: the mesh).
  btCollisionObject& fixed(int k) { return *fixed_[k]; }

  std::string name(const btCollisionObject* o) const {
    const int id = o->getUserIndex();
    return id < model_.objectCount() ? model_.objectName(id)
                                     : model_.fixedName(id - model_.objectCount());
  }

  // Bullet's closest distance between two collision objects (negative: penetration), looked
  // for within `reach` (0: beyond the whole scene); infinite if farther.
  double closest(const btCollisionObject& a, const btCollisionObject& b, double reach = 0.0) {
    ClosestDistance cb;
    cb.m_closestDistanceThreshold = reach > 0.0 ? reach : reach_;
    world_.contactPairTest(const_cast<btCollisionObject*>(&a), const_cast<btCollisionObject*>(&b),
                           cb);
    return cb.distance;
  }
  btCollisionDispatcher& dispatcher() { return dispatcher_; }

 private:
  btSphereShape* sphere(double r) {
    shapes_.push_back(std::make_unique<btSphereShape>(r));
    return shapes_.back().get();
  }

  const Model& model_;
  btDefaultCollisionConfiguration config_;
  btCollisionDispatcher dispatcher_{&config_};
  btDbvtBroadphase broadphase_;
  btSequentialImpulseConstraintSolver solver_;
  btDiscreteDynamicsWorld world_{&dispatcher_, &broadphase_, &solver_, &config_};
  JudgeFilter filter_;
  std::vector<std::unique_ptr<btSphereShape>> shapes_;
  std::vector<std::unique_ptr<btRigidBody>> bodies_;
  std::vector<std::unique_ptr<btCollisionObject>> statics_;
  std::vector<btCollisionObject*> fixed_;
  std::vector<std::unique_ptr<btTriangleMesh>> triangles_;
  std::vector<std::unique_ptr<btBvhTriangleMeshShape>> meshShapes_;
  double reach_ = 1e6;
};

// Bullet's own closest distances between the pairs that matter. Few pairs: every one at every
// sample. Many: those a second broadphase reports, of proxies grown by half the reach, so that
// every pair whose surfaces come within the reach is asked, and no query of all pairs is made.
class ClearanceQuery {
 public:
  ClearanceQuery(World& w, const Model& m) : w_(w), m_(m), reach_(m.clearanceReach()) {
    filter_.model = &m;
    broadphase_.getOverlappingPairCache()->setOverlapFilterCallback(&filter_);
    const int n = m.objectCount();
    for (int k = 0; k < m.fixedCount(); ++k) {
      // A mesh is one judge object however many spheres cover it: asked once.
      const int q = m.fixedOwner(k);
      if (q >= 0 && m.obstacles()[q].isMesh() && k != m.obstacleFirst(q)) continue;
      judged_.push_back(n + k);
    }
    if (reach_ == 0.0) return;
    const btVector3 grow(0.5 * reach_, 0.5 * reach_, 0.5 * reach_);
    for (int id : judged_) {
      btCollisionObject& o = w.fixed(id - n);
      btVector3 lo, hi;
      o.getCollisionShape()->getAabb(o.getWorldTransform(), lo, hi);
      fixedProxies_.push_back(broadphase_.createProxy(
          lo - grow, hi + grow, o.getCollisionShape()->getShapeType(), &o,
          btBroadphaseProxy::StaticFilter,
          btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter, &w.dispatcher()));
    }
    for (int i = 0; i < n; ++i) {
      btRigidBody& b = w.body(i);
      btVector3 lo, hi;
      b.getCollisionShape()->getAabb(b.getWorldTransform(), lo, hi);
      objects_.push_back(broadphase_.createProxy(
          lo - grow, hi + grow, b.getCollisionShape()->getShapeType(), &b,
          btBroadphaseProxy::DefaultFilter, btBroadphaseProxy::AllFilter, &w.dispatcher()));
    }
  }

  ~ClearanceQuery() {
    btOverlappingPairCache* cache = broadphase_.getOverlappingPairCache();
    cache->setOverlapFilterCallback(nullptr);
    // The broadphase frees its trees, not the proxies it handed out.
    for (auto* list : {&objects_, &fixedProxies_}) {
      for (btBroadphaseProxy* p : *list) broadphase_.destroyProxy(p, &w_.dispatcher());
    }
  }

  void measure(double t, Clearance& best) {
    const int n = m_.objectCount();
    auto consider = [&](const btCollisionObject& a, const btCollisionObject& b) {
      const double d = w_.closest(a, b, reach_);
      if (d < best.value) best = {d, w_.name(&a), w_.name(&b), t};
    };
    if (reach_ == 0.0) {
      for (int i = 0; i < n; ++i) {
        for (int j = i + 1; j < n; ++j) consider(w_.body(i), w_.body(j));
        for (int id : judged_) {
          if (m_.fixedOfInterest(i, id - n)) consider(w_.body(i), w_.fixed(id - n));
        }
      }
      return;
    }
    const btVector3 grow(0.5 * reach_, 0.5 * reach_, 0.5 * reach_);
    for (int i = 0; i < n; ++i) {
      btRigidBody& b = w_.body(i);
      btVector3 lo, hi;
      b.getCollisionShape()->getAabb(b.getWorldTransform(), lo, hi);
      broadphase_.setAabb(objects_[i], lo - grow, hi + grow, &w_.dispatcher());
    }
    broadphase_.calculateOverlappingPairs(&w_.dispatcher());
    btBroadphasePairArray& pairs = broadphase_.getOverlappingPairCache()->getOverlappingPairArray();
    for (int k = 0; k < pairs.size(); ++k) {
      const auto* a = static_cast<const btCollisionObject*>(pairs[k].m_pProxy0->m_clientObject);
      const auto* b = static_cast<const btCollisionObject*>(pairs[k].m_pProxy1->m_clientObject);
      if (a->getUserIndex() > b->getUserIndex()) std::swap(a, b);
      consider(*a, *b);
    }
  }

 private:
  World& w_;
  const Model& m_;
  double reach_;
  btDbvtBroadphase broadphase_;
  JudgeFilter filter_;
  std::vector<btBroadphaseProxy*> objects_, fixedProxies_;
  std::vector<int> judged_;  // ids of the fixed judge objects
};

// Reads the narrowphase after every substep: negative distances are contact; consecutive
// substeps of one pair make one event.
class ContactMonitor {
 public:
  explicit ContactMonitor(World& w) : w_(w) {}

  void afterSubstep(double t) {
    btCollisionDispatcher* d = static_cast<btCollisionDispatcher*>(w_.world().getDispatcher());
    std::map<std::pair<int, int>, int> touching;
    for (int k = 0; k < d->getNumManifolds(); ++k) {
      const btPersistentManifold* m = d->getManifoldByIndexInternal(k);
      double depth = 0.0;
      btVector3 where(0, 0, 0);
      for (int c = 0; c < m->getNumContacts(); ++c) {
        const btManifoldPoint& p = m->getContactPoint(c);
        if (p.getDistance() < -depth) depth = -p.getDistance(), where = p.getPositionWorldOnA();
      }
      if (depth <= 0.0) continue;
      const btCollisionObject* a = m->getBody0();
      const btCollisionObject* b = m->getBody1();
      if (a->getUserIndex() > b->getUserIndex()) std::swap(a, b);
      const std::pair key{a->getUserIndex(), b->getUserIndex()};
      auto it = open_.find(key);
      if (it == open_.end()) {
        it = open_.emplace(key, static_cast<int>(events_.size())).first;
        events_.push_back({w_.name(a), w_.name(b), t, t, 0.0, Eigen::Vector3d::Zero()});
      }
      ContactEvent& e = events_[it->second];
      e.tEnd = t;
      if (depth > e.maxDepth) e.maxDepth = depth, e.where = {where.x(), where.y(), where.z()};
      touching.emplace(key, 0);
    }
    std::erase_if(open_, [&](const auto& kv) { return !touching.contains(kv.first); });
  }

  std::vector<ContactEvent> events() const { return events_; }

 private:
  World& w_;
  std::map<std::pair<int, int>, int> open_;  // pair -> index of its event, while touching
  std::vector<ContactEvent> events_;
};

StepBound chooseStep(const Model& model, const BulletOptions& opt) {
  StepBound bound;
  bound.limit = opt.maxMoveFraction * model.objectRadius().minCoeff();
  if (opt.physicsStep > 0.0) {
    const std::string problem = physicsStepProblem(model, opt.physicsStep);
    if (!problem.empty()) throw std::invalid_argument(problem);
    bound.substepsPerSample = static_cast<int>(std::lround(model.step() / opt.physicsStep));
    bound.physicsStep = model.step() / bound.substepsPerSample;
    bound.automatic = false;
  } else {
    bound.substepsPerSample = 0;  // counted as the run goes
    bound.physicsStep = model.step();
  }
  return bound;
}

// A substep the speed limit may not shorten further: where it would, the state the substep
// reaches is out of D(L) and the run says so.
constexpr double kLeastSubstep = 1e-6;
// Under limits the control may change by this share of an object's largest acceleration over a
// substep (measured, for the next one).
constexpr double kControlChange = 0.1;
// ... but that rule shortens a substep to no less than the lesser of this share of the scenario's
// step and the time in which the fastest object covers 1/kFloorMoves of the least braking clearance:
// in a crowd the one object whose admissible control turns fastest set everyone's substep, which
// fell to 0.002 s in the 637-vehicle limited swap (a quarter of an hour for its run), where the
// least clearance stays above 0.12. Over a substep the held control's error moves a stopping
// distance by about 2 |v| tau (|du| <= 2 a, b = 0.9 a): at tau = h / (8 |v|) that is a quarter of
// the least clearance h. Bullet's run of that swap is then collision-free, the limits held and L
// never rose (docs/vehicle-limits.md); a dense crowd, whose clearances are small, keeps the rule.
constexpr double kControlChangeFloor = 1.0 / 16.0;
constexpr double kFloorMoves = 8.0;

// The longest substep in which no body moves more than `limit` at its speed and control now.
// Bullet's integrator is semi-implicit Euler (v += u h, then x += v h), so a body moves
// |v h + u h^2| <= |v| h + |u| h^2: that bound, for the fastest and the most pushed, is kept.
// The control is the one of the substep before (the next is computed inside Bullet's step),
// so a margin of kAim is left for it to change.
double allowedStep(const Points& v, const Points& u, double limit) {
  constexpr double kAim = 0.9;
  const double reach = kAim * limit;
  const double speed = v.rows() ? v.rowwise().norm().maxCoeff() : 0.0;
  const double push = u.rows() ? u.rowwise().norm().maxCoeff() : 0.0;
  if (!(push > 0.0)) return speed > 0.0 ? reach / speed : std::numeric_limits<double>::infinity();
  return (std::sqrt(speed * speed + 4.0 * push * reach) - speed) / (2.0 * push);
}

// The longest substep after which every object with a top speed is still below it: Bullet's
// semi-implicit Euler gives v + u h exactly for the control u of the substep's start, so h is the
// root of |v + u h| = V (1 - kSpeedRoom) (0 where that cannot hold from here).
double speedStep(const Points& v, const Points& u, const Eigen::VectorXd& top) {
  constexpr double kSpeedRoom = 1e-9;
  double h = std::numeric_limits<double>::infinity();
  for (int i = 0; i < v.rows(); ++i) {
    if (!std::isfinite(top(i))) continue;
    const double limit = top(i) * (1.0 - kSpeedRoom);
    const double vu = v.row(i).dot(u.row(i)), uu = u.row(i).squaredNorm();
    const double room = limit * limit - v.row(i).squaredNorm();
    if (!(uu > 0.0)) continue;
    if (room >= 0.0) {
      h = std::min(h, (-vu + std::sqrt(vu * vu + uu * room)) / uu);
    } else {
      // In the last sliver below the limit: only a braking control, and no further than the
      // speed's minimum along it.
      h = std::min(h, vu < 0.0 ? -vu / uu : 0.0);
    }
  }
  return h;
}

}  // namespace

std::string physicsStepProblem(const Model& model, double physicsStep) {
  long suggestion = 1;
  // A substep of a billionth of the step is taken as no substep at all: it would never end.
  if (std::isfinite(physicsStep) && physicsStep > 1e-9 * model.step()) {
    const double ratio = model.step() / physicsStep;
    const long substeps = std::lround(ratio);
    if (substeps >= 1 && std::abs(ratio - substeps) <= 1e-9 * ratio) return {};
    suggestion = std::max(1L, std::lround(std::ceil(ratio)));
  }
  return "expected a divisor of the scenario step " + formatNumber(model.step(), 6) +
         " s (such as " + formatNumber(model.step() / suggestion, 6) + "), got " +
         formatNumber(physicsStep, 6);
}

struct BulletSession::Impl {
  Impl(const Model& m, const BulletOptions& opt)
      : model(m),
        bound(chooseStep(m, opt)),
        world(m, opt.contactResponse),
        steering(world.world(), m, world.bodies(), opt.pool),
        monitor(world) {
    if (opt.clearanceQueries) query = std::make_unique<ClearanceQuery>(world, m);
    best.value = std::numeric_limits<double>::infinity();
    world.world().performDiscreteCollisionDetection();
    monitor.afterSubstep(0.0);
    // The start, evaluated once: the first substep steers with that control and chooses its
    // length from it.
    steering.evaluateNow();
    steering.data().settle();
    if (query) query->measure(0.0, best);
  }
  const Model& model;
  StepBound bound;
  double smallest = std::numeric_limits<double>::infinity();  // the shortest substep taken
  double lastSubstep = 0.0;
  // Limits: the controls of the last substep's start, and the substep that keeps their change
  // within kControlChange of each object's largest acceleration (infinite: not known yet).
  Points lastControl;
  double controlStep = std::numeric_limits<double>::infinity();
  World world;
  LiapunovSteering steering;
  ContactMonitor monitor;
  std::unique_ptr<ClearanceQuery> query;  // after the world: goes before it
  Clearance best;
  double time = 0.0;
  // Whether the state at `time` has been shown to the contact monitor yet (see substep).
  bool monitored = true;
  std::string failure;  // why the run stopped early
  Points x, v, before;

  // Shows the state now to the monitor, if it has not seen it.
  void monitorNow() {
    if (monitored) return;
    world.world().performDiscreteCollisionDetection();
    monitor.afterSubstep(time);
    monitored = true;
  }
};

BulletSession::BulletSession(const Model& model, const BulletOptions& options, unsigned build)
    : impl_((requireSameBuild(build), std::make_unique<Impl>(model, options))) {}
BulletSession::~BulletSession() = default;

const Model& BulletSession::model() const {
  return impl_->model;
}
double BulletSession::time() const {
  return impl_->time;
}
const StepBound& BulletSession::bound() const {
  return impl_->bound;
}
std::vector<ContactEvent> BulletSession::contacts() const {
  impl_->monitorNow();
  return impl_->monitor.events();
}
long long BulletSession::substeps() const {
  return impl_->steering.substeps();
}
const Data& BulletSession::data() const {
  return impl_->steering.data();
}
double BulletSession::currentStep() const {
  return impl_->lastSubstep;
}

// Bullet detects collisions at the start of its step, before it integrates: the narrowphase
// left behind by a substep is the one of the state the substep started from. So every state is
// shown to the monitor once, by the detection of the substep that leaves it (or, for the last
// state, by monitorNow), not by a second detection after every substep.
void BulletSession::substep(double h, double tEnd) {
  Impl& s = *impl_;
  s.steering.readState(s.before, s.v);
  const double tStart = s.time;
  s.world.world().stepSimulation(h, 1, h);
  if (!s.monitored) s.monitor.afterSubstep(tStart);
  s.steering.readState(s.x, s.v);
  s.bound.maxMove = std::max(s.bound.maxMove, (s.x - s.before).rowwise().norm().maxCoeff());
  s.bound.held = s.bound.maxMove <= s.bound.limit;
  s.time = tEnd;
  s.lastSubstep = h;
  s.monitored = false;
}

StepFailure BulletSession::advanceTo(double t) {
  Impl& s = *impl_;
  const double t0 = s.time;
  if (t <= t0) return {};
  if (!s.bound.automatic) {
    const int k = std::max(1, static_cast<int>(std::ceil((t - t0) / s.bound.physicsStep - 1e-9)));
    const double h = (t - t0) / k;
    for (int q = 1; q <= k; ++q) {
      substep(h, q == k ? t : t0 + q * h);
      // Between grid points a signal may stop the run (the state is then no sample).
      if (q < k && stepped(s.time)) return {};
    }
    return evaluate(t);
  }
  // The substep bound holds per substep: the rest of the interval is split again, after each
  // substep, by the speeds and controls of the state it reached, so that a crowd meeting mid-run
  // gets shorter substeps than its start did.
  int taken = 0;
  while (s.time < t) {
    const double remaining = t - s.time;
    s.steering.readState(s.before, s.v);
    double allowed = allowedStep(s.v, s.steering.control(), s.bound.limit);
    if (s.model.limited()) {
      // The substep's own control, evaluated now (it steers with it): with it the velocity at
      // the substep's end is known exactly, and kept below every top speed; and the control's
      // change since the last substep keeps the substep short where it turns fast (Bullet holds
      // it constant over the substep, and L's rise is that error).
      s.steering.evaluateNow();
      const Data& d = s.steering.data();
      const Eigen::VectorXd& push = s.model.maxAcceleration();
      if (s.lastControl.rows() == d.u.rows() && s.lastSubstep > 0.0) {
        // An object without a largest acceleration of its own measures its change against the
        // crowd's largest one (or, with none, the largest control now), not against its own
        // |u|: near rest at its target that is ~0, and any jitter shrank the substep to 1e-12 s.
        double crowd = 0.0;
        for (int i = 0; i < d.u.rows(); ++i)
          crowd = std::max(crowd, std::isfinite(push(i)) ? push(i) : d.u.row(i).norm());
        double change = 0.0;
        for (int i = 0; i < d.u.rows(); ++i) {
          const double scale =
              std::isfinite(push(i)) ? push(i) : std::max(d.u.row(i).norm(), crowd) + 1e-300;
          change = std::max(change, (d.u.row(i) - s.lastControl.row(i)).norm() / scale);
        }
        s.controlStep = change > 0.0
                            ? std::min(2.0 * s.lastSubstep, s.lastSubstep * kControlChange / change)
                            : 2.0 * s.lastSubstep;
        const double fastest = d.v.rows() ? d.v.rowwise().norm().maxCoeff() : 0.0;
        double floor = kControlChangeFloor * s.model.step();
        if (fastest > 0.0) floor = std::min(floor, d.now.leastClearance / (kFloorMoves * fastest));
        s.controlStep = std::max({s.controlStep, floor, kLeastSubstep * s.model.step()});
      }
      s.lastControl = d.u;
      allowed = std::min(
          {allowed, s.controlStep,
           std::max(speedStep(d.v, d.u, s.model.maxSpeed()), kLeastSubstep * s.model.step())});
    }
    const int k = std::max(1, static_cast<int>(std::ceil(remaining / allowed - 1e-9)));
    const double h = remaining / k;
    substep(h, k == 1 ? t : s.time + h);
    ++taken;
    s.smallest = std::min(s.smallest, h);
    if (s.time < t && stepped(s.time)) return {};
  }
  s.bound.substepsPerSample = std::max(s.bound.substepsPerSample, taken);
  s.bound.physicsStep = s.smallest;
  return evaluate(t);
}

// The state reached at t, evaluated once (the next substep steers with it), checked, and measured
// by Bullet's closest-distance queries.
StepFailure BulletSession::evaluate(double t) {
  Impl& s = *impl_;
  const int saturatedBefore = s.steering.data().now.saturated;
  s.steering.evaluateNow();
  Data& d = s.steering.data();
  d.t = t;
  if (!d.x.allFinite() || !d.v.allFinite() || !d.now.inDomain) {
    StepFailure f =
        diagnoseFailure(s.model, d.x, d.v, t, {true, std::max(saturatedBefore, d.now.saturated)});
    s.failure = f.what;
    return f;
  }
  d.settle();
  measureClearance(t);
  return {};
}

void BulletSession::measureClearance(double t) {
  if (impl_->query) impl_->query->measure(t, impl_->best);
}

Validation BulletSession::validation() const {
  Validation val;
  val.bound = impl_->bound;
  impl_->monitorNow();
  val.contacts = impl_->monitor.events();
  val.substeps = impl_->steering.substeps();
  val.speedGuardedSubsteps = impl_->steering.guardedSubsteps();
  val.evaluations = impl_->steering.data().evaluations();
  val.bulletMinClearance = impl_->best;
  if (!std::isfinite(val.bulletMinClearance.value)) val.bulletMinClearance = {};
  val.failure = impl_->failure;
  return val;
}

double BulletSession::closest(int a, int b) {
  World& w = impl_->world;
  const int n = impl_->model.objectCount();
  btCollisionObject& oa = a < n ? static_cast<btCollisionObject&>(w.body(a)) : w.fixed(a - n);
  btCollisionObject& ob = b < n ? static_cast<btCollisionObject&>(w.body(b)) : w.fixed(b - n);
  return w.closest(oa, ob);
}

}  // namespace findpath
