// The threads of one run, created once and handed to every controller of that run (MuJoCo keeps
// a thread pool per model in the same spirit), instead of threads started on every call; and the
// one rule by which work is split among them (parallelFor).
#pragma once

#include <atomic>
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace findpath {

class ThreadPool {
 public:
  // How parallelFor splits work: by each job's grain (the least work that pays for a thread), or
  // always into one part per thread (tests of determinism at sizes no grain would split).
  enum class Split { ByGrain, Always };

  // threads: how many threads run a job, the caller's included (so threads - 1 are started);
  // 0 = the machine's cores. Throws std::system_error (after joining what it started) if the
  // system refuses a thread.
  explicit ThreadPool(int threads = 0, Split split = Split::ByGrain);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int size() const { return size_; }
  Split split() const { return split_; }

  // Calls task(k) for every k in [0, tasks), task k on thread k % size(), the caller taking
  // k % size() == 0, and returns when all are done; the first exception a task threw is thrown
  // again here, once every task has ended. Which task runs where is fixed, so that a job split
  // into fixed parts gives the same bits for any pool. One job at a time: not for calls from
  // several threads at once, nor from inside a task.
  void run(int tasks, const std::function<void(int)>& task);

 private:
  void worker(int index);
  void runTasks(int first, int tasks, const std::function<void(int)>& task);

  int size_ = 1;
  Split split_ = Split::ByGrain;
  bool spin_ = true;  // no more threads than cores: a thread between jobs may spin
  std::mutex m_;
  std::condition_variable start_, done_;
  const std::function<void(int)>* task_ = nullptr;
  int tasks_ = 0;
  std::exception_ptr error_;  // the first a task of the job under way threw (under m_)
  // A thread between jobs spins a little on these before it sleeps on start_ (or done_).
  std::atomic<long long> generation_{0};
  std::atomic<int> pending_{0};
  std::atomic<bool> stop_{false};
  std::vector<std::thread> threads_;
};

// The number of threads `requested` stands for: itself if > 0, else the machine's cores.
int resolveThreads(int requested);

// Parts of [0, n): part p is [bounds[p], bounds[p + 1]).
struct Partition {
  std::vector<int> bounds = {0, 0};
  int parts() const { return static_cast<int>(bounds.size()) - 1; }
  int begin(int p) const { return bounds[p]; }
  int end(int p) const { return bounds[p + 1]; }
  // [0, n) in `parts` parts of equal size (up to one item): part p is [n p / P, n (p + 1) / P).
  static Partition uniform(int n, int parts);
};

// The one rule for how many parts a job of `items` takes: one per thread of the pool, but none
// smaller than `grain` items (the least work that pays for a thread's start and its caches;
// each job names its own); 1 without a pool. Under Split::Always one per thread (at most one per
// item), whatever the grain.
int partsFor(const ThreadPool* pool, long long items, long long grain);

// f(begin, end, part) for each part, part p on thread p of the pool (the caller's is 0), and
// returns when all are done. The partition depends on its bounds alone, so what each part writes
// for its own items is the same bits for any pool.
void parallelFor(ThreadPool* pool, const Partition& partition,
                 const std::function<void(int, int, int)>& f);
// Over [0, n) in the uniform parts partsFor gives.
void parallelFor(ThreadPool* pool, int n, long long grain,
                 const std::function<void(int, int, int)>& f);

}  // namespace findpath
