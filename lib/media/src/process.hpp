// The programs media runs (ffmpeg, gnuplot, ffprobe), each through /bin/sh in a process group of
// its own: Ctrl-C at a terminal signals the whole foreground group, and a child that got it would
// die mid-file. findpath alone gets it, finishes what is under way, and closes the child cleanly.
#pragma once

#include <cstdio>
#include <string>

namespace findpath {

// A child whose standard input is a pipe from here.
class PipedChild {
 public:
  // Starts `command`; null stream() if it could not start.
  explicit PipedChild(const std::string& command);
  ~PipedChild();
  PipedChild(const PipedChild&) = delete;
  PipedChild& operator=(const PipedChild&) = delete;
  std::FILE* stream() const { return in_; }
  // Closes its input and waits: the exit status as waitpid gives it, -1 if it never started.
  int close();

 private:
  std::FILE* in_ = nullptr;
  int pid_ = -1;
};

// Runs `command` and returns its standard output (and whatever it redirects there); status as
// waitpid gives it, -1 if it could not start.
std::string captureCommand(const std::string& command, int& status);

}  // namespace findpath
