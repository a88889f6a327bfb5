// Everything one run changes, beside the Model that nothing changes (MuJoCo's mjData beside its
// mjModel): the state, the control and what the controller found there, the one set of neighbour
// lists that the controller, the gyroscopic term and the clearances share, and the controller's
// buffers. An engine (engine.hpp) owns one and moves its state; the stages after it read it.
#pragma once

#include <memory>

#include "findpath/core/controller.hpp"
#include "findpath/core/model.hpp"
#include "findpath/core/spatial.hpp"
#include "findpath/core/thread_pool.hpp"

namespace findpath {

class RunData {
 public:
  // The model's start, not yet evaluated. The model and the pool (the run's threads; null: this
  // thread alone) must outlive the data.
  RunData(const Model& model, ThreadPool* pool);
  RunData(const RunData&) = delete;
  RunData& operator=(const RunData&) = delete;

  const Model& model() const { return model_; }
  ThreadPool* pool() const { return pool_; }

  // The run's controller at (x, r): u into `u`, and what it found there. Its neighbour lists
  // follow x.
  Evaluation evaluate(const Points& x, const Points& r, Points& u) {
    ++evaluations_;
    return controller_.accelerations(x, r, u);
  }
  // u alone at an integrator's stage point (Controller::control).
  void control(const Points& x, const Points& r, Points& u) {
    ++evaluations_;
    controller_.control(x, r, u);
  }
  // How many times the controller was evaluated over the run (either call above): a run's cost
  // in its own unit, as an ODE solver counts its right-hand side's evaluations.
  long long evaluations() const { return evaluations_; }
  // Evaluates the state itself: u and now, from t, x and v.
  void evaluateState() { now = evaluate(x, v, u); }
  // Called by the engine once the state is final at a time the run looks at: the neighbour lists
  // are brought to x where the controller does not keep them (the global L, whose clearances
  // still want them).
  void settle();

  // The run's neighbour lists, as of the last state evaluated or settled (null where no stage
  // needs them).
  const NeighbourLists* neighbours() const { return lists_.get(); }

  // The state at time t and what is known there (the engine keeps them).
  double t = 0.0;
  Points x, v;     // positions and velocities
  Points u;        // the control at (x, v)
  Evaluation now;  // what the controller found at (x, v)

 private:
  const Model& model_;
  ThreadPool* pool_;
  std::unique_ptr<NeighbourLists> lists_;
  Controller controller_;
  long long evaluations_ = 0;
};

}  // namespace findpath
