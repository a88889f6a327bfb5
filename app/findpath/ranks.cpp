#include "ranks.hpp"

#include <chrono>
#include <cstdlib>
#include <stdexcept>
#include <thread>

#ifdef FINDPATH_WITH_MPI
#include <mpi.h>
#endif

namespace findpath {

namespace {

#ifdef FINDPATH_WITH_MPI
// Started by an MPI launcher: OpenMPI's mpirun, or srun with PMIx.
bool launchedByMpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK"}) {
    if (std::getenv(v)) return true;
  }
  return false;
}

enum Tag { kAsk = 1, kResult = 2, kFailed = 3, kAssign = 4, kStopped = 5 };

std::string receiveText(int source, int tag, MPI_Status& status) {
  MPI_Probe(source, tag, MPI_COMM_WORLD, &status);
  int length = 0;
  MPI_Get_count(&status, MPI_CHAR, &length);
  std::string text(static_cast<size_t>(length), '\0');
  MPI_Recv(text.data(), length, MPI_CHAR, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  return text;
}
#endif

}  // namespace

bool builtWithMpi() {
#ifdef FINDPATH_WITH_MPI
  return true;
#else
  return false;
#endif
}

Ranks::Ranks() {
#ifdef FINDPATH_WITH_MPI
  if (!launchedByMpi()) return;
  MPI_Init(nullptr, nullptr);
  initialised_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
#endif
}

Ranks::~Ranks() {
#ifdef FINDPATH_WITH_MPI
  if (initialised_) MPI_Finalize();
#endif
}

void Ranks::abort(int code) {
#ifdef FINDPATH_WITH_MPI
  if (initialised_) MPI_Abort(MPI_COMM_WORLD, code);
#endif
  std::exit(code);
}

void Ranks::serve(const std::vector<long long>& todo,
                  const std::function<void(long long, const std::string&)>& done,
                  const std::function<bool()>& stop) {
#ifdef FINDPATH_WITH_MPI
  size_t next = 0;
  int active = size_ - 1;
  std::string failure;
  // Each message from a worker is a request for work; a result or a failure comes with its run.
  while (active > 0) {
    // Waits without spinning (MPI_Probe polls a core at 100%), so that rank 0 leaves its core
    // to a worker when there are more ranks than cores.
    MPI_Status status;
    int arrived = 0;
    for (;;) {
      MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &arrived, &status);
      if (arrived) break;
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    const int source = status.MPI_SOURCE;
    if (status.MPI_TAG == kAsk) {
      long long ignored = 0;
      MPI_Recv(&ignored, 1, MPI_LONG_LONG, source, kAsk, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    } else {
      long long run = 0;
      MPI_Recv(&run, 1, MPI_LONG_LONG, source, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      MPI_Status textStatus;
      const std::string text = receiveText(source, status.MPI_TAG + 10, textStatus);
      if (status.MPI_TAG == kFailed) {
        if (failure.empty()) failure = "rank " + std::to_string(source) + ": " + text;
      } else if (status.MPI_TAG == kResult) {
        done(run, text);
      }  // kStopped: a signal ended the run there; it gives nothing
    }
    long long assign = -1;
    if (failure.empty() && !stop() && next < todo.size()) assign = todo[next++];
    MPI_Send(&assign, 1, MPI_LONG_LONG, source, kAssign, MPI_COMM_WORLD);
    if (assign < 0) --active;
  }
  if (!failure.empty()) throw std::runtime_error(failure);
#else
  (void)todo, (void)done, (void)stop;
#endif
}

void Ranks::work(const std::function<std::optional<std::string>(long long)>& work) {
#ifdef FINDPATH_WITH_MPI
  long long ask = 0;
  MPI_Send(&ask, 1, MPI_LONG_LONG, 0, kAsk, MPI_COMM_WORLD);
  for (;;) {
    long long k = -1;
    MPI_Recv(&k, 1, MPI_LONG_LONG, 0, kAssign, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (k < 0) return;
    int tag = kResult;
    std::string text;
    try {
      const std::optional<std::string> result = work(k);
      if (result) {
        text = *result;
      } else {
        tag = kStopped;
      }
    } catch (const std::exception& e) {
      tag = kFailed;
      text = e.what();
    }
    MPI_Send(&k, 1, MPI_LONG_LONG, 0, tag, MPI_COMM_WORLD);
    MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, 0, tag + 10, MPI_COMM_WORLD);
  }
#else
  (void)work;
#endif
}

}  // namespace findpath
