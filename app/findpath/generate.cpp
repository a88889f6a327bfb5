// findpath generate: scenarios of any size, written as schema-1 JSON: the antipodal swap on a
// sphere (RVO2-3D's benchmark) or a ring, a lattice, random points.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <limits>

#include "commands.hpp"
#include "findpath/core/format.hpp"
#include "findpath/core/model.hpp"
#include "findpath/core/synthetic.hpp"
#include "findpath/io/output.hpp"
#include "findpath/io/scenario_json.hpp"
#include "findpath/platform/memory.hpp"
#include "generate.hpp"

namespace findpath {

namespace {

struct GenerateArgs {
  GenerateSpec spec;
  std::string out;
  bool quiet = false;
};

// Bytes a scenario of this many objects takes while generated, written and then run (about a
// kilobyte an object over all of it, measured from the JSON and the model).
constexpr double kBytesPerObject = 4096.0;

// Under limits: the shipped sphere-swap-limited's gains and samples (docs/vehicle-limits.md:
// the generator's gains 6, tuned for unbounded controls, ask more than a vehicle can brake, and
// left 9,151 of 10,000 objects moving at 600 s), and a duration of at least 3 times the least
// time the farthest trip takes at the limits (the shipped swap arrives at 1.9 times it), in whole
// tens of seconds, and never shorter than the kind's own duration.
constexpr double kLimitedGain = 0.4;
constexpr double kLimitedStep = 0.125;
constexpr double kLimitedDurationFactor = 3.0;

// The least time a trip of `distance` takes from rest to rest at top speed `speed` and largest
// acceleration `push` (either infinite: none): covered at the top speed, or accelerating half
// the way and braking the other half.
double leastTripTime(double distance, double speed, double push) {
  const double cruising = std::isfinite(speed) ? distance / speed : 0.0;
  const double pushed = std::isfinite(push) ? 2.0 * std::sqrt(distance / push) : 0.0;
  return std::max(cruising, pushed);
}

// Under an acceleration limit the barriers count braking distances and are added to L
// (braking.hpp), so they reach no farther than this share of the closest gap at the targets:
// L is 0 with every object home.
constexpr double kHomeGapShare = 0.85;
// ... and no farther than this share of the smallest object's radius: past its braking distance an
// object needs little room to turn, and a longer reach slows the crowd. Measured 2026-12-24 on
// `generate sphere-swap --count 800 --max-speed 2 --max-acceleration 2` (targets 7.9 apart), range
// 6.74 (the gap's share): makespan 162.4 s, flowtime 113 853 s, 58.9 s of wall time; 2: 154.1 s,
// 109 125 s; 1: 147.2 s, 106 263 s; 0.5 (a third of the radius 1.5): 147.9 s, 105 737 s, 10.5 s;
// 0.25: 146.5 s, 105 515 s, 21.1 s (stiffer). RVO2-3D's ORCA on the same agents: 149.4 s,
// 105 227 s, with up to 623 pairs overlapping.
constexpr double kRadiusRangeShare = 1.0 / 3.0;

void settleForLimits(Scenario& sc, bool rangeGiven) {
  const double speed = sc.maxSpeed > 0.0 ? sc.maxSpeed : std::numeric_limits<double>::infinity();
  const double push =
      sc.maxAcceleration > 0.0 ? sc.maxAcceleration : std::numeric_limits<double>::infinity();
  double least = 0.0;
  for (const ObjectSpec& o : sc.objects)
    least = std::max(least, leastTripTime((o.target.center - o.position).norm(), speed, push));
  sc.alpha = sc.beta = kLimitedGain;
  sc.step = kLimitedStep;
  if (sc.maxAcceleration > 0.0 && !rangeGiven && sc.objects.size() > 1) {
    double largest = 0.0, smallest = std::numeric_limits<double>::infinity();
    for (const ObjectSpec& o : sc.objects) {
      largest = std::max(largest, o.radius);
      smallest = std::min(smallest, o.radius);
    }
    const double gap = closestTargets(sc) - 2.0 * largest;
    if (gap > 0.0) sc.interactionRange = std::min(sc.interactionRange, kHomeGapShare * gap);
    sc.interactionRange = std::min(sc.interactionRange, kRadiusRangeShare * smallest);
  }
  // Whole tens of seconds, and never shorter than the kind's own duration (60 s, the lattice 40).
  sc.duration =
      std::max(sc.duration, 10.0 * std::ceil(kLimitedDurationFactor * least / 10.0 - 1e-9));
  sc.description += "; under limits: gains " + formatNumber(kLimitedGain) + ", samples every " +
                    formatNumber(kLimitedStep) + " s, " + formatNumber(sc.duration) +
                    " s (at least 3 times the least time of the farthest trip, " +
                    formatNumber(least, 4) + " s)";
}

}  // namespace

Generated generateScenario(const GenerateSpec& a) {
  requireMemory("--count", a.count, "objects", kBytesPerObject, "fewer");
  if (a.kind == "random" && a.count < 2) {
    throw UsageError("--count",
                     "random sends each object to another object's start, so it needs at least 2; "
                     "got " +
                         std::to_string(a.count) +
                         " (sphere-swap and ring-swap send a single object across)");
  }
  const SwarmSpec spec{.count = a.count,
                       .objectRadius = a.objectRadius,
                       .size = a.sphereRadius,
                       .seed = a.seed,
                       .interactionRange = a.range};
  const bool rings = a.layout == "rings";
  if (rings && a.kind != "sphere-swap") {
    throw UsageError("--layout",
                     "rings is RVO2-3D's layout of the sphere swap; expected it with "
                     "sphere-swap only, got " +
                         a.kind);
  }
  if (rings && a.countGiven) {
    throw UsageError("--count",
                     "the rings place their own objects (637 at spacing 3.2 on a "
                     "sphere of radius 100); expected --spacing and --sphere-radius "
                     "instead of --count");
  }
  Scenario sc = rings                     ? sphereSwapRings(spec, a.spacing)
                : a.kind == "sphere-swap" ? sphereSwap(spec)
                : a.kind == "ring-swap"   ? ringSwap(spec)
                : a.kind == "random"      ? randomSwarm(spec)
                                          : latticeSwarm(spec);
  if (a.maxSpeed > 0.0) sc.maxSpeed = a.maxSpeed;
  if (a.maxAcceleration > 0.0) sc.maxAcceleration = a.maxAcceleration;
  if (a.maxAcceleration > 0.0 && !(a.maxSpeed > 0.0)) {
    throw UsageError("--max-acceleration",
                     "a largest acceleration needs a top speed too (--max-speed): the avoidance "
                     "counts each object's braking distance, which grows with its speed");
  }
  if (sc.maxSpeed > 0.0 || sc.maxAcceleration > 0.0) settleForLimits(sc, a.range > 0.0);
  // What every command would refuse to load, refused here with the option that made it.
  try {
    checkScenarioRanges(sc, "");
    // A duration the limits stretched past what a run can count (--max-speed 1e-9: 6e11 s).
    if (sc.maxSpeed > 0.0 || sc.maxAcceleration > 0.0) {
      try {
        requireStepCount(sc.duration, sc.step);
      } catch (const ScenarioError&) {
        throw ScenarioError("", "duration",
                            formatNumber(sc.duration) +
                                " s (3 times the farthest trip at the limits) " + "in steps of " +
                                formatNumber(sc.step) +
                                " s is more steps than a run can count; expected larger limits");
      }
    }
  } catch (const ScenarioError& e) {
    const std::string& f = e.field();
    const bool length = f.find("radius") != std::string::npos;
    throw UsageError(f == "interaction_range"                           ? "--range"
                     : f == "max_speed"                                 ? "--max-speed"
                     : f == "max_acceleration"                          ? "--max-acceleration"
                     : f == "duration" && a.maxSpeed > 0.0              ? "--max-speed"
                     : f == "duration"                                  ? "--max-acceleration"
                     : rings && f.find("position") != std::string::npos ? "--spacing"
                     : length || a.sphereRadius == 0.0                  ? "--object-radius"
                                                                        : "--sphere-radius",
                     "the scenario's " + f + " would be out of range: " + e.message());
  }
  // Objects that start overlapping (as solids) would be refused by every command.
  const double spacing = closestStarts(sc);
  double largest = 0.0;
  for (const ObjectSpec& o : sc.objects) largest = std::max(largest, o.radius);
  if (sc.objects.size() > 1 && !(spacing > 2.0 * largest)) {
    throw UsageError(a.sphereRadius > 0.0 ? "--sphere-radius" : "--object-radius",
                     "with " + std::to_string(a.count) + " objects of radius " +
                         formatNumber(largest) + " the closest starts are " +
                         formatNumber(spacing) + " apart and the spheres overlap; expected a " +
                         "larger --sphere-radius, or fewer or smaller objects");
  }
  return {std::move(sc), spacing};
}

namespace {

int generate(const GenerateArgs& args) {
  const GenerateSpec& a = args.spec;
  const Generated made = generateScenario(a);
  const Scenario& sc = made.scenario;
  const double spacing = made.closestStarts;
  const std::string text = scenarioToJson(sc);
  // --out names the file, or a folder (existing, or written with a trailing '/') to hold it.
  std::filesystem::path file = args.out.empty() ? sc.name + ".json" : args.out;
  if (!args.out.empty() && (args.out.back() == '/' || std::filesystem::is_directory(file)))
    file /= sc.name + ".json";
  if (file.has_parent_path()) prepareOutputDir(file.parent_path());
  writeFileAtomic(file, text);
  if (!args.quiet) {
    std::cout << "wrote " << file.string() << ": "
              << sc.description.substr(sc.description.find(':') + 2)
              << (sc.objects.size() > 1 ? "; closest starts " + formatNumber(spacing) + " apart"
                                        : std::string())
              << "\n";
  }
  return kExitOk;
}

}  // namespace

Command addGenerate(CLI::App& app) {
  auto args = std::make_shared<GenerateArgs>();
  GenerateSpec& a = args->spec;
  CLI::App* cmd = app.add_subcommand(
      "generate",
      "Write a generated scenario (schema 1): sphere-swap (objects on a sphere, each to the "
      "point opposite), ring-swap, lattice or random, with the local L, solid avoidance and the "
      "adaptive integrator");
  exitCodes(cmd, "0 written; 2 bad input or usage, or a file that cannot be written.");
  cmd->add_option("kind", a.kind, "sphere-swap, ring-swap, lattice or random")
      ->required()
      ->check(oneOf({"sphere-swap", "ring-swap", "lattice", "random"}));
  cmd->add_option("--count", a.count, "Objects (default 800)")
      ->check(wholeWithin(1, kMostGeneratedObjects));
  cmd->add_option("--sphere-radius", a.sphereRadius,
                  "Radius of the sphere or ring, or half side of the random box or the lattice "
                  "(default: about 8 object radii between neighbours, at least 100 for a sphere; "
                  "a lattice spacing of 10 for objects of radius 1.5)")
      ->check(atLeast(0.0, true));
  cmd->add_option("--object-radius", a.objectRadius, "Radius of each object (default 1.5)")
      ->check(atLeast(0.0, true));
  cmd->add_option("--range", a.range, "The local L's interaction range (default: 8 object radii)")
      ->check(atLeast(0.0, true));
  cmd->add_option("--seed", a.seed, "Seed of random and lattice (default 1)")
      ->check(wholeWithin(0, std::numeric_limits<std::uint64_t>::max()));
  cmd->add_option("--layout", a.layout,
                  "sphere-swap only: fibonacci (default: --count objects spread evenly) or rings "
                  "(RVO2-3D's examples/Sphere.cc: rings 0.1 rad apart, the objects of a ring of "
                  "radius r at angles 2 pi S / r apart; one that would overlap an earlier one is "
                  "left out)")
      ->check(oneOf({"fibonacci", "rings"}));
  cmd->add_option("--spacing", a.spacing,
                  "The rings' S (default 3.2: 637 objects on a sphere of radius 100, the closest "
                  "3.40 apart; RVO2-3D's example uses 2.5, where its objects start overlapping)")
      ->check(atLeast(0.0, true));
  cmd->add_option(
         "--max-speed", a.maxSpeed,
         "Every object's top speed, scene units/s (the scenario's max_speed; default: "
         "none). With it or --max-acceleration the gains are 0.4, the samples 0.125 s "
         "apart and the duration at least 3 times the farthest trip's least time at the limits "
         "(docs/vehicle-limits.md)")
      ->check(atLeast(0.0, true));
  cmd->add_option("--max-acceleration", a.maxAcceleration,
                  "Every object's largest acceleration, scene units/s^2 (max_acceleration; "
                  "default: none)")
      ->check(atLeast(0.0, true));
  cmd->add_option("--out", args->out,
                  "The file to write, or a folder for <name>.json (default: <name>.json here)");
  cmd->add_flag("-q,--quiet", args->quiet, "Print nothing but errors");
  return {cmd, [args, cmd] {
            args->spec.countGiven = cmd->count("--count") > 0;
            return generate(*args);
          }};
}

}  // namespace findpath
