#include "findpath/core/rk4.hpp"

#include <cmath>
#include <sstream>

#include "findpath/core/integrator.hpp"

namespace findpath {

int stepCount(const Model& model) {
  // A step that divides the duration up to rounding gives that many steps, not one more.
  const double ratio = model.duration() / model.step();
  return std::max(1, static_cast<int>(std::ceil(ratio - 1e-9 * ratio)));
}

namespace {

// The first object at or above a top speed it has, or -1 (an object without one has none to
// reach, even where its speed overflowed to inf).
int fastestOverLimit(const Model& model, const Points& v) {
  for (int i = 0; i < v.rows(); ++i) {
    const double top = model.maxSpeed()(i);
    if (std::isfinite(top) && !(v.row(i).norm() < top)) return i;
  }
  return -1;
}

}  // namespace

std::string describeFailure(const Model& model, const Points& x, const Points& v, double t,
                            FailureCause cause) {
  return diagnoseFailure(model, x, v, t, cause).what;
}

const char* kindName(StepFailure::Kind kind) {
  switch (kind) {
    case StepFailure::Kind::None: return "";
    case StepFailure::Kind::NotFinite: return "not_finite";
    case StepFailure::Kind::LeftDomain: return "left_domain";
    case StepFailure::Kind::Diverged: return "diverged";
    case StepFailure::Kind::StepVanished: return "step_vanished";
  }
  return "";
}

StepFailure diagnoseFailure(const Model& model, const Points& x, const Points& v, double t,
                            FailureCause cause) {
  StepFailure f;
  f.t = t;
  std::ostringstream why;
  why << "at t = " << t << " s ";
  const DomainViolation bad = findDomainViolation(model, x);
  int badRow = -1;
  for (int i = 0; i < x.rows() && badRow < 0; ++i) {
    if (!x.row(i).allFinite() || !v.row(i).allFinite()) badRow = i;
  }
  if (badRow >= 0) {
    why << "the " << (x.row(badRow).allFinite() ? "velocity" : "position") << " of "
        << model.objectName(badRow) << " stopped being finite";
    f.kind = StepFailure::Kind::NotFinite;
    f.objects = {badRow};
  } else if (const int fast = fastestOverLimit(model, v); fast >= 0) {
    why << "the speed of " << model.objectName(fast) << " reached " << v.row(fast).norm()
        << ", not below its max_speed " << model.maxSpeed()(fast) << " (the state left D(L))";
    f.kind = StepFailure::Kind::LeftDomain;
    f.objects = {fast};
  } else if (bad.object >= 0) {
    why << model.objectName(bad.object) << " entered the avoided sphere of "
        << (bad.moving ? "object " + model.objectName(bad.other)
                       : (bad.other < model.objectCount() ? "target " : "obstacle ") +
                             model.fixedName(bad.other))
        << " (the state left D(L))";
    f.kind = StepFailure::Kind::LeftDomain;
    f.objects = {bad.object};
    if (bad.moving) f.objects.push_back(bad.other);
  } else {
    int fastest = 0;
    v.rowwise().squaredNorm().maxCoeff(&fastest);
    why << "the integration diverged (L grew more than 100-fold from its start, or the control "
           "stopped being finite); the fastest object, "
        << model.objectName(fastest) << ", moved at " << v.row(fastest).norm() << " units/s";
    f.kind = StepFailure::Kind::Diverged;
    f.objects = {fastest};
  }
  // What would help: the printed controller is not the gradient of L and may leave D(L) at any
  // step; under the gradient controller the exact trajectory stays in D(L), so only the step can
  // be at fault, which RK4 resolves with a smaller one and the adaptive integrator has tried.
  if (model.controller() == ControllerKind::Paper) {
    why << "; try --controller gradient: the printed controller (eq. 4-6) is not the gradient of "
           "L and can leave D(L) whatever the step";
    if (model.integrator() == IntegratorKind::Rk4)
      why << " (or, if the step is the cause, a smaller one than " << model.step() << " s)";
  } else {
    const bool adaptive = !cause.bullet && model.integrator() == IntegratorKind::Adaptive;
    if (cause.bullet && cause.saturated == 0) why << "; try a smaller --physics-step";
    // Where the limits saturated no step can help: a smaller one would only be advice that fails.
    if (!cause.bullet && !adaptive && cause.saturated == 0)
      why << "; try a smaller step than " << model.step() << " s";
    if (cause.saturated > 0) {
      // Where the limits saturated, the certificate that keeps the objects apart did not hold.
      why << "; " << cause.saturated << (cause.saturated == 1 ? " object was" : " objects were")
          << " saturated there (no control within max_acceleration could keep L falling)"
          << (adaptive ? ", so no smaller step can help" : "")
          << ": try a larger max_acceleration, larger gaps, or smaller gains";
    } else if (adaptive) {
      why << "; no smaller step can help (the adaptive integrator tried them): this is rounding "
             "at the scene's scale; try larger gaps or radii, or smaller gains";
    }
  }
  f.what = why.str();
  return f;
}

Trajectory runRk4(const Model& model, const Rk4Options& options) {
  Trajectory out;
  const int every = std::max(1, options.sampleEvery);
  out.reserve(stepCount(model) / every + 2, model.objectCount());
  Recorder recorder(out, every);
  Integrator integrator(model, options.pool);
  LoopOptions loop;
  loop.until = options.until;
  out.failure = runSamples(model, integrator, nullptr, recorder, loop).failure;
  recorder.finish();
  return out;
}

double gridTime(const Model& model, int s) {
  return s >= stepCount(model) ? model.duration() : s * model.step();
}

}  // namespace findpath
