// A run's samples streamed to disk as the run goes, so that a trajectory never has to fit in
// memory: CSV (one row per sample and object) or NumPy's .npy, which NumPy and pandas read
// without any parser of ours:
//   x = np.load("trajectory.npy", mmap_mode="r")  # shape (samples, objects, 9):
//                                                 # x, y, z, vx, vy, vz, ux, uy, uz
//   t = np.load("time.npy")                       # shape (samples,)
// Written through temporaries and renamed when finished: whole or absent.
#pragma once

#include <condition_variable>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "findpath/core/model.hpp"
#include "findpath/core/trajectory.hpp"
#include "findpath/io/output.hpp"

namespace findpath {

enum class TrajectoryFormat { Csv, Npy, None };
const char* toString(TrajectoryFormat format);
// The file(s) of a format in a run's folder: "trajectory.csv", "trajectory.npy and time.npy".
std::string trajectoryFiles(TrajectoryFormat format);
// Bytes the file(s) of a run of these samples will take (CSV: about 150 a row).
double trajectoryFileBytes(TrajectoryFormat format, const Model& model, double samples);

// Keeps every sampleEvery-th step, and the last, in files of DIR. finish() renames them into
// place; destroyed unfinished, the temporaries go. Throws OutputError.
// The bytes go to disk on a thread of their own while the run goes on (a 10,000-object run
// writes 720 KB a sample): the run waits only when a few samples are still unwritten, and a
// failed write is thrown by the next observe() or by finish(). The files are the same bytes as
// written in line.
class TrajectoryFile : public StepObserver {
 public:
  TrajectoryFile(const std::filesystem::path& dir, TrajectoryFormat format, const Model& model,
                 int sampleEvery);
  ~TrajectoryFile() override;
  void observe(const Data& data) override;
  void finish();
  long long samples() const { return samples_; }

 private:
  void write(double t, const Points& x, const Points& v, const Points& u);
  // The writer thread's side: a chunk of the main file (and a sample time for time.npy).
  struct Chunk {
    std::string bytes;
    double t = 0.0;
    bool time = false;
  };
  Chunk freeChunk();       // a chunk to fill (a written one reused)
  void send(Chunk chunk);  // to the writer thread; rethrows its failure
  void drain();            // waits until everything sent is written; rethrows
  void writerLoop();
  void rethrow();
  std::string stream();  // the writer thread's: the written bytes on their way to the disk
  // The main file's bytes the writer thread has written, has started on their way to the disk,
  // and has seen there and dropped from the page cache (offsets in the file, its header
  // included).
  long long written_ = 0, started_ = 0, dropped_ = 0;
  bool streaming_ = true;  // false where the file system does not take the hints
  TrajectoryFormat format_;
  const Model& model_;
  int every_;
  std::unique_ptr<AtomicFile> main_, time_;
  std::FILE* out_ = nullptr;
  std::FILE* times_ = nullptr;
  long long step_ = 0, samples_ = 0;
  bool pending_ = false;
  double lastT_ = 0.0;
  Points lastX_, lastV_, lastU_;
  std::vector<std::string> names_;  // the objects' names as CSV cells
  // The queue to the writer thread, at most kQueued chunks, and the chunks it has written.
  std::mutex m_;
  std::condition_variable ready_, room_;
  std::deque<Chunk> queue_;
  std::vector<Chunk> spare_;
  bool busy_ = false, closing_ = false;
  std::string failure_;
  Chunk csvChunk_;  // CSV rows not yet sent
  std::thread writer_;
};

}  // namespace findpath
