// System (2) integrated from one point of the scenario's step grid to the next: classical RK4 at
// the fixed step (the paper), or an adaptive Dormand-Prince 5(4) that keeps the certificate.
// The Integrator is the engine of the run's loop over a Data that step.hpp's integrateTo moves:
// the one implementation, for the commands and for a user's own loop alike.
#pragma once

#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "findpath/core/engine.hpp"
#include "findpath/core/model.hpp"
#include "findpath/core/data.hpp"
#include "findpath/core/step.hpp"
#include "findpath/core/thread_pool.hpp"

namespace findpath {

class Integrator : public Engine {
 public:
  // pool: the run's threads for the controller. The model must outlive the integrator. The start
  // is evaluated at once: data() holds u and L there.
  Integrator(const Model& model, ThreadPool* pool);
  ~Integrator() override;
  Integrator(const Integrator&) = delete;
  Integrator& operator=(const Integrator&) = delete;

  // From the current grid point to time t (the next one). Returns why the run cannot go on
  // (not finite, out of D(L), diverged, the adaptive step vanishing), or empty; the state is
  // then the last good one.
  [[nodiscard]] StepFailure advanceTo(double t) override;
  const Data& data() const override { return data_; }
  double currentStep() const override;
  IntegrationStats stats() const {
    IntegrationStats s = data_.stepping.stats;
    s.evaluations = data_.evaluations();
    return s;
  }

 private:
  const Model& model_;
  Data data_;  // the state now (t, x, v), u and L there, where the integrator stands
};

}  // namespace findpath
