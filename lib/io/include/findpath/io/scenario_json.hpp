// Scenario files (JSON, schema version 1) in and out.
#pragma once

#include <filesystem>
#include <string>

#include "findpath/core/scenario.hpp"

namespace findpath {

// Reads and checks a scenario file. Throws ScenarioError naming the file, the JSON path of the
// field and what was expected (malformed JSON: the line and column).
Scenario loadScenario(const std::filesystem::path& file);

// The same from text; `label` names the source in errors; mesh paths are relative to `base`.
Scenario parseScenario(const std::string& text, const std::string& label,
                       const std::filesystem::path& base = {});

// The bounds every number of a scenario must keep, so that L, its gradient and the grids stay
// finite and resolved in doubles: every magnitude at most kLargestNumber, every positive quantity
// (a length, a gain, a mass, a time) at least kSmallestNumber, and every length at least
// kSmallestShare of the scene's size. Squares and products of a few such numbers, as L and the
// controller form them, then stay within a double's range (about 1e-308 to 1e308).
constexpr double kLargestNumber = 1e50;
constexpr double kSmallestNumber = 1e-50;
// A double resolves coordinates of magnitude S to about 2.2e-16 S: a length below 1e-12 S would
// be a few thousand of those steps, and lost in the rounding of every move and distance.
constexpr double kSmallestShare = 1e-12;

// Checks those bounds on a scenario however it was made (a file, generated, varied by a sweep);
// throws ScenarioError naming `file`, the field as a JSON path, what was expected and why.
void checkScenarioRanges(const Scenario& scenario, const std::string& file);

// The scenario as schema-1 JSON text, which parseScenario reads back to the same scenario.
std::string scenarioToJson(const Scenario& scenario);

}  // namespace findpath
