#include "findpath/core/memory.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "findpath/core/format.hpp"
#include "findpath/core/model.hpp"

namespace findpath {

namespace {

std::string compose(const std::string& what, double need, double available,
                    const std::string& expected) {
  return what + " needs about " + formatBytes(need) + ", and findpath uses at most " +
         formatNumber(100.0 * kMemoryShare, 3) + "% of the " + formatBytes(available) +
         " this machine has available; expected " + expected;
}

}  // namespace

MemoryError::MemoryError(std::string field, std::string what, double need, double available,
                         std::string expected, std::string file)
    : std::runtime_error((file.empty() ? "" : file + ": ") + (field.empty() ? "" : field + ": ") +
                         compose(what, need, available, expected)),
      file_(std::move(file)),
      field_(std::move(field)),
      what_(std::move(what)),
      need_(need),
      available_(available),
      expected_(std::move(expected)) {}

std::string MemoryError::message() const {
  return compose(what_, need_, available_, expected_);
}

MemoryError MemoryError::withExpected(const std::string& expected) const {
  return MemoryError(field_, what_, need_, available_, expected, file_);
}

MemoryError MemoryError::inFile(const std::string& file) const {
  return MemoryError(field_, what_, need_, available_, expected_, file);
}

double coverSphereBound(const MeshData& mesh, double maxRadius) {
  // Each split halves a triangle's circumradius about its centroid and makes four; sphereCover
  // splits at most 16 times.
  double count = 0.0;
  for (int t = 0; t < mesh.triangles.rows(); ++t) {
    const Eigen::Vector3d a = mesh.vertices.row(mesh.triangles(t, 0)).transpose();
    const Eigen::Vector3d b = mesh.vertices.row(mesh.triangles(t, 1)).transpose();
    const Eigen::Vector3d c = mesh.vertices.row(mesh.triangles(t, 2)).transpose();
    const Eigen::Vector3d m = (a + b + c) / 3.0;
    double r = std::max({(a - m).norm(), (b - m).norm(), (c - m).norm()});
    int depth = 0;
    while (!(r <= maxRadius) && depth < 16) {
      r *= 0.5;
      ++depth;
    }
    count += std::pow(4.0, depth);
  }
  return count;
}

double trajectorySamples(const Model& model, int sampleEvery) {
  const double steps = std::ceil(model.duration() / model.step());
  return std::floor(steps / std::max(1, sampleEvery)) + 2.0;
}

double trajectoryBytes(const Model& model, int sampleEvery) {
  // Per sample: t, and x, v and u of every object (3 doubles each).
  return trajectorySamples(model, sampleEvery) * (1.0 + 9.0 * model.objectCount()) * 8.0;
}

void requireTrajectoryMemory(const Model& model, int sampleEvery, int copies, double available) {
  const double need = copies * trajectoryBytes(model, sampleEvery);
  if (available <= 0.0 || need <= kMemoryShare * available) return;
  const int n = model.objectCount();
  char samples[32];
  std::snprintf(samples, sizeof samples, "%.0f", trajectorySamples(model, sampleEvery));
  throw MemoryError(
      "duration",
      std::string("keeping ") + samples + " samples of " + std::to_string(n) + " object" +
          (n > 1 ? "s" : "") +
          (copies > 1 ? " for " + std::to_string(copies) + " trajectories at once" : ""),
      need, available, "a shorter duration or a larger step");
}

}  // namespace findpath
