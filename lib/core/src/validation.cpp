#include "findpath/core/validation.hpp"

#include <algorithm>

namespace findpath {

double largestDeviation(const Trajectory& a, const Trajectory& b) {
  double worst = 0.0;
  const int samples = std::min(a.samples(), b.samples());
  for (int s = 0; s < samples; ++s) {
    worst = std::max(worst, (a.position(s) - b.position(s)).rowwise().norm().maxCoeff());
  }
  return worst;
}

}  // namespace findpath
