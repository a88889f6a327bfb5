// The compiled scenario, which nothing of a run changes (MuJoCo's mjModel): per object its
// target, its fixed antitargets (alpha, radius) and its moving antitargets (beta, radius), laid
// out for the controller's inner loops, and every static structure the run's stages share,
// compiled once (the fixed antitargets' grid, the reaches of the neighbour lists and of the
// clearances, the pair counts). What a run changes lives beside it, in Data (data.hpp).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "findpath/core/build.hpp"
#include "findpath/core/points.hpp"
#include "findpath/core/scenario.hpp"
#include "findpath/core/spatial.hpp"

namespace findpath {

class Model {
 public:
  // Compiles a scenario in three stages: checks what the scenario alone must satisfy (a name
  // duplicated, a pair override naming no object or obstacle, a step count out of range:
  // ScenarioError), the memory its mesh covers need (MemoryError beyond kMemoryShare of
  // availableMemory bytes; 0: no limit), then compiles it and checks the compiled start (inside
  // D(L), targets reachable: ScenarioError). Compile once per run: every engine of the run reads
  // the same Model.
  // build: leave it (the caller's build settings; std::logic_error says what to change if they
  // are not findpath's, before anything of the caller's is kept).
  explicit Model(const Scenario& scenario, double availableMemory = 0.0,
                 unsigned build = coreBuildWord());
  // Out of line, so that a Model is always freed by findpath's own code: an inline destructor
  // in a program of another build frees Eigen's arrays as that build allocates them.
  ~Model();
  Model(const Model&);
  Model(Model&&) noexcept;
  Model& operator=(const Model&);
  Model& operator=(Model&&) noexcept;

  int objectCount() const { return n_; }
  // Fixed antitargets: the n targets first (index k = object k's target), then the obstacles'
  // spheres (a mesh obstacle contributes the spheres of its cover).
  int fixedCount() const { return static_cast<int>(fixedRadius_.size()); }
  int obstacleCount() const { return static_cast<int>(obstacles_.size()); }

  ControllerKind controller() const { return controller_; }
  AvoidanceKind avoidance() const { return avoidance_; }
  bool solid() const { return avoidance_ == AvoidanceKind::Solid; }
  double duration() const { return duration_; }
  bool targetsAvoided() const { return targetsAvoided_; }
  // 0: the paper's global L; > 0: the local L (liapunov.hpp) with this range.
  double interactionRange() const { return range_; }
  bool local() const { return range_ > 0.0; }
  IntegratorKind integrator() const { return integrator_; }
  // The gain of gyroscopic steering (0: off, the paper).
  double gyroscopic() const { return gyroscopic_; }
  double step() const { return step_; }
  const std::string& name() const { return name_; }

  const State& initialState() const { return initial_; }
  const Eigen::VectorXd& objectRadius() const { return objectRadius_; }  // rap_i
  const Eigen::VectorXd& mass() const { return mass_; }
  const Points& targetCenter() const { return targetCenter_; }           // p_i
  const Eigen::VectorXd& targetRadius() const { return targetRadius_; }  // rp_i
  const Points& fixedCenter() const { return fixedCenter_; }
  const Eigen::VectorXd& fixedRadius() const { return fixedRadius_; }
  const Points& convergence() const { return convergence_; }  // (rho_i, gamma_i, upsilon_i)

  // alpha_ik: object i avoiding fixed antitarget k (0 for its own target, and for the other
  // targets where they are not avoided, unless an override names them).
  double alpha(int i, int k) const;
  // beta_ij: object i avoiding object j (0 for i == j).
  double beta(int i, int j) const;
  double defaultAlpha() const { return alpha_; }
  // alpha_ik = defaultAlpha() * fixedWeight()(k) where no override applies: 1 for targets and
  // sphere obstacles, 1 / sqrt(N) for each of the N spheres covering a mesh.
  const Eigen::VectorXd& fixedWeight() const { return fixedWeight_; }
  bool unitWeights() const { return unitWeights_; }
  double defaultBeta() const { return beta_; }

  // Whether the pair (object i, fixed antitarget k) is one a clearance and a contact are about:
  // every obstacle, and another object's target where targets are avoided (or an override makes
  // i avoid it); never i's own target.
  bool fixedOfInterest(int i, int k) const {
    return k != i && (k >= n_ || targetsAvoided_ || alpha(i, k) > 0.0);
  }

