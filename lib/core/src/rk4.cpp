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

Trajectory runRk4(const Model& model, const Rk4Options& options) {
  Controller controller(model, options.threads);
  const int steps = stepCount(model);
  const int every = std::max(1, options.sampleEvery);
  const int n = model.objectCount();
  Points x = model.initialState().position, v = model.initialState().velocity;
  Points k1, k2, k3, k4, xs(n, 3), vs(n, 3), v2, v3;
  Trajectory out;
  controller.accelerations(x, v, k1);
  out.append(0.0, x, v, k1);
  for (int s = 1; s <= steps; ++s) {
    const double t0 = (s - 1) * model.step();
    const double t1 = s == steps ? model.duration() : s * model.step();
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
    if (!x.allFinite() || !v.allFinite() || !k1.allFinite()) {
      std::ostringstream why;
      why << "the state stopped being finite at t = " << t1
          << " s; try a smaller step than " << model.step() << " s";
      out.failure = why.str();
      break;
    }
    if (s % every == 0 || s == steps) out.append(t1, x, v, k1);
  }
  return out;
}

}  // namespace findpath
