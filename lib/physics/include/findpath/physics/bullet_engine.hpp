// The scenario in a Bullet world: rigid spheres steered by the Liapunov plug-in, targets and
// obstacles as static spheres, and Bullet's own narrowphase as the judge of contact.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "findpath/core/engine.hpp"
#include "findpath/core/trajectory.hpp"
#include "findpath/core/validation.hpp"
#include "findpath/physics/build.hpp"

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

// A compiled scenario's Bullet world stepping on demand: the objects steered by LiapunovSteering
// with the same Model, the contact monitor after every substep. The sample loop drives one to the
// end (an Engine like the integrator); the viewer live.
class BulletSession : public Engine {
 public:
  // The model (and the options' pool) must outlive the session. The start is evaluated at once
  // (data() holds u and L there). Throws std::invalid_argument if options.physicsStep is given
  // and does not divide the model's step (see physicsStepProblem). build: leave it (the caller's
  // build settings; std::logic_error says what to change if they are not the plug-in's).
  BulletSession(const Model& model, const BulletOptions& options, unsigned build = buildWord());
  ~BulletSession() override;
  BulletSession(const BulletSession&) = delete;
  BulletSession& operator=(const BulletSession&) = delete;

  const Model& model() const;
  double time() const;
  const StepBound& bound() const;  // the substep, and the largest move so far
  // Advances to time t in equal substeps no longer than the bound's physics step, then evaluates
  // the controller at the state reached (the next substep steers with that control, not another
  // evaluation) and, where options.clearanceQueries asked for them, Bullet's closest distances
  // there. Returns why the run cannot go on (the state stopped being finite or left D(L)), or
  // empty.
  [[nodiscard]] StepFailure advanceTo(double t) override;
  const Data& data() const override;
  double currentStep() const override;
  std::vector<ContactEvent> contacts() const;
  long long substeps() const;
  // Bullet's closest distance between ids a and b (objects 0..n-1, then fixed antitargets).
  double closest(int a, int b);
  // The judge's findings so far: contacts, the step bound, substeps, the closest distance, and
  // why the run stopped early (empty if it did not).
  Validation validation() const;

 private:
  void substep(double h, double tEnd);
  StepFailure evaluate(double t);
  void measureClearance(double t);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Why physicsStep cannot be the substep of the model ("expected a divisor of the scenario step
// 0.01 s (such as 0.0025), got 0.003"), or empty if it can: a check a caller makes before it
// writes anything.
std::string physicsStepProblem(const Model& model, double physicsStep);

}  // namespace findpath
