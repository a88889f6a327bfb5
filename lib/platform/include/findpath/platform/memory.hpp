// How much memory this process can still use: what the app measures before a run, so that the
// core can refuse up front what would not fit (the core only compares).
#pragma once

#include <filesystem>
#include <stdexcept>

namespace findpath {

// A FINDPATH_MEMORY_LIMIT that is not a size.
class MemoryLimitError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Bytes this process can still allocate: /proc/meminfo's MemAvailable, lowered to what the
// cgroup's memory.max leaves, or the value of FINDPATH_MEMORY_LIMIT (bytes, or with a suffix
// K, M, G) if that is smaller. 0 if nothing is known (then nothing is refused). Throws
// MemoryLimitError if FINDPATH_MEMORY_LIMIT is set but not a positive size.
double availableMemory();

// Bytes free for this process on the file system that holds `path` (or its nearest existing
// folder); 0 if unknown.
double availableDisk(const std::filesystem::path& path);

}  // namespace findpath