  // Radius of the sphere that W_ik keeps the centre of A_i out of: rp_k, or rp_k + rap_i (solid).
  double fixedAvoidRadius(int i, int k) const;
  // Radius of the sphere that V_ij keeps the centre of A_i out of: rap_j, or rap_i + rap_j.
  double movingAvoidRadius(int i, int j) const;

  const std::string& objectName(int i) const { return objectNames_[i]; }
  // The scenario's obstacles (meshes with their triangles), and which of them fixed antitarget k
  // belongs to (-1 for a target). Obstacle q is fixed antitargets [obstacleFirst(q),
  // obstacleFirst(q + 1)): one for a sphere, its cover for a mesh.
  const std::vector<ObstacleSpec>& obstacles() const { return obstacles_; }
  int fixedOwner(int k) const { return fixedOwner_[k]; }
  int obstacleFirst(int q) const { return obstacleFirst_[q]; }
  // The meshes drawn in place of objects' spheres (rendering only), one per model file, and
  // which of them object i shows (-1: its sphere).
  int modelCount() const { return static_cast<int>(models_.size()); }
  const MeshData& model(int k) const { return models_[k]; }
  int objectModelIndex(int i) const { return objectModel_[i]; }
  const MeshData* objectModel(int i) const {
    return objectModel_[i] < 0 ? nullptr : &models_[objectModel_[i]];
  }
  const std::string& fixedName(int k) const { return fixedNames_[k]; }

  // The limits of each object's vehicle (limits.hpp): its top speed V_i and largest |u_i|
  // (+inf where none), the speed barrier's eta_i (0 where no top speed) and the attraction's
  // knee delta_i (+inf where no acceleration limit: the paper's G_i). limited(): some object has
  // a limit, and the construction of limits.hpp steers them all.
  const Eigen::VectorXd& maxSpeed() const { return maxSpeed_; }
  const Eigen::VectorXd& maxAcceleration() const { return maxAcceleration_; }
  const Eigen::VectorXd& speedBarrier() const { return speedBarrier_; }
  const Eigen::VectorXd& attractionKnee() const { return attractionKnee_; }
  // b_i = kBrakeShare a_i, the rate each braking distance assumes (+inf where a_i is: braking.hpp).
  const Eigen::VectorXd& brakingRate() const { return brakingRate_; }
  // Where some acceleration is limited, L counts each object's braking distance (braking.hpp).
  bool braking() const { return accelerationLimited_; }
  bool limited() const { return limited_; }
  bool speedLimited() const { return speedLimited_; }
  bool accelerationLimited() const { return accelerationLimited_; }

  // The fixed antitargets that matter to some object (avoided by one, an obstacle, or another's
  // target where targets are avoided), in one grid compiled once: each is entered in every cell
  // its sphere grown by fixedGridReach() touches, so that every such fixed antitarget whose
  // surface is within that reach of a point is among the point's candidates (ascending index).
  // The local controller, the gyroscopic term, the clearances and the domain's checks all read it,
  // each with its own, smaller reach.
  const SphereGrid& fixedGrid() const { return *fixedGrid_; }
  double fixedGridReach() const { return fixedGridReach_; }

  // Surface-to-surface reach of the run's one set of neighbour lists (0: no stage needs them):
  // the interaction range of the local L, gyroscopic steering's rho_i, and the clearances' reach.
  double neighbourReach() const { return neighbourReach_; }
  // The least skin of those lists: 15% of the widest reach between two objects.
  double neighbourSkin() const { return neighbourSkin_; }
  // 0 where a run's clearances are measured over every pair that matters at every step (few
  // pairs); otherwise the reach (surface to surface) within which they are: the interaction range
  // of the local L, or eight object radii for the global L.
  double clearanceReach() const { return clearanceReach_; }
  // Gyroscopic steering's rho_i = 2 (rap_i + rp_i): how near a neighbour turns object i aside.
  const Eigen::VectorXd& gyroscopicReach() const { return gyroscopicReach_; }
  // Pair terms of one call of the global L (the paper's): one per (object, other object) and
  // (object, fixed antitarget) pair whose default parameter is > 0.
  long long globalPairTerms() const { return globalPairTerms_; }

