#include "findpath/platform/memory.hpp"

#include <sys/statvfs.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <string>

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

// "8G", "512M", "1000000": bytes; negative if unset.
double limitFromEnvironment() {
  const char* s = std::getenv("FINDPATH_MEMORY_LIMIT");
  if (!s || !*s) return -1.0;
  char* end = nullptr;
  double v = std::strtod(s, &end);
  const double unit = *end == 'K' || *end == 'k'   ? 1024.0
                      : *end == 'M' || *end == 'm' ? 1024.0 * 1024.0
                      : *end == 'G' || *end == 'g' ? 1024.0 * 1024.0 * 1024.0
                                                   : 1.0;
  if (unit > 1.0) ++end;
  if (end == s || *end != '\0' || !(v > 0.0) || !(v < 1e30)) {
    throw MemoryLimitError(std::string("FINDPATH_MEMORY_LIMIT: expected a size in bytes such as "
                                       "4G, 512M or 1000000, got \"") +
                           s + "\"");
  }
  return v * unit;
}

}  // namespace

double availableDisk(const std::filesystem::path& path) {
  std::filesystem::path p = std::filesystem::absolute(path);
  std::error_code ec;
  while (!std::filesystem::exists(p, ec) && p.has_parent_path() && p != p.parent_path()) {
    p = p.parent_path();
  }
  struct statvfs st {};
  if (statvfs(p.c_str(), &st) != 0) return 0.0;
  return static_cast<double>(st.f_bavail) * st.f_frsize;
}

double availableMemory() {
  const double env = limitFromEnvironment();
  double best = memAvailable();
  const double max = readBytes("/sys/fs/cgroup/memory.max");
  const double current = readBytes("/sys/fs/cgroup/memory.current");
  if (max > 0.0 && current >= 0.0) {
    const double left = std::max(0.0, max - current);
    best = best < 0.0 ? left : std::min(best, left);
  }
  if (env > 0.0) best = best < 0.0 ? env : std::min(best, env);
  return std::max(0.0, best);
}

}  // namespace findpath
