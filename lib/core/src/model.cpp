#include "findpath/core/model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "findpath/core/braking.hpp"
#include "findpath/core/format.hpp"
#include "findpath/core/limits.hpp"
#include "findpath/core/memory.hpp"
#include "normalization.hpp"

namespace findpath {

namespace {

std::string fmt(double v) {
  return formatNumber(v, 6);
}

// Up to this many pair distances a step, a run's clearances measure every pair.
constexpr double kAllPairsPerStep = 2e5;

std::string objectField(int i) {
  return "objects[" + std::to_string(i) + "]";
}

}  // namespace

Model::Model(const Scenario& sc, double availableMemory, unsigned build)
    : name_((requireSameBuild(build, coreBuildWord(), "findpath::core"), sc.name)),
      n_(static_cast<int>(sc.objects.size())),
      duration_(sc.duration),
      step_(sc.step),
      alpha_(sc.alpha),
      beta_(sc.beta),
      controller_(sc.controller),
      avoidance_(sc.avoidance),
      targetsAvoided_(sc.targetsAvoided),
      range_(sc.interactionRange),
      integrator_(sc.integrator),
      gyroscopic_(sc.gyroscopic) {
  validate(sc);
  requireCoverMemory(sc, availableMemory);
  compile(sc);
  requireStartInDomain();
  requireBrakeableStart();
  requireReachableTargets(sc);
}

// What the scenario alone must satisfy, before anything is allocated for it.
void Model::validate(const Scenario& sc) const {
  if (!(std::isfinite(gyroscopic_) && gyroscopic_ >= 0.0)) {
    throw ScenarioError("", "gyroscopic",
                        "expected a finite number >= 0 (0: off), got " + fmt(gyroscopic_));
  }
  if (n_ == 0) throw ScenarioError("", "objects", "expected at least one object");
  requireStepCount(duration_, step_);
  // Limits: positive and finite where given, a start below the top speed, and a controller that
  // is the gradient of L (nothing else keeps a limit by construction).
  auto limit = [&](double value, const std::string& field) {
    if (!(value == 0.0 || (std::isfinite(value) && value > 0.0))) {
      throw ScenarioError("", field, "expected a positive finite number, got " + fmt(value));
    }
  };
  limit(sc.maxSpeed, "max_speed");
  limit(sc.maxAcceleration, "max_acceleration");
  bool anyLimit = sc.maxSpeed > 0.0 || sc.maxAcceleration > 0.0;
  for (int i = 0; i < n_; ++i) {
    const ObjectSpec& o = sc.objects[i];
    limit(o.maxSpeed, objectField(i) + ".max_speed");
    limit(o.maxAcceleration, objectField(i) + ".max_acceleration");
    anyLimit = anyLimit || o.maxSpeed > 0.0 || o.maxAcceleration > 0.0;
    const double top = o.maxSpeed > 0.0 ? o.maxSpeed : sc.maxSpeed;
    if (top > 0.0 && !(o.velocity.norm() < top)) {
      throw ScenarioError("", objectField(i) + ".velocity",
                          o.name + " starts at speed " + fmt(o.velocity.norm()) +
                              ", not below its max_speed " + fmt(top) +
                              "; expected a start slower than the limit");
    }
  }
  if (anyLimit && controller_ == ControllerKind::Paper) {
    throw ScenarioError("", "controller",
                        "the paper's controller as printed is not the gradient of L, so nothing "
                        "holds max_speed or max_acceleration; expected \"gradient\" with limits");
  }
  // A braking distance |r|^2 / (2 b) bounds whom an object must watch only under a top speed.
  for (int i = 0; i < n_; ++i) {
    const ObjectSpec& o = sc.objects[i];
    const double top = o.maxSpeed > 0.0 ? o.maxSpeed : sc.maxSpeed;
    const double push = o.maxAcceleration > 0.0 ? o.maxAcceleration : sc.maxAcceleration;
    if (push > 0.0 && !(top > 0.0)) {
      throw ScenarioError(
          "", o.maxAcceleration > 0.0 ? objectField(i) + ".max_acceleration" : "max_acceleration",
          o.name + " has a largest acceleration (" + fmt(push) +
              ") but no top speed; expected max_speed too (for the object or the scenario): "
              "its braking distance, which the avoidance counts, grows with its speed");
    }
  }
  // Objects, targets and obstacles share one name space, so that a pair override is unambiguous.
  // Names that differ only in composed against decomposed accents look the same everywhere
  // they are shown: refused as well.
  std::unordered_map<std::string, std::string> fieldOf;
  std::unordered_map<std::string, std::pair<std::string, std::string>> lookalike;
  auto claim = [&](const std::string& name, const std::string& field) {
    auto [it, fresh] = fieldOf.emplace(name, field);
    if (!fresh) {
      throw ScenarioError("", field,
                          "duplicate name \"" + name + "\" (already used by " + it->second + ")");
    }
    auto [same, first] = lookalike.emplace(decomposedLetters(name), std::pair{name, field});
    if (!first) {
      throw ScenarioError("", field,
                          "\"" + name + "\" differs from \"" + same->second.first + "\" (" +
                              same->second.second +
                              ") only in how its accents are encoded (composed or decomposed "
                              "Unicode); expected names that differ in their letters");
    }
  };
  std::unordered_map<std::string, int> objectIndex, targetOf;
  for (int i = 0; i < n_; ++i) {
    claim(sc.objects[i].name, objectField(i) + ".name");
    objectIndex[sc.objects[i].name] = i;
  }
  for (int i = 0; i < n_; ++i) {
    claim(sc.objects[i].target.name, objectField(i) + ".target.name");
    targetOf[sc.objects[i].target.name] = i;
  }
  for (size_t k = 0; k < sc.obstacles.size(); ++k)
    claim(sc.obstacles[k].name, "obstacles[" + std::to_string(k) + "].name");
  for (size_t q = 0; q < sc.pairs.size(); ++q) {
    const PairOverride& p = sc.pairs[q];
    const std::string field = "pairs[" + std::to_string(q) + "]";
    auto it = objectIndex.find(p.object);
    if (it == objectIndex.end()) {
      throw ScenarioError("", field + ".object", "\"" + p.object + "\" names no object");
    }
    const int i = it->second;
    if (p.parameter == PairOverride::Parameter::Alpha) {
      const auto target = targetOf.find(p.avoid);
      if (target == targetOf.end() && (!fieldOf.count(p.avoid) || objectIndex.count(p.avoid))) {
        throw ScenarioError("", field + ".avoid",
                            "\"" + p.avoid +
                                "\" names no obstacle or target (alpha applies to "
                                "targets and obstacles, beta to objects)");
      }
      if (target != targetOf.end() && target->second == i) {
        throw ScenarioError("", field + ".avoid",
                            "\"" + p.avoid + "\" is " + p.object +
                                "'s own target, which attracts it and cannot repel it");
      }
    } else {
      const auto j = objectIndex.find(p.avoid);
      if (j == objectIndex.end()) {
        throw ScenarioError("", field + ".avoid",
                            "\"" + p.avoid +
                                "\" names no object (beta applies to objects, "
                                "alpha to targets and obstacles)");
      }
      if (j->second == i)
        throw ScenarioError("", field + ".avoid", "an object cannot avoid itself");
    }
  }
}

// The arrays of a validated scenario, then what is derived from them once for every stage.
void Model::compile(const Scenario& sc) {
  const int m = static_cast<int>(sc.obstacles.size());
  // A mesh obstacle becomes the spheres that cover it: the controller avoids those.
  std::vector<std::vector<CoverSphere>> covers(m);
  int fixed = n_;
  for (int k = 0; k < m; ++k) {
    const ObstacleSpec& ob = sc.obstacles[k];
    covers[k] = ob.isMesh() ? sphereCover(ob.mesh, ob.coverRadius)
                            : std::vector<CoverSphere>{{ob.center, ob.radius}};
    fixed += static_cast<int>(covers[k].size());
  }
  initial_.position.resize(n_, 3);
  initial_.velocity.resize(n_, 3);
  objectRadius_.resize(n_);
  mass_.resize(n_);
  targetCenter_.resize(n_, 3);
  targetRadius_.resize(n_);
  convergence_.resize(n_, 3);
  fixedCenter_.resize(fixed, 3);
  fixedRadius_.resize(fixed);

  std::unordered_map<std::string, int> objectIndex;
  std::unordered_map<std::string, std::vector<int>> fixedIndex;  // a mesh has many spheres
  std::unordered_map<std::string, int> modelIndex;               // by file: shared by objects
  for (int i = 0; i < n_; ++i) {
    const ObjectSpec& o = sc.objects[i];
    objectIndex[o.name] = i;
    objectNames_.push_back(o.name);
    objectModel_.push_back(-1);
    if (!o.model.empty()) {
      auto [it, fresh] = modelIndex.emplace(o.modelFile, static_cast<int>(models_.size()));
      if (fresh || o.modelFile.empty()) {
        it->second = static_cast<int>(models_.size());
        models_.push_back(o.model);
      }
      objectModel_.back() = it->second;
    }
    initial_.position.row(i) = o.position.transpose();
    initial_.velocity.row(i) = o.velocity.transpose();
    objectRadius_(i) = o.radius;
    mass_(i) = o.mass;
    targetCenter_.row(i) = o.target.center.transpose();
    targetRadius_(i) = o.target.radius;
    convergence_.row(i) = o.convergence.transpose();
    fixedCenter_.row(i) = o.target.center.transpose();
    fixedRadius_(i) = o.target.radius;
  }
  for (int i = 0; i < n_; ++i) {
    fixedIndex[sc.objects[i].target.name] = {i};
    fixedNames_.push_back(sc.objects[i].target.name);
  }
  // Each object's limits, its own or the scenario's; the construction's parameters from them.
  const double none = std::numeric_limits<double>::infinity();
  maxSpeed_.setConstant(n_, none);
  maxAcceleration_.setConstant(n_, none);
  speedBarrier_.setZero(n_);
  attractionKnee_.setConstant(n_, none);
  brakingRate_.setConstant(n_, none);
  for (int i = 0; i < n_; ++i) {
    const ObjectSpec& o = sc.objects[i];
    const double top = o.maxSpeed > 0.0 ? o.maxSpeed : sc.maxSpeed;
    const double push = o.maxAcceleration > 0.0 ? o.maxAcceleration : sc.maxAcceleration;
    if (top > 0.0) {
      maxSpeed_(i) = top;
      speedBarrier_(i) = kSpeedBarrier * top * top * top * top;
      speedLimited_ = true;
    }
    if (push > 0.0) {
      maxAcceleration_(i) = push;
      attractionKnee_(i) = kAttractionKnee * push;
      brakingRate_(i) = kBrakeShare * push;
      accelerationLimited_ = true;
    }
  }
  limited_ = speedLimited_ || accelerationLimited_;
  fixedOwner_.assign(n_, -1);
  for (int k = 0, f = n_; k < m; ++k) {
    const ObstacleSpec& ob = sc.obstacles[k];
    obstacleFirst_.push_back(f);
    for (const CoverSphere& c : covers[k]) {
      fixedIndex[ob.name].push_back(f);
      fixedNames_.push_back(ob.name);
      fixedOwner_.push_back(k);
      fixedCenter_.row(f) = c.center.transpose();
      fixedRadius_(f) = c.radius;
      ++f;
    }
    obstacles_.push_back(ob);
  }
  obstacleFirst_.push_back(fixed);

  // A mesh's alpha is shared among the spheres of its cover, alpha / sqrt(N) each, so that a wall
  // of 20 000 spheres does not push, from afar, like 20 000 obstacles; near it the nearest spheres'
  // 1/W still grows without bound. (alpha / N made the barrier too steep for RK4 at h = 0.01.)
  fixedWeight_ = Eigen::VectorXd::Ones(fixed);
  for (int q = 0; q < m; ++q) {
    if (!sc.obstacles[q].isMesh()) continue;
    fixedWeight_.segment(obstacleFirst_[q], covers[q].size())
        .setConstant(1.0 / std::sqrt(static_cast<double>(covers[q].size())));
  }
  unitWeights_ = (fixedWeight_.array() == 1.0).all();

  // Overrides become dense rows for the objects they touch; everyone else keeps the defaults.
  rowIndex_.assign(n_, -1);
  auto rowFor = [&](int i) -> RowParams& {
    if (rowIndex_[i] < 0) {
      RowParams r;
      r.alphaRow = alpha_ * fixedWeight_;
      if (!targetsAvoided_) r.alphaRow.head(n_).setZero();
      r.alphaRow(i) = 0.0;
      r.betaRow = Eigen::VectorXd::Constant(n_, beta_);
      r.betaRow(i) = 0.0;
      r.betaCol = r.betaRow;
      rowIndex_[i] = static_cast<int>(rows_.size());
      rows_.push_back(std::move(r));
    }
    return rows_[rowIndex_[i]];
  };
  for (const PairOverride& p : sc.pairs) {
    const int i = objectIndex.at(p.object);
    if (p.parameter == PairOverride::Parameter::Alpha) {
      for (int k : fixedIndex.at(p.avoid)) rowFor(i).alphaRow(k) = p.value * fixedWeight_(k);
    } else {
      const int j = objectIndex.at(p.avoid);
      rowFor(i).betaRow(j) = p.value;
      rowFor(j).betaCol(i) = p.value;
    }
  }
  compileStatic();
}

// The structures every stage of a run reads, derived once from the arrays.
void Model::compileStatic() {
  const int fixed = fixedCount();
  const double rmax = objectRadius_.maxCoeff();
  const double solidRadius = solid() ? rmax : 0.0;
  const double pairs = 0.5 * n_ * (n_ - 1.0) + static_cast<double>(n_) * fixed;
  clearanceReach_ = pairs <= kAllPairsPerStep ? 0.0 : local() ? range_ : 8.0 * rmax;
  gyroscopicReach_ = 2.0 * (objectRadius_ + targetRadius_);
  const double gyro = gyroscopic_ > 0.0 ? gyroscopicReach_.maxCoeff() : 0.0;
  // Under an acceleration limit a pair's barrier reaches as far as the range plus both braking
  // spheroids at the top speeds (braking.hpp).
  double stopping = 0.0;
  for (int i = 0; i < n_; ++i) {
    if (std::isfinite(brakingRate_(i))) {
      stopping =
          std::max(stopping, supportBound(maxSpeed_(i) * maxSpeed_(i) / (2.0 * brakingRate_(i))));
    }
  }
  // The roundabout's steering (braking.hpp) looks one avoided radius past the braking paths.
  const double steering = braking() ? kSteerReach * (solid() ? 2.0 : 1.0) * rmax : 0.0;
  neighbourReach_ = std::max(
      {local() ? std::max(range_, steering) + 2.0 * stopping : 0.0, gyro, clearanceReach_});
  neighbourSkin_ = 0.15 * (neighbourReach_ + 2.0 * rmax);
  // The global L: every pair whose default parameter is > 0.
  const long long n = n_;
  const long long others = targetsAvoided_ ? fixed - 1 : fixed - n;
  globalPairTerms_ = (beta_ > 0.0 ? n * (n - 1) : 0) + (alpha_ > 0.0 ? n * others : 0);

  // The fixed antitargets some object may meet: an obstacle, another's target where targets are
  // avoided, or one an override makes someone avoid. Each consumer's reach, the largest kept.
  std::vector<bool> matters(fixed, false);
  for (int k = 0; k < fixed; ++k) matters[k] = k >= n_ || (targetsAvoided_ && n_ > 1);
  for (int i = 0; i < n_; ++i) {
    if (const RowParams* p = rowParams(i)) {
      for (int k = 0; k < fixed; ++k) matters[k] = matters[k] || p->alphaRow(k) > 0.0;
    }
  }
  fixedGridReach_ = std::max({solidRadius, local() ? range_ + stopping + solidRadius : 0.0,
                              gyro > 0.0 ? gyro + solidRadius : 0.0,
                              clearanceReach_ > 0.0 ? clearanceReach_ + rmax : 0.0});
  std::vector<int> index;
  for (int k = 0; k < fixed; ++k) {
    if (matters[k]) index.push_back(k);
  }
  auto grid = std::make_shared<SphereGrid>();
  grid->build(fixedCenter_, fixedRadius_, fixedGridReach_, index);
  fixedGrid_ = std::move(grid);
}

// A sphere cover is a surface: an object wholly inside a mesh, or cutting its triangles, is not
// inside any cover sphere, so meshes are checked against the objects themselves; then every
// avoided pair at the start.
void Model::requireStartInDomain() const {
  for (const ObstacleSpec& ob : obstacles_) {
    if (!ob.isMesh()) continue;
    for (int i = 0; i < n_; ++i) {
      const Eigen::Vector3d x = initial_.position.row(i).transpose();
      const double d = distanceToMesh(ob.mesh, x);
      if (d < objectRadius_(i) || insideMesh(ob.mesh, x)) {
        throw ScenarioError(
            "", objectField(i) + ".position",
            objectNames_[i] + " starts overlapping mesh obstacle " + ob.name + ": " +
                (insideMesh(ob.mesh, x)
                     ? "its centre is inside the mesh"
                     : "its centre is " + fmt(d) + " from the mesh, within its radius " +
                           fmt(objectRadius_(i))));
      }
    }
  }
  const DomainViolation bad = findDomainViolation(*this, initial_.position);
  if (bad.object >= 0) {
    const int i = bad.object;
    const double radius =
        bad.moving ? movingAvoidRadius(i, bad.other) : fixedAvoidRadius(i, bad.other);
    const Eigen::Vector3d c = bad.moving ? initial_.position.row(bad.other).transpose()
                                         : fixedCenter_.row(bad.other).transpose();
    const double dist = (initial_.position.row(i).transpose() - c).norm();
    std::string what = bad.moving ? "object " + objectNames_[bad.other]
                       : bad.other < n_
                           ? "target " + fixedNames_[bad.other] + " of " + objectNames_[bad.other]
                           : "obstacle " + fixedNames_[bad.other];
    throw ScenarioError("", objectField(i) + ".position",
                        objectNames_[i] + " starts inside " + what + ": its centre is " +
                            fmt(dist) + " from that centre, and " + toString(avoidance_) +
                            " avoidance needs more than " + fmt(radius) +
                            " (the initial state must lie in D(L))");
  }
}

void requireStepCount(double duration, double step) {
  // Step counts and sample indices are ints.
  const double steps = std::ceil(duration / step);
  if (!(steps < std::numeric_limits<int>::max() - 2)) {
    throw ScenarioError("", "step",
                        "duration / step is " + fmt(steps) + " steps, more than the " +
                            std::to_string(std::numeric_limits<int>::max() - 3) +
                            " a run can take; expected a larger step or a shorter duration");
  }
}

Model::~Model() = default;
Model::Model(const Model&) = default;
Model::Model(Model&&) noexcept = default;
Model& Model::operator=(const Model&) = default;
Model& Model::operator=(Model&&) noexcept = default;

void Model::requireBrakeableStart() const {
  if (!braking()) return;
  const BrakingViolation bad = findBrakingViolation(*this, initial_.position, initial_.velocity);
  if (bad.object < 0) return;
  const int i = bad.object;
  const std::string what =
      bad.moving       ? "object " + objectNames_[bad.other]
      : bad.other < n_ ? "target " + fixedNames_[bad.other] + " of " + objectNames_[bad.other]
                       : "obstacle " + fixedNames_[bad.other];
  std::string stops = objectNames_[i] + " stops within " + fmt(bad.stopping);
  if (bad.moving) stops += " and " + objectNames_[bad.other] + " within " + fmt(bad.otherStopping);
  throw ScenarioError(
      "", objectField(i) + ".velocity",
      objectNames_[i] + " cannot brake clear of " + what + ": their gap is " + fmt(bad.gap) + " (" +
          toString(avoidance_) + " avoidance), and braking at " + fmt(kBrakeShare * 100.0) +
          "% of max_acceleration " + stops +
          ", so that their braking paths meet; expected a start from which every object can brake "
          "without touching (slower, or farther apart)");
}

void Model::requireCoverMemory(const Scenario& sc, double available) const {
  // Fixed antitargets are counted in ints; far below that, memory runs out.
  constexpr double kMostSpheres = 1e8;
  double total = 0.0;
  for (size_t k = 0; k < sc.obstacles.size(); ++k) {
    const ObstacleSpec& ob = sc.obstacles[k];
    if (!ob.isMesh()) continue;
    const double count = coverSphereBound(ob.mesh, ob.coverRadius);
    total += count;
    const double bytes = total * kBytesPerCoverSphere;
    const bool tooMany = total > kMostSpheres;
    if (!tooMany && (available <= 0.0 || bytes <= kMemoryShare * available)) continue;
    // The radius, doubled until this mesh alone would fit.
    double r = ob.coverRadius;
    const double budget = tooMany ? kMostSpheres : kMemoryShare * available / kBytesPerCoverSphere;
    int guard = 0;
    while (coverSphereBound(ob.mesh, r) > 0.5 * budget && guard++ < 64) r *= 2.0;
    const std::string field = "obstacles[" + std::to_string(k) + "].cover_radius";
    const std::string expected = "a larger cover_radius (" + formatNumber(r, 3) + " takes up to " +
                                 formatNumber(coverSphereBound(ob.mesh, r), 3) + ")";
    const std::string what = "covering mesh obstacle " + ob.name +
                             " with spheres of radius at most " + formatNumber(ob.coverRadius, 3);
    if (tooMany) {
      throw ScenarioError("", field,
                          what + " takes up to " + formatNumber(count, 3) +
                              " spheres, more than the " + fmt(kMostSpheres) +
                              " findpath handles; expected " + expected);
    }
    throw MemoryError(field, what + " (up to " + formatNumber(count, 3) + " spheres)", bytes,
                      available, expected);
  }
}

void Model::requireReachableTargets(const Scenario& sc) const {
  // A target centre inside something its object avoids can never be reached: the controller
  // keeps the object out of there for ever.
  const SphereGrid& fixed = fixedGrid();
  for (int i = 0; i < n_; ++i) {
    const Eigen::Vector3d p = targetCenter_.row(i).transpose();
    const std::string field = objectField(i) + ".target.center";
    const std::string target = "target " + fixedNames_[i] + " of " + objectNames_[i];
    int count = 0;
    const int* cand = fixed.candidates(p, count);
    for (int c = 0; c < count; ++c) {
      const int k = cand[c];
      if (k == i || alpha(i, k) <= 0.0) continue;
      const double r = fixedAvoidRadius(i, k);
      const double d = (p - fixedCenter_.row(k).transpose()).norm();
      if (d > r) continue;
      const int q = k < n_ ? -1 : fixedOwner_[k];
      const std::string what = q < 0 ? "target " + fixedNames_[k] + " of " + objectNames_[k]
                               : obstacles_[q].isMesh()
                                   ? "a sphere of the cover of mesh obstacle " + fixedNames_[k]
                                   : "obstacle " + fixedNames_[k];
      throw ScenarioError("", field,
                          "the centre of " + target + " lies inside " + what + ", which " +
                              objectNames_[i] + " avoids: it is " + fmt(d) +
                              " from that centre, and " + toString(avoidance_) +
                              " avoidance keeps " + objectNames_[i] + " more than " + fmt(r) +
                              " away, so it can never arrive");
    }
    for (size_t q = 0; q < sc.obstacles.size(); ++q) {
      const ObstacleSpec& ob = sc.obstacles[q];
      if (ob.isMesh() && insideMesh(ob.mesh, p)) {
        throw ScenarioError("", field,
                            "the centre of " + target + " lies inside mesh obstacle " + ob.name +
                                ", which " + objectNames_[i] + " avoids, so it can never arrive");
      }
    }
  }
}

double Model::alpha(int i, int k) const {
  if (const RowParams* r = rowParams(i)) return r->alphaRow(k);
  return k == i || (k < n_ && !targetsAvoided_) ? 0.0 : alpha_ * fixedWeight_(k);
}

double Model::beta(int i, int j) const {
  if (const RowParams* r = rowParams(i)) return r->betaRow(j);
  return j == i ? 0.0 : beta_;
}

double Model::fixedAvoidRadius(int i, int k) const {
  return fixedRadius_(k) + (solid() ? objectRadius_(i) : 0.0);
}

double Model::movingAvoidRadius(int i, int j) const {
  return objectRadius_(j) + (solid() ? objectRadius_(i) : 0.0);
}

DomainViolation findDomainViolation(const Model& model, const Points& x) {
  const int n = model.objectCount();
  // Not finite: no grid can be laid over it, and the caller says so first.
  if (!x.allFinite()) return {};
  // Through grids, never all pairs: the first violation in the order of (object, then its fixed
  // antitargets by index, then the other objects by index), as a scan of all pairs would find.
  const SphereGrid& fixed = model.fixedGrid();
  CellGrid moving;
  moving.build(x, (model.solid() ? 2.0 : 1.0) * model.objectRadius().maxCoeff());
  std::vector<std::pair<int, int>> runs;
  for (int i = 0; i < n; ++i) {
    int count = 0;
    const int* cand = fixed.candidates(x.row(i).transpose(), count);
    for (int c = 0; c < count; ++c) {
      const int k = cand[c];
      if (model.alpha(i, k) <= 0.0) continue;
      const double r = model.fixedAvoidRadius(i, k);
      const double w = 0.5 * ((x.row(i) - model.fixedCenter().row(k)).squaredNorm() - r * r);
      if (!(w > 0.0)) return {i, k, false, w};
    }
    DomainViolation first;
    moving.neighbourRuns(i, runs);
    for (const auto& [b, e] : runs) {
      for (int s = b; s < e; ++s) {
        const int j = moving.order()[s];
        if ((first.object >= 0 && j > first.other) || model.beta(i, j) <= 0.0) continue;
        const double r = model.movingAvoidRadius(i, j);
        const double v = 0.5 * ((x.row(i) - x.row(j)).squaredNorm() - r * r);
        if (!(v > 0.0)) first = {i, j, true, v};
      }
    }
    if (first.object >= 0) return first;
  }
  return {};
}

}  // namespace findpath