  // Dense per-pair parameters of the objects whose row or column has an override; the other
  // objects use the defaults, which lets the controller's inner loop broadcast a constant.
  struct RowParams {
    Eigen::VectorXd alphaRow;  // alpha_ik, k < fixedCount()
    Eigen::VectorXd betaRow;   // beta_ij, j < n
    Eigen::VectorXd betaCol;   // beta_ji, j < n
  };
  // Whether any object has them.
  bool hasRowParams() const { return !rows_.empty(); }
  // Null if object i uses the defaults throughout.
  const RowParams* rowParams(int i) const {
    return rowIndex_[i] < 0 ? nullptr : &rows_[rowIndex_[i]];
  }

 private:
  // The three stages of the constructor, in order, and the checks of the compiled start.
  void validate(const Scenario& sc) const;
  void requireCoverMemory(const Scenario& sc, double available) const;
  void compile(const Scenario& sc);
  void compileStatic();
  void requireStartInDomain() const;
  void requireBrakeableStart() const;
  void requireReachableTargets(const Scenario& sc) const;
  std::string name_;
  int n_ = 0;
  double duration_ = 0.0, step_ = 0.0, alpha_ = 0.0, beta_ = 0.0;
  ControllerKind controller_ = ControllerKind::Gradient;
  AvoidanceKind avoidance_ = AvoidanceKind::Point;
  bool targetsAvoided_ = true;
  double range_ = 0.0;
  IntegratorKind integrator_ = IntegratorKind::Rk4;
  double gyroscopic_ = 0.0;
  State initial_;
  Eigen::VectorXd objectRadius_, mass_, targetRadius_, fixedRadius_;
  Points targetCenter_, fixedCenter_, convergence_;
  std::vector<std::string> objectNames_, fixedNames_;
  std::vector<int> rowIndex_;
  std::vector<ObstacleSpec> obstacles_;
  std::vector<int> fixedOwner_, obstacleFirst_;
  std::vector<MeshData> models_;
  std::vector<int> objectModel_;
  Eigen::VectorXd fixedWeight_;
  bool unitWeights_ = true;
  std::vector<RowParams> rows_;
  // Shared, so that a Model stays copyable: nothing changes it once compiled.
  std::shared_ptr<const SphereGrid> fixedGrid_;
  double fixedGridReach_ = 0.0, neighbourReach_ = 0.0, neighbourSkin_ = 0.0;
  double clearanceReach_ = 0.0;
  Eigen::VectorXd gyroscopicReach_;
  long long globalPairTerms_ = 0;
  Eigen::VectorXd maxSpeed_, maxAcceleration_, speedBarrier_, attractionKnee_, brakingRate_;
  bool limited_ = false, speedLimited_ = false, accelerationLimited_ = false;
};

// ScenarioError (field "step") where duration / step is more steps than a run can count.
void requireStepCount(double duration, double step);

// Where a state leaves D(L): object i's centre inside the avoided sphere of fixed antitarget k
// (moving = false) or of object k (moving = true), with the W or V value found there.
struct DomainViolation {
  int object = -1;
  int other = -1;
  bool moving = false;
  double value = 0.0;
};

// The first pair (in object order) whose W_ik or V_ij <= 0 while its alpha or beta is > 0;
// object == -1 if the positions lie in D(L).
DomainViolation findDomainViolation(const Model& model, const Points& position);

// Where braking paths meet (braking.hpp): the braking clearance h of object i against object or
// fixed antitarget `other` is <= 0, with the pair's gap (centres' distance less the avoided
// radius) and both stopping distances |r|^2 / (2 b) (0 for a fixed one).
struct BrakingViolation {
  int object = -1;
  int other = -1;
  bool moving = false;
  double clearance = 0.0, gap = 0.0, stopping = 0.0, otherStopping = 0.0;
};

// The first such pair (in object order, fixed antitargets first) of a model with braking(); object
// == -1 if every object can brake clear of all it avoids.
BrakingViolation findBrakingViolation(const Model& model, const Points& position,
                                      const Points& velocity);

}  // namespace findpath
