// System (2) integrated from one point of the scenario's step grid to the next: classical RK4 at
// the fixed step (the paper), or an adaptive Dormand-Prince 5(4) that keeps the certificate.
// Every engine of a run that integrates uses one of these; both hand out the state, the control
// and L at each grid point.
#pragma once

#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "findpath/core/engine.hpp"
#include "findpath/core/model.hpp"
#include "findpath/core/run_data.hpp"
#include "findpath/core/thread_pool.hpp"

namespace findpath {

struct IntegrationStats {
  long long steps = 0;                   // accepted steps (RK4: one per grid interval)
  long long rejectedForError = 0;        // adaptive: the error estimate was above tolerance
  long long rejectedForCertificate = 0;  // adaptive: L rose, or the state left D(L)
  double smallestStep = 0.0;             // seconds
  long long evaluations = 0;  // of the controller, the start's included (RunData::evaluations)
};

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
  [[nodiscard]] std::string advanceTo(double t) override;
  const RunData& data() const override { return data_; }
  double currentStep() const override;
  IntegrationStats stats() const {
    IntegrationStats s = stats_;
    s.evaluations = data_.evaluations();
    return s;
  }

 private:
  std::string rk4Step(double h, double t1);
  int inParts(const std::function<void(int, int, int)>& f);
  std::string adaptiveTo(double t1);

  const Model& model_;
  ThreadPool* pool_;
  RunData data_;  // the state now (t, x, v), u and L there, the controller and its lists
  double limit_ = 0.0;
  // Scratch of the stages, allocated once.
  Points xs_, vs_, v2_, v3_, k2_, k3_, k4_;
  Points kx_[7], kv_[7], xn_, vn_, un_;  // vn_: RK4's (a Dormand-Prince stage's is its kx_)
  Points errorShare_[2];  // adaptive: each element's share of the error norm (x, then v)
  std::vector<unsigned char> finite_;  // per part of the last check
  double h_ = 0.0;                     // the adaptive step to try next
  // After a (non-landing) step the certificate rejected, the largest step to try: half the
  // rejected one, grown by kCertificateProbe with every accepted step (infinite: none to heed).
  double certificateCap_ = std::numeric_limits<double>::infinity();
  double scale_ = 1.0;  // the scene's size, for the absolute tolerance
  IntegrationStats stats_;
};

}  // namespace findpath
