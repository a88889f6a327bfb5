// The compiled scenario: per object its target, its fixed antitargets (alpha, radius) and its
// moving antitargets (beta, radius), laid out for the controller's inner loops.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "findpath/core/scenario.hpp"

namespace findpath {

// Positions or velocities of n objects: row i is object i, columns are x, y, z (so each axis is
// contiguous in memory, which the controller's vector loops rely on).
using Points = Eigen::Matrix<double, Eigen::Dynamic, 3>;

// The state x of system (2): positions (x_i, y_i, z_i) and velocities (r_i, s_i, t_i).
struct State {
  Points position;
  Points velocity;
};

class Model {
 public:
  // Compiles a scenario; throws ScenarioError if a name is duplicated, a pair override names no
  // object or obstacle, the initial state lies outside D(L), or a target centre lies inside
  // something its object avoids, and MemoryError if a mesh's sphere cover would need more than
  // kMemoryShare of availableMemory bytes (0: no limit). Compile once per run: every engine of
  // the run reads the same Model.
  explicit Model(const Scenario& scenario, double availableMemory = 0.0);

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

  // Dense per-pair parameters of the objects whose row or column has an override; the other
  // objects use the defaults, which lets the controller's inner loop broadcast a constant.
  struct RowParams {
    Eigen::VectorXd alphaRow;  // alpha_ik, k < fixedCount()
    Eigen::VectorXd betaRow;   // beta_ij, j < n
    Eigen::VectorXd betaCol;   // beta_ji, j < n
  };
  // Null if object i uses the defaults throughout.
  const RowParams* rowParams(int i) const {
    return rowIndex_[i] < 0 ? nullptr : &rows_[rowIndex_[i]];
  }

 private:
  void requireCoverMemory(const Scenario& sc, double available) const;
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
};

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

}  // namespace findpath
