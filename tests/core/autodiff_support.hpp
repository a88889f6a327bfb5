// What the core's tests of L share: its gradient by automatic differentiation of its definition.
#pragma once

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include "findpath/core/liapunov.hpp"

namespace findpath::test {

using Dual = Eigen::AutoDiffScalar<Eigen::VectorXd>;

// Largest entry of |a - b|, relative to the largest entry of |b|.
inline double relativeError(const Points& a, const Points& b) {
  return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff();
}

// dL/dx (and dL/dr) by forward-mode automatic differentiation of the definition of L.
struct AutoGradient {
  double value;
  Points dx, dr;
};

inline AutoGradient autodiff(const Model& m, const Points& x, const Points& r) {
  const int n = m.objectCount();
  PointsOf<Dual> xd(n, 3), rd(n, 3);
  for (int i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) {
      xd(i, a) = Dual(x(i, a), 6 * n, 3 * i + a);
      rd(i, a) = Dual(r(i, a), 6 * n, 3 * n + 3 * i + a);
    }
  }
  const Dual L = liapunov<Dual>(m, xd, rd);
  AutoGradient g{L.value(), Points(n, 3), Points(n, 3)};
  for (int i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) {
      g.dx(i, a) = L.derivatives()(3 * i + a);
      g.dr(i, a) = L.derivatives()(3 * n + 3 * i + a);
    }
  }
  return g;
}

}  // namespace findpath::test
