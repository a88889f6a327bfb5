// What the command-line tests share: running findpath as a user would, from the source folder,
// and reading what it wrote.
#pragma once

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "support.hpp"

namespace findpath::test {

struct Result {
  int code;
  std::string out, err;
};

// Runs findpath with `args` (shell words) from the source folder, after `prefix` (a wrapper such
// as xvfb-run or VAR=VALUE words).
inline Result run(const std::string& args, const std::string& prefix = "") {
  // ctest runs test cases in parallel processes: one stderr file each.
  const auto errFile = std::filesystem::temp_directory_path() /
                       ("findpath_cli_stderr_" + std::to_string(getpid()) + ".txt");
  const std::string cmd = "cd '" + sourceDir().string() + "' && " + prefix + "'" FINDPATH_EXE "' " +
                          args + " 2>'" + errFile.string() + "'";
  Result r{-1, "", ""};
  FILE* pipe = popen(cmd.c_str(), "r");
  REQUIRE(pipe != nullptr);
  char buf[4096];
  size_t got;
  while ((got = fread(buf, 1, sizeof buf, pipe)) > 0) r.out.append(buf, got);
  const int status = pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = readText(errFile);
  return r;
}

inline void writeText(const std::filesystem::path& file, const std::string& text) {
  std::ofstream(file, std::ios::binary) << text;
}

// Starts findpath with `args` from the source folder in a process group of its own (as a shell
// starts a job), waits until `ready()` holds (or 10 s), sends `sig` to the whole group (as Ctrl-C
// at a terminal does) or, with toGroup false, to findpath alone, and returns the exit status as
// waitpid gives it.
template <class Ready>
int interruptWhen(const std::string& args, Ready ready, int sig = SIGINT, bool toGroup = false) {
  const std::string cmd = "cd '" + sourceDir().string() + "' && exec '" FINDPATH_EXE "' " + args;
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    setpgid(0, 0);
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  setpgid(pid, pid);
  for (int k = 0; k < 400 && !ready(); ++k) usleep(25000);
  kill(toGroup ? -pid : pid, sig);
  int status = 0;
  waitpid(pid, &status, 0);
  return status;
}

// How a user stops a command: Ctrl-C at a terminal signals the whole process group (child
// processes such as ffmpeg included); kill or a scheduler signals findpath alone, with SIGINT or
// SIGTERM. GENERATE(from_range(everyStop())) runs a test case once for each.
struct Stop {
  int sig;
  bool group;
};

inline const std::vector<Stop>& everyStop() {
  static const std::vector<Stop> stops = {{SIGINT, true}, {SIGINT, false}, {SIGTERM, false}};
  return stops;
}

inline std::ostream& operator<<(std::ostream& os, const Stop& s) {
  return os << "signal " << s.sig << (s.group ? " to the process group" : " to findpath");
}

template <class Ready>
int interruptWhen(const std::string& args, Ready ready, const Stop& stop) {
  return interruptWhen(args, ready, stop.sig, stop.group);
}

// findpath with these arguments refuses them as a usage or input error: exit 2, and `message` on
// the error stream. A macro, so that a failure names the test's own line.
#define CHECK_REFUSED(args, message)                                      \
  do {                                                                    \
    const ::findpath::test::Result refused = ::findpath::test::run(args); \
    INFO("findpath " << (args) << "\nstderr: " << refused.err);           \
    CHECK(refused.code == 2);                                             \
    CHECK_THAT(refused.err, Catch::Contains(message));                    \
  } while (false)

// A folder of the temporary folder, empty; each test case uses its own name, so that parallel
// cases never share one.
inline std::filesystem::path freshDir(const char* name) {
  const auto dir = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(dir);
  return dir;
}

// The same folder, created.
inline std::filesystem::path madeDir(const char* name) {
  const auto dir = freshDir(name);
  std::filesystem::create_directories(dir);
  return dir;
}

// A committed scenario with one top-level field's value replaced (as JSON text), written as
// dir/file.
inline std::filesystem::path scenarioWith(const std::string& name, const std::string& field,
                                          const std::string& value,
                                          const std::filesystem::path& dir,
                                          const std::string& file) {
  std::filesystem::create_directories(dir);
  std::string text = readText(scenarioPath(name));
  const std::string key = "\"" + field + "\": ";
  const size_t at = text.find(key);
  const size_t end = text.find_first_of(",\n", at);
  text.replace(at, end - at, key + value);
  writeText(dir / file, text);
  return dir / file;
}

// A scenario of the repository cut to `duration` seconds of simulated time, written into `dir`.
inline std::filesystem::path shortScenario(const std::string& name, const std::string& duration,
                                           const std::filesystem::path& dir) {
  return scenarioWith(name, "duration", duration, dir, "short-" + name + ".json");
}

// The first line of `text` that holds `part` (empty if none), without its newline.
inline std::string lineWith(const std::string& text, const std::string& part) {
  const size_t at = text.find(part);
  if (at == std::string::npos) return "";
  const size_t begin = text.rfind('\n', at);
  const size_t from = begin == std::string::npos ? 0 : begin + 1;
  return text.substr(from, text.find('\n', at) - from);
}

inline std::vector<std::string> csvRows(const std::filesystem::path& file) {
  std::vector<std::string> rows;
  std::istringstream in(readText(file));
  std::string line;
  while (std::getline(in, line)) rows.push_back(line);
  return rows;
}

inline std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) f.push_back(cell);
  return f;
}

}  // namespace findpath::test
