// Shared by the tests: where things are, and scenarios built in code.
#pragma once

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "findpath/core/scenario.hpp"

namespace findpath::test {

inline std::filesystem::path sourceDir() {
  return FINDPATH_SOURCE_DIR;
}
inline std::filesystem::path scenarioPath(const std::string& name) {
  return sourceDir() / "assets" / "scenarios" / (name + ".json");
}

inline std::string readText(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Whether `text` matches `pattern`, in which each '*' stands for any run of characters (and
// nothing else is special: brackets and dots are themselves).
inline bool globMatch(const std::string& pattern, const std::string& text) {
  size_t p = 0, t = 0, star = std::string::npos, resume = 0;
  while (t < text.size()) {
    if (p < pattern.size() && pattern[p] == '*') {
      star = p++;
      resume = t;
    } else if (p < pattern.size() && pattern[p] == text[t]) {
      ++p;
      ++t;
    } else if (star != std::string::npos) {
      p = star + 1;
      t = ++resume;
    } else {
      return false;
    }
  }
  while (p < pattern.size() && pattern[p] == '*') ++p;
  return p == pattern.size();
}

// A committed data file of the tests (tests/data/), whole; a missing one is an error naming it.
inline std::string dataFile(const std::string& name) {
  const std::filesystem::path file = sourceDir() / "tests" / "data" / name;
  if (!std::filesystem::is_regular_file(file)) {
    throw std::runtime_error(file.string() + ": missing test data file (see tests/data/README.md)");
  }
  return readText(file);
}

// The cases of tests/data/liapunov.json (derived with sympy, independently of this code).
inline nlohmann::json liapunovVectors() {
  return nlohmann::json::parse(dataFile("liapunov.json"));
}

// A vector case as scenario JSON text: its own keys plus a name, a duration and a step.
inline std::string vectorCaseScenario(const nlohmann::json& c, const std::string& controller) {
  nlohmann::json sc = {
      {"name", "vector"},         {"duration", 1.0},        {"step", 0.01},
      {"alpha", c["alpha"]},      {"beta", c["beta"]},      {"avoidance", c["avoidance"]},
      {"controller", controller}, {"objects", c["objects"]}};
  if (c.contains("obstacles")) sc["obstacles"] = c["obstacles"];
  return sc.dump();
}

// A scenario with no objects yet: its name, time span and fixed step, and default alpha and beta.
inline Scenario bareScenario(const std::string& name, double duration, double step,
                             double alpha = 0.0, double beta = 0.0) {
  Scenario sc;
  sc.name = name;
  sc.duration = duration;
  sc.step = step;
  sc.alpha = alpha;
  sc.beta = beta;
  return sc;
}

// Errors (or deviations) measured at steps halved one after another: each against the one before
// within [low, high], as an order p shows 2^p (16 for RK4, 32 for Dormand-Prince's fifth order).
inline void checkHalvingRatios(const std::vector<double>& errors, double low, double high) {
  for (size_t k = 1; k < errors.size(); ++k) {
    const double ratio = errors[k - 1] / errors[k];
    INFO("step halved: " << errors[k - 1] << " -> " << errors[k] << ", ratio " << ratio);
    CHECK(ratio > low);
    CHECK(ratio < high);
  }
}

}  // namespace findpath::test
