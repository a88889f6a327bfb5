// Generated scenes of any size, for benchmarks and tests of scale.
#pragma once

#include <cstdint>

#include "findpath/core/scenario.hpp"

namespace findpath {

// n objects of radius 1 on a jittered cubic lattice of spacing 10, each sent to a target of
// radius 1.5 on a second lattice offset by half a spacing, plus `obstacles` spheres of radius 2
// on a third; the start lies in D(L). Same seed, same scene.
Scenario latticeScenario(int n, int obstacles, std::uint64_t seed);

}  // namespace findpath
