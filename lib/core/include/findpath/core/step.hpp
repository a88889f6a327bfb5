// Stepping a Data from your own loop (MuJoCo's mj_step, mj_forward and mj_resetData): the
// same integrator, the same controller and the same bits as `findpath simulate`, which runs
// on these. A Model is immutable and may be shared; each Data is a value (data.hpp).
//
//   findpath::Data d(model, nullptr);
//   findpath::reset(model, d);                  // the start, evaluated
//   while (d.t < 60.0) {
//     if (const auto failed = findpath::step(model, d)) throw std::runtime_error(failed.what);
//     read(d.x, d.v, d.u, d.now.liapunov);
//   }
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "findpath/core/data.hpp"
#include "findpath/core/model.hpp"

namespace findpath {

// Why a step could not be taken. The state is then the last good one.
struct StepFailure {
  enum class Kind {
    None,          // the step was taken
    NotFinite,     // a position, velocity or control stopped being finite
    LeftDomain,    // an object entered what it avoids, or reached its top speed: outside D(L)
    Diverged,      // L grew more than 100-fold from where the certificate started
    StepVanished,  // the adaptive step fell below its floor (L or D(L) could not be kept)
  };
  Kind kind = Kind::None;
  std::vector<int> objects;  // the objects it concerns (indices), where some are known
  double t = 0.0;            // the time of the state that failed, seconds
  std::string what;          // the message the console prints (what would help included)
  explicit operator bool() const { return kind != Kind::None; }
};
// What the engine knows of a failure beyond the state: whose step it was, and whether the
// limits had saturated (no control within them could keep L falling) just before.
struct FailureCause {
  bool bullet = false;  // Bullet's substeps, not findpath's integrator
  int saturated = 0;    // objects saturated at the last good state or the rejected one
};

// Why a run stopped at time t in state (x, v): what became non-finite, or which object entered
// which avoided sphere, and what would help (a smaller step; where the limits saturated, a larger
// max_acceleration or larger gaps, since no step can help there). Where the state is finite
// and in D(L), the integration diverged (L grew 100-fold, or the control stopped being finite).
StepFailure diagnoseFailure(const Model& model, const Points& x, const Points& v, double t,
                            FailureCause cause = {});
std::string describeFailure(const Model& model, const Points& x, const Points& v, double t,
                            FailureCause cause = {});

// "not_finite", "left_domain", "diverged", "step_vanished" ("" for None).
const char* kindName(StepFailure::Kind kind);

// Back to the model's start: t = 0, the initial state evaluated (u, L), the integrator's own
// state renewed, the lists rebuilt: the Data a fresh one would be.
void reset(const Model& model, Data& data);

// One step of the scenario's step grid, from data.t to the next grid point (s * step; past the
// duration too), by the given integrator (the scenario's by default): RK4 in one step, the
// adaptive integrator in as many as its error and certificate need.
[[nodiscard]] StepFailure step(const Model& model, Data& data);
[[nodiscard]] StepFailure step(const Model& model, Data& data, IntegratorKind kind);

// The grid point after t: s * step for the smallest s with s * step > t (the duration where
// that is the last one), so that a loop of steps lands on the points simulate samples.
double nextGridTime(const Model& model, double t);

// To time t (>= data.t): steps of the grid, the last one shortened to land on t.
[[nodiscard]] StepFailure advance(const Model& model, Data& data, double t);

// Evaluates the state as it is (after x or v were written from outside, say): u and now, without
// moving. Fails where the state is not finite or outside D(L).
[[nodiscard]] StepFailure forward(const Model& model, Data& data);

// The certificate restarts at the state as it is: L may not grow 100-fold from here (after a
// state or a world changed from outside).
void restartCertificate(Data& data);

// The data's state (t, x, v, where the integrator stands) under another model of as many
// objects: the world changed between two steps (a target moved, say). The workspace is renewed,
// the state evaluated and checked (forward), and the certificate restarts there. Throws
// std::invalid_argument where the object counts differ.
[[nodiscard]] StepFailure rebind(const Model& model, Data& data);

// The one step of `kind` from data.t to t1 (> data.t) that every engine and the functions above
// take: RK4 in one step of t1 - t, the adaptive integrator in as many as it needs, landing on t1.
// `stepped(t)`, where given, is called after each adaptive step short of t1 and returns whether
// to stop there (a signal): the state is then between grid points.
[[nodiscard]] StepFailure integrateTo(const Model& model, Data& data, double t1,
                                      IntegratorKind kind,
                                      const std::function<bool(double)>& stepped = {});

}  // namespace findpath
