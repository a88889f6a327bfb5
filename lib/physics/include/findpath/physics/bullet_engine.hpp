// The scenario in a Bullet world: rigid spheres steered by the Liapunov plug-in, targets and
// obstacles as static spheres, and Bullet's own narrowphase as the judge of contact.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "findpath/core/controller.hpp"
#include "findpath/core/trajectory.hpp"
#include "findpath/core/validation.hpp"

namespace findpath {

struct BulletOptions {
  // Physics substep, seconds; 0 = the largest divisor of the scenario step for which no body
  // moves more than maxMoveFraction of the smallest radius per substep along `reference`.
  double physicsStep = 0.0;
  double maxMoveFraction = 0.1;
  // The RK4 run of the same model, for the automatic step (its largest speed).
  const Trajectory* reference = nullptr;
  // Let Bullet resolve contacts physically instead of only observing them.
  bool contactResponse = false;
  // Ask Bullet for each pair's closest distance at every sample (O(pairs) per sample).
  bool clearanceQueries = true;
};

struct BulletRun {
  Trajectory trajectory;  // sampled at the scenario's step, like the RK4 run
  Validation validation;  // contacts, Bullet's clearance, the step bound (deviation left 0)
};

// A scenario's Bullet world stepping on demand: the objects steered by LiapunovSteering, the
// contact monitor after every substep. runBullet drives one to the end; the viewer live.
class BulletSession {
 public:
  // Throws ScenarioError (a start outside D(L); --physics-step not dividing the step).
  BulletSession(const Scenario& scenario, const BulletOptions& options);
  ~BulletSession();
  BulletSession(const BulletSession&) = delete;
  BulletSession& operator=(const BulletSession&) = delete;

  const Model& model() const;
  double time() const;
  const StepBound& bound() const;  // the substep, and the largest move so far
  // Advances to time t in equal substeps no longer than the bound's physics step.
  void advanceTo(double t);
  void state(Points& position, Points& velocity) const;
  std::vector<ContactEvent> contacts() const;
  long long substeps() const;
  Controller& controller();
  // Bullet's closest distance between ids a and b (objects 0..n-1, then fixed antitargets).
  double closest(int a, int b);

 private:
  void substep(double h, double tEnd);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Runs the scenario in Bullet through LiapunovSteering. Throws ScenarioError (field
// "--physics-step") if the given step does not divide the scenario step.
BulletRun runBullet(const Scenario& scenario, const BulletOptions& options);

// Throws ScenarioError (field "--physics-step") unless physicsStep divides the model's step: a
// check a command makes before it writes anything.
void requireSubstepDivides(const Model& model, double physicsStep);

}  // namespace findpath
