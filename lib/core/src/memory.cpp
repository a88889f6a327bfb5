#include "findpath/core/memory.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "findpath/core/model.hpp"
#include "findpath/core/rk4.hpp"

namespace findpath {

namespace {

// A number of bytes in a file such as memory.max; negative if absent or "max".
double readBytes(const char* file) {
  std::ifstream in(file);
  std::string word;
  if (!(in >> word) || word == "max") return -1.0;
  char* end = nullptr;
  const double v = std::strtod(word.c_str(), &end);
  return end && *end == '\0' ? v : -1.0;
}

double memAvailable() {
  std::ifstream in("/proc/meminfo");
  std::string key, unit;
  double value = 0.0;
  while (in >> key >> value) {
    std::getline(in, unit);
    if (key == "MemAvailable:") return value * 1024.0;  // kB
  }
  return -1.0;
}

// "8G", "512M", "1000000": bytes; negative if unset or unreadable.
double limitFromEnvironment() {
  const char* s = std::getenv("FINDPATH_MEMORY_LIMIT");
  if (!s || !*s) return -1.0;
  char* end = nullptr;
  double v = std::strtod(s, &end);
  if (end == s || !(v > 0.0)) return -1.0;
  switch (*end) {
    case 'K':
    case 'k':
      v *= 1024.0;
      ++end;
      break;
    case 'M':
    case 'm':
      v *= 1024.0 * 1024.0;
      ++end;
      break;
    case 'G':
    case 'g':
      v *= 1024.0 * 1024.0 * 1024.0;
      ++end;
      break;
    default:
      break;
  }
  return *end == '\0' ? v : -1.0;
}

}  // namespace

double availableMemory() {
  double best = memAvailable();
  const double max = readBytes("/sys/fs/cgroup/memory.max");
  const double current = readBytes("/sys/fs/cgroup/memory.current");
  if (max > 0.0 && current >= 0.0) {
    const double left = std::max(0.0, max - current);
    best = best < 0.0 ? left : std::min(best, left);
  }
  const double env = limitFromEnvironment();
  if (env > 0.0) best = best < 0.0 ? env : std::min(best, env);
  return std::max(0.0, best);
}

std::string formatBytes(double bytes) {
  const char* units[] = {"bytes", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  int u = 0;
  while (bytes >= 1024.0 && u < 6) {
    bytes /= 1024.0;
    ++u;
  }
  char buf[64];
  if (u == 0) {
    std::snprintf(buf, sizeof buf, "%.0f bytes", bytes);
  } else {
    std::snprintf(buf, sizeof buf, bytes < 10.0 ? "%.1f %s" : "%.0f %s", bytes, units[u]);
  }
  return buf;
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

void requireTrajectoryMemory(const Model& model, int sampleEvery, int copies, double available,
                             MemoryRemedy remedy) {
  const double need = copies * trajectoryBytes(model, sampleEvery);
  if (available <= 0.0 || need <= kMemoryShare * available) return;
  const int n = model.objectCount();
  char samples[32];
  std::snprintf(samples, sizeof samples, "%.0f", trajectorySamples(model, sampleEvery));
  std::ostringstream msg;
  msg << "keeping " << samples << " samples of " << n << " object" << (n > 1 ? "s" : "")
      << (copies > 1 ? " for " + std::to_string(copies) + " trajectories at once" : std::string())
      << " needs about " << formatBytes(need) << ", and findpath uses at most 80% of the "
      << formatBytes(available)
      << " this machine has available; expected a shorter duration or a larger step";
  const double perSample = (1.0 + 9.0 * n) * 8.0;
  if (remedy == MemoryRemedy::SampleEvery) {
    // The smallest K for which the samples fit.
    const double fit = kMemoryShare * available / (copies * perSample) - 2.0;
    const double steps = std::ceil(model.duration() / model.step());
    if (fit >= 2.0 && steps / fit < 2e9) {
      msg << ", or keep every K-th step with --sample-every " << std::ceil(steps / fit);
    }
  } else if (remedy == MemoryRemedy::Jobs) {
    // Two trajectories a run.
    const double runs =
        std::floor(kMemoryShare * available / (2.0 * trajectoryBytes(model, sampleEvery)));
    if (runs >= 1.0) msg << ", or fewer runs at once with --jobs " << runs;
  }
  throw ScenarioError("", "duration", msg.str());
}

}  // namespace findpath
