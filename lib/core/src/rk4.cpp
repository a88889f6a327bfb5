#include "findpath/core/rk4.hpp"

#include <cmath>
#include <sstream>

#include "findpath/core/controller.hpp"

namespace findpath {

int stepCount(const Model& model) {
  // A step that divides the duration up to rounding gives that many steps, not one more.
  const double ratio = model.duration() / model.step();
  return std::max(1, static_cast<int>(std::ceil(ratio - 1e-9 * ratio)));
}

namespace {

// L may not rise along the gradient controller and rises little along the paper's: a run whose L
// grows past this multiple of L(0) has diverged, although its numbers may still be finite.
constexpr double kDivergedGrowth = 100.0;

}  // namespace

std::string describeFailure(const Model& model, const Points& x, const Points& v, double t) {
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
  } else if (bad.object >= 0) {
    why << model.objectName(bad.object) << " entered the avoided sphere of "
        << (bad.moving ? "object " + model.objectName(bad.other)
                       : (bad.other < model.objectCount() ? "target " : "obstacle ") +
                             model.fixedName(bad.other))
        << " (the state left D(L))";
  } else {
    int fastest = 0;
    v.rowwise().squaredNorm().maxCoeff(&fastest);
    why << "the integration diverged (L grew more than " << kDivergedGrowth
        << "-fold from its start, or the control stopped being finite); the fastest object, "
        << model.objectName(fastest) << ", moved at " << v.row(fastest).norm() << " units/s";
  }
  why << "; try a smaller step than " << model.step() << " s";
  return why.str();
}

Trajectory runRk4(const Model& model, const Rk4Options& options) {
  Trajectory out;
  const int every = std::max(1, options.sampleEvery);
  out.reserve(stepCount(model) / every + 2, model.objectCount());
  Recorder recorder(out, every);
  out.failure = runRk4(model, options, recorder);
  recorder.finish();
  return out;
}

std::string runRk4(const Model& model, const Rk4Options& options, StepObserver& observer) {
  Controller controller(model, options.pool);
  const int allSteps = stepCount(model);
  int steps = allSteps;
  if (options.until > 0.0 && options.until < model.duration()) {
    steps = std::min(steps, std::max(1, static_cast<int>(std::ceil(options.until / model.step()))));
  }
  const int n = model.objectCount();
  Points x = model.initialState().position, v = model.initialState().velocity;
  Points k1, k2, k3, k4, xs(n, 3), vs(n, 3), v2, v3;
  controller.accelerations(x, v, k1);
  const double start = controller.liapunov(v);
  observer.observe(0.0, x, v, k1, start);
  const double limit = kDivergedGrowth * start;
  for (int s = 1; s <= steps; ++s) {
    const double t0 = (s - 1) * model.step();
    const double t1 = s == allSteps ? model.duration() : s * model.step();
    const double h = t1 - t0;
    // k1 = (v, a(x, v)) is already known: it is the control of the previous step's end state.
    xs = x + 0.5 * h * v;
    v2 = v + 0.5 * h * k1;
    controller.accelerations(xs, v2, k2);
    xs = x + 0.5 * h * v2;
    v3 = v + 0.5 * h * k2;
    controller.accelerations(xs, v3, k3);
    xs = x + h * v3;
    vs = v + h * k3;
    controller.accelerations(xs, vs, k4);
    x += (h / 6.0) * (v + 2.0 * v2 + 2.0 * v3 + vs);
    v += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    controller.accelerations(x, v, k1);
    const double l = controller.liapunov(v);
    if (!x.allFinite() || !v.allFinite() || !k1.allFinite() || !controller.inDomain() ||
        !(l <= limit)) {
      return describeFailure(model, x, v, t1);
    }
    observer.observe(t1, x, v, k1, l);
  }
  return {};
}

}  // namespace findpath
