// What `findpath generate` makes, for the CLI and the Python module alike: a scenario of any
// size (the antipodal swap on a sphere, a ring, a lattice, random points), checked as every
// command would check it before it is written.
#pragma once

#include <cstdint>
#include <string>

#include "findpath/core/scenario.hpp"

namespace findpath {

// The most objects generate makes.
constexpr int kMostGeneratedObjects = 10'000'000;

struct GenerateSpec {
  std::string kind;  // sphere-swap, ring-swap, lattice or random
  int count = 800;
  double sphereRadius = 0.0, objectRadius = 1.5, range = 0.0;
  std::string layout = "fibonacci";  // sphere-swap: fibonacci or rings
  bool countGiven = false;           // rings place their own objects: a count is refused
  double spacing = 3.2, maxSpeed = 0.0, maxAcceleration = 0.0;
  std::uint64_t seed = 1;
};

struct Generated {
  Scenario scenario;
  double closestStarts = 0.0;  // the distance between the closest two starts
};

// Throws UsageError naming the option (--count, --sphere-radius, ...) that made a scenario every
// command would refuse, and what was expected.
Generated generateScenario(const GenerateSpec& spec);

}  // namespace findpath
