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
  // Physics substep, seconds, a divisor of the scenario step; 0 = automatic: each step of the
  // scenario is split into equal substeps in which no body moves more than maxMoveFraction of
  // the smallest radius at its speed and control, the rest split again after each substep.
  double physicsStep = 0.0;
  double maxMoveFraction = 0.1;
  // Let Bullet resolve contacts physically instead of only observing them.
  bool contactResponse = false;
  // Ask Bullet for each pair's closest distance at every sample (O(pairs) per sample).
  bool clearanceQueries = true;
  // The run's threads, for the controller (null: the stepping thread alone).
  ThreadPool* pool = nullptr;
};

struct BulletRun {
  Trajectory trajectory;  // sampled at the scenario's step, like the RK4 run
  Validation validation;  // contacts, Bullet's clearance, the step bound (deviation left 0)
};

// A compiled scenario's Bullet world stepping on demand: the objects steered by LiapunovSteering
// with the same Model, the contact monitor after every substep. runBullet drives one to the end;
// the viewer live.
class BulletSession {
 public:
  // The model (and the options' reference and pool) must outlive the session. Throws
  // std::invalid_argument if options.physicsStep is given and does not divide the model's step
  // (see physicsStepProblem).
  BulletSession(const Model& model, const BulletOptions& options);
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
  // Asks Bullet the closest distances at the state now, where options.clearanceQueries asked
  // for them (see ClearanceQuery): the smallest so far is the validation's.
  void measureClearance(double t);
  // The judge's findings so far: contacts, the step bound, substeps, the closest distance.
  Validation validation() const;

 private:
  void substep(double h, double tEnd);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Runs the model in Bullet through LiapunovSteering, handing the start and the state at every
// step of the scenario to `observer` (with the control and L there), and returns the judge's
// verdict (its failure set if the run left D(L) or stopped being finite). Throws
// std::invalid_argument as BulletSession does.
Validation runBullet(const Model& model, const BulletOptions& options, StepObserver& observer);

// The same, keeping every step in a Trajectory.
BulletRun runBullet(const Model& model, const BulletOptions& options);

// Why physicsStep cannot be the substep of the model ("expected a divisor of the scenario step
// 0.01 s (such as 0.0025), got 0.003"), or empty if it can: a check a caller makes before it
// writes anything.
std::string physicsStepProblem(const Model& model, double physicsStep);

}  // namespace findpath
