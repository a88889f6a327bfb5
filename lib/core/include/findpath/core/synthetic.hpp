// Generated scenes of any size, for benchmarks and tests of scale.
#pragma once

#include <cstdint>

#include <string>

#include "findpath/core/points.hpp"
#include "findpath/core/scenario.hpp"

namespace findpath {

// n objects of radius 1 on a jittered cubic lattice (spacing 10 by default), each sent to a
// target of radius 1.5 on a second lattice offset by half a spacing, plus `obstacles` spheres of
// radius 2 on a third; the start lies in D(L). Same seed, same scene.
Scenario latticeScenario(int n, int obstacles, std::uint64_t seed, double spacing = 10.0);

// The generated scenes of `findpath generate`: objects of one radius each sent across a swarm.
struct SwarmSpec {
  int count = 800;            // objects, >= 1
  double objectRadius = 1.5;  // rap_i, scene units
  double size = 0.0;  // sphere or ring radius, or the half side of the box or lattice; 0: by count
  std::uint64_t seed = 1;         // random kinds only
  double interactionRange = 0.0;  // 0: 8 object radii
};

// The antipodal swap (RVO2-3D's classic example): objects spread evenly over a sphere (a
// Fibonacci lattice), each sent to the point opposite; every path crosses the centre.
Scenario sphereSwap(const SwarmSpec& spec);
// RVO2-3D's layout of the swap (examples/Sphere.cc): rings 0.1 rad apart in polar angle on a
// sphere of radius spec.size (default 100); on the ring of radius r the objects j < r / spacing
// at angles 2 pi spacing j / r, as the example places them (so about 2 pi spacing apart along
// the ring, and the last of a ring near its first); one that would overlap an object placed
// before it is left out (at spacing 3.2: 637 objects, the closest 3.40 apart). spec.count is not
// used.
Scenario sphereSwapRings(const SwarmSpec& spec, double spacing);
// The same on a circle in the plane z = 0.
Scenario ringSwap(const SwarmSpec& spec);
// Objects at random points of a box, each to another object's start (never its own; count >= 2).
Scenario randomSwarm(const SwarmSpec& spec);
// latticeScenario's objects with the swarms' settings, spacing 2 size / (lattice side), or by
// default 10 for objects of radius 1.5, scaled with the radius.
Scenario latticeSwarm(const SwarmSpec& spec);
// The default size for `count` objects of this radius: their spacing about 8 radii.
double swarmSize(const std::string& kind, int count, double objectRadius);
// The smallest distance between two objects' starts (centre to centre).
double closestStarts(const Scenario& scenario);
// The same of the target centres, and of any points (+inf for fewer than two).
double closestTargets(const Scenario& scenario);
double closestPair(const Points& x);

}  // namespace findpath
