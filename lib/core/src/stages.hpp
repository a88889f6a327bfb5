// The integrator's scratch: the stages' points and slopes of one Data, allocated once (not part
// of the state: a copy of a Data makes its own).
#pragma once

#include <vector>

#include "findpath/core/points.hpp"

namespace findpath {

struct StageBuffers {
  explicit StageBuffers(int n) {
    for (Points* p : {&xs, &vs, &v2, &v3, &k2, &k3, &k4, &xn, &vn, &un, &errorShare[0],
                      &errorShare[1]})
      p->resize(n, 3);
    for (Points& p : kx) p.resize(n, 3);
    for (Points& p : kv) p.resize(n, 3);
  }
  Points xs, vs, v2, v3, k2, k3, k4;
  Points kx[7], kv[7], xn, vn, un;  // vn: RK4's (a Dormand-Prince stage's is its kx)
  Points errorShare[2];  // adaptive: each element's share of the error norm (x, then v)
  std::vector<unsigned char> finite;  // per part of the last check
};

}  // namespace findpath
