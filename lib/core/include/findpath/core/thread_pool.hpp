// The threads of one run, created once and handed to every controller of that run (MuJoCo keeps
// a thread pool per model in the same spirit), instead of threads started on every call.
#pragma once

#include <atomic>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace findpath {

class ThreadPool {
 public:
  // threads: how many threads run a job, the caller's included (so threads - 1 are started);
  // 0 = the machine's cores.
  explicit ThreadPool(int threads = 0);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int size() const { return size_; }

  // Calls task(k) for every k in [0, tasks), task k on thread k % size(), the caller taking
  // k % size() == 0, and returns when all are done. Which task runs where is fixed, so that a
  // job split into fixed parts gives the same bits for any pool. One job at a time: not for
  // calls from several threads at once, nor from inside a task.
  void run(int tasks, const std::function<void(int)>& task);

 private:
  void worker(int index);

  int size_ = 1;
  bool spin_ = true;  // no more threads than cores: a thread between jobs may spin
  std::mutex m_;
  std::condition_variable start_, done_;
  const std::function<void(int)>* task_ = nullptr;
  int tasks_ = 0;
  // A thread between jobs spins a little on these before it sleeps on start_ (or done_).
  std::atomic<long long> generation_{0};
  std::atomic<int> pending_{0};
  std::atomic<bool> stop_{false};
  std::vector<std::thread> threads_;
};

// The number of threads `requested` stands for: itself if > 0, else the machine's cores.
int resolveThreads(int requested);

}  // namespace findpath
