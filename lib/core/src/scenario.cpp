#include "findpath/core/scenario.hpp"

namespace findpath {

namespace {
std::string describe(const std::string& file, const std::string& field, const std::string& msg) {
  std::string out;
  if (!file.empty()) out += file + ": ";
  if (!field.empty()) out += field + ": ";
  return out + msg;
}
}  // namespace

ScenarioError::ScenarioError(std::string file, std::string field, std::string message)
    : std::runtime_error(describe(file, field, message)),
      file_(std::move(file)),
      field_(std::move(field)),
      message_(std::move(message)) {}

ScenarioError ScenarioError::inFile(const std::string& file) const {
  return ScenarioError(file, field_, message_);
}

const char* toString(ControllerKind kind) {
  return kind == ControllerKind::Gradient ? "gradient" : "paper";
}

const char* toString(AvoidanceKind kind) {
  return kind == AvoidanceKind::Point ? "point" : "solid";
}

const char* toString(IntegratorKind kind) {
  return kind == IntegratorKind::Rk4 ? "rk4" : "adaptive";
}

}  // namespace findpath
