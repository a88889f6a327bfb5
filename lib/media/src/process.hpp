// Runs a shell command and keeps what it prints: media's helpers (gnuplot, ffprobe) are programs.
#pragma once

#include <cstdio>
#include <string>

namespace findpath {

// Standard output (and whatever the command redirects into it); status as pclose gives it, -1 if
// the command could not start.
inline std::string captureCommand(const std::string& cmd, int& status) {
  std::string out;
  std::FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) {
    status = -1;
    return out;
  }
  char buf[512];
  size_t got;
  while ((got = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, got);
  status = pclose(p);
  return out;
}

}  // namespace findpath
