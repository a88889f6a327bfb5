// What the core's tests ask of the controller: one evaluation on data of its own, and -dL/dx.
#pragma once

#include "findpath/core/data.hpp"
#include "findpath/core/scenario.hpp"

namespace findpath::test {

// One evaluation of a run's controller at (x, r), on run data of its own: u into `u`.
inline Evaluation evaluateOnce(const Model& m, const Points& x, const Points& r, Points& u,
                               ThreadPool* pool = nullptr) {
  Data d(m, pool);
  return d.evaluate(x, r, u);
}

// -dL/dx_i of every object at x: the gradient controller at rest (r = 0, where -K r and
// gyroscopic steering vanish), of the scenario compiled with the gradient controller.
inline Points minusGradient(Scenario sc, const Points& x) {
  sc.controller = ControllerKind::Gradient;
  const Model m(sc);
  Points u;
  evaluateOnce(m, x, Points::Zero(x.rows(), 3), u);
  return u;
}

}  // namespace findpath::test
