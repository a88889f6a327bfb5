// The ranks of an MPI launch (mpirun -np K findpath sweep ..., srun --mpi=pmix findpath ...):
// rank 0 hands out runs one at a time to the others as they ask and writes every output; the
// others only compute. Built where CMake finds MPI; otherwise, and when findpath was not started
// by an MPI launcher, there is one rank and nothing changes.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace findpath {

class Ranks {
 public:
  // Initialises MPI if this process was started by mpirun or srun (their environment says so).
  Ranks();
  ~Ranks();
  Ranks(const Ranks&) = delete;
  Ranks& operator=(const Ranks&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }
  bool distributed() const { return size_ > 1; }

  // Rank 0: hands out the runs `todo` to the other ranks, each as soon as it asks, and calls
  // `done(k, result)` for each result as it comes, in the order they come. Throws
  // std::runtime_error with a worker's error message; `stop()` true: hands out no more.
  void serve(const std::vector<long long>& todo,
             const std::function<void(long long, const std::string&)>& done,
             const std::function<bool()>& stop);
  // The other ranks: asks for work until there is none, computing `work(k)` for each k given.
  // An exception's message goes back to rank 0; no result (a run a signal stopped) is neither a
  // result nor a failure there.
  void work(const std::function<std::optional<std::string>(long long)>& work);

  // Ends every rank at once with this exit code (after the error was printed): the others may
  // be waiting for work that will not come.
  [[noreturn]] void abort(int code);

 private:
  int rank_ = 0, size_ = 1;
  bool initialised_ = false;
};

// Whether this build can run under MPI.
bool builtWithMpi();

}  // namespace findpath
