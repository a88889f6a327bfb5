// Everything one run changes, beside the Model that nothing changes (MuJoCo's mjData beside its
// mjModel): the state, the control and what the controller found there, and where the
// integrator stands. A Data is a value: copy it mid-run and step the copy, and it gives the bits
// the original gives stepped the same way (step.hpp's step, advance, forward and reset move it).
// Its workspace (the neighbour lists that the controller, the gyroscopic term and the clearances
// share, the controller's buffers and the integrator's stages) is its own: a copy takes the
// lists, whose history decides the order of the sums, and makes its own buffers.
#pragma once

#include <limits>
#include <memory>

#include "findpath/core/controller.hpp"
#include "findpath/core/model.hpp"
#include "findpath/core/spatial.hpp"
#include "findpath/core/thread_pool.hpp"

namespace findpath {

struct IntegrationStats {
  long long steps = 0;                   // accepted steps (RK4: one per grid interval)
  long long rejectedForError = 0;        // adaptive: the error estimate was above tolerance
  long long rejectedForCertificate = 0;  // adaptive: L rose, or the state left D(L)
  double smallestStep = 0.0;             // seconds
  long long evaluations = 0;  // of the controller, the start's included (Data::evaluations)
};

// Where the integrator stands between two steps: part of the state, since the next step
// depends on it.
struct Stepping {
  double h = 0.0;  // the adaptive step to try next, seconds
  // After a (non-landing) step the certificate rejected, the largest step to try: half the
  // rejected one, grown with every accepted step (infinite: none to heed).
  double certificateCap = std::numeric_limits<double>::infinity();
  double limit = 0.0;  // the L past which the run has diverged (a multiple of L at the start)
  double scale = 1.0;  // the scene's size, for the adaptive step's absolute tolerance
  IntegrationStats stats;
};

struct StageBuffers;  // the integrator's scratch (integrator.cpp)

class Data {
 public:
  // The model's start, not yet evaluated (step.hpp's reset evaluates it, and readies the
  // integrator). The model and the pool (the run's threads; null: this thread alone) must
  // outlive the data; results are the same bits for any pool.
  Data(const Model& model, ThreadPool* pool);
  ~Data();
  // A copy of the state, of where the integrator stands and of the neighbour lists, with its own
  // buffers, on the same pool (step the two from one thread at a time).
  Data(const Data& other);
  Data& operator=(const Data& other);
  Data(Data&&) noexcept;
  Data& operator=(Data&&) noexcept;

  const Model& model() const { return *model_; }
  ThreadPool* pool() const { return pool_; }
  void setPool(ThreadPool* pool);

  // The run's controller at (x, r): u into `u`, and what it found there. Its neighbour lists
  // follow x.
  Evaluation evaluate(const Points& x, const Points& r, Points& u) {
    ++evaluations_;
    return ws_->controller.accelerations(x, r, u);
  }
  // u alone at an integrator's stage point (Controller::control).
  void control(const Points& x, const Points& r, Points& u) {
    ++evaluations_;
    ws_->controller.control(x, r, u);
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
  const NeighbourLists* neighbours() const { return ws_->lists.get(); }
  // The integrator's scratch, made on first use.
  StageBuffers& stages();

  // The state at time t and what is known there.
  double t = 0.0;
  Points x, v;     // positions and velocities
  Points u;        // the control at (x, v)
  Evaluation now;  // what the controller found at (x, v)
  Stepping stepping;

 private:
  struct Workspace {
    Workspace(const Model& model, ThreadPool* pool, const NeighbourLists* lists);
    ~Workspace();
    std::unique_ptr<NeighbourLists> lists;
    Controller controller;
    std::unique_ptr<StageBuffers> stages;
  };
  const Model* model_;
  ThreadPool* pool_;
  std::unique_ptr<Workspace> ws_;
  long long evaluations_ = 0;
};

}  // namespace findpath
