// One stepping interface for every engine of a run (RK4 and the adaptive integrator in the core,
// Bullet in the physics plug-in), and the one loop over a run's samples written over it: every
// command, the viewer's reference and the tests go through runSamples.
#pragma once

#include <atomic>
#include <functional>
#include <string>

#include "findpath/core/model.hpp"
#include "findpath/core/data.hpp"
#include "findpath/core/step.hpp"
#include "findpath/core/trajectory.hpp"

namespace findpath {

class Engine {
 public:
  virtual ~Engine() = default;
  // From the state now to time t (> data().t): returns why the run cannot go on (not finite,
  // outside D(L), diverged; the state then is the last good one), or no failure. Afterwards data()
  // holds the state at t, the control and the controller's evaluation there, and the neighbour
  // lists as of that state. If the stop flag watch() gave is set, it returns early, between two
  // of its own steps, with interrupted() true (the state is then between grid points: not a
  // sample).
  [[nodiscard]] virtual StepFailure advanceTo(double t) = 0;
  virtual const Data& data() const = 0;
  // The step the engine takes now, seconds: RK4's fixed step, the adaptive step to try next,
  // Bullet's last substep.
  virtual double currentStep() const = 0;

  // A flag that stops advanceTo between two of the engine's own steps, and a call after each of
  // them with the time reached (a progress bar for samples that take long); either may be null.
  void watch(const std::atomic<bool>* stop, std::function<void(double)> tick) {
    stop_ = stop;
    tick_ = std::move(tick);
  }
  bool interrupted() const { return interrupted_; }

 protected:
  // After each of the engine's own steps: ticks, and returns whether it is to stop there.
  bool stepped(double t) {
    if (tick_) tick_(t);
    interrupted_ = stop_ != nullptr && stop_->load();
    return interrupted_;
  }

 private:
  const std::atomic<bool>* stop_ = nullptr;
  std::function<void(double)> tick_;
  bool interrupted_ = false;
};

struct LoopOptions {
  double until = 0.0;  // stop at this grid time if before the duration (0: the duration)
  // Once set (by a signal), the loop ends after the step under way: the samples so far are whole.
  const std::atomic<bool>* stop = nullptr;
  // Called after each sample of the reported engine (a progress bar), with its data.
  std::function<void(const Data&)> progress;
  // Called after each of the reported engine's own steps with the time reached, within samples
  // (a sample of microsecond substeps may take long).
  std::function<void(double)> tick;
};

struct LoopResult {
  std::string failure;       // why the reported engine stopped early; empty if it reached its end
  std::string judgeFailure;  // the same of the judge, where one ran
  StepFailure failed, judgeFailed;  // the same, whole: kind, objects, time
  double judgeEnd = 0.0;     // the time of the judge's last sample where it failed, seconds
  double end = 0.0;          // the time of the reported engine's last sample, seconds
  double deviation = 0.0;    // largest distance between the engines' positions of an object
  bool interrupted = false;  // the stop flag ended the loop
  long long samples = 0;     // samples handed to the observer (the start included)
};

// Hands the reported engine's start and its state at every point of the scenario's step grid to
// `observer`. A judge, where given, steps beside it in lockstep, one step at a time (so that
// nothing of either run has to be held to compare them), until it fails or the reported engine
// stops: the run stops with the reported engine, whose failure ends it.
LoopResult runSamples(const Model& model, Engine& reported, Engine* judge, StepObserver& observer,
                      const LoopOptions& options = {});

}  // namespace findpath
