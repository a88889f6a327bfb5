// The integrators' test problem: one object, nothing to avoid (alpha = beta = 0), so that
// u = -(x - p) - k r: the damped oscillator x'' + k x' + (x - p) = 0, whose closed form is
// p + e^{-kt/2} (A cos wt + B sin wt). rk4_test and integrator_test measure their order on it.
#pragma once

#include <cmath>

#include "findpath/core/scenario.hpp"
#include "findpath/core/trajectory.hpp"
#include "support.hpp"

namespace findpath::test {

inline Scenario oscillator(double step, double duration,
                           IntegratorKind integrator = IntegratorKind::Rk4) {
  Scenario sc = bareScenario("oscillator", duration, step);
  sc.integrator = integrator;
  ObjectSpec o;
  o.name = "A1";
  o.position = Eigen::Vector3d(3.0, -1.0, 2.0);
  o.velocity = Eigen::Vector3d(0.5, 1.0, -2.0);
  o.radius = 1.0;
  o.target = {"T1", Eigen::Vector3d(1.0, 1.0, 1.0), 0.5};
  o.convergence = Eigen::Vector3d::Constant(0.5);
  sc.objects.push_back(o);
  return sc;
}

// The closed form at time t of the oscillator `sc` (k = 0.5).
inline Eigen::Vector3d oscillatorExact(const Scenario& sc, double t) {
  const ObjectSpec& o = sc.objects[0];
  const double k = 0.5, w = std::sqrt(1.0 - k * k / 4.0);
  const Eigen::Vector3d a = o.position - o.target.center;
  const Eigen::Vector3d b = (o.velocity + 0.5 * k * a) / w;
  return o.target.center + std::exp(-0.5 * k * t) * (a * std::cos(w * t) + b * std::sin(w * t));
}

// How far a run of the oscillator `sc` ends from the closed form at its last sample.
inline double endError(const Scenario& sc, const Trajectory& tr) {
  return (tr.position(tr.samples() - 1).row(0).transpose() - oscillatorExact(sc, tr.time.back()))
      .norm();
}

}  // namespace findpath::test
