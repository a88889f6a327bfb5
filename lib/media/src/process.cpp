#include "process.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>

extern char** environ;

namespace findpath {

namespace {

// /bin/sh -c command in a new process group, with fd `stdinFrom` or `stdoutTo` (if >= 0) as its
// standard input or output; the other ends (`closeInChild`) are closed in the child.
int spawnShell(const std::string& command, int stdinFrom, int stdoutTo, int closeInChild) {
  posix_spawn_file_actions_t actions;
  posix_spawnattr_t attr;
  posix_spawn_file_actions_init(&actions);
  posix_spawnattr_init(&attr);
  if (stdinFrom >= 0) posix_spawn_file_actions_adddup2(&actions, stdinFrom, STDIN_FILENO);
  if (stdoutTo >= 0) posix_spawn_file_actions_adddup2(&actions, stdoutTo, STDOUT_FILENO);
  if (closeInChild >= 0) posix_spawn_file_actions_addclose(&actions, closeInChild);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attr, 0);
  const char* argv[] = {"sh", "-c", command.c_str(), nullptr};
  pid_t pid = -1;
  const int err =
      posix_spawn(&pid, "/bin/sh", &actions, &attr, const_cast<char* const*>(argv), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  return err == 0 ? pid : -1;
}

int waitFor(int pid) {
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return status;
}

}  // namespace

PipedChild::PipedChild(const std::string& command) {
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) return;
  pid_ = spawnShell(command, fds[0], -1, fds[1]);
  ::close(fds[0]);
  if (pid_ < 0) {
    ::close(fds[1]);
    return;
  }
  in_ = fdopen(fds[1], "w");
}

PipedChild::~PipedChild() {
  close();
}

int PipedChild::close() {
  if (pid_ < 0) return -1;
  if (in_ != nullptr) std::fclose(in_);
  in_ = nullptr;
  const int status = waitFor(pid_);
  pid_ = -1;
  return status;
}

std::string captureCommand(const std::string& command, int& status) {
  std::string out;
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) {
    status = -1;
    return out;
  }
  const int pid = spawnShell(command, -1, fds[1], fds[0]);
  ::close(fds[1]);
  if (pid < 0) {
    ::close(fds[0]);
    status = -1;
    return out;
  }
  char buf[512];
  for (;;) {
    const ssize_t got = read(fds[0], buf, sizeof buf);
    if (got > 0) {
      out.append(buf, static_cast<size_t>(got));
    } else if (got == 0 || errno != EINTR) {
      break;
    }
  }
  ::close(fds[0]);
  status = waitFor(pid);
  return out;
}

}  // namespace findpath
