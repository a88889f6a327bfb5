#include "findpath/core/thread_pool.hpp"

#include <algorithm>

namespace findpath {

int resolveThreads(int requested) {
  return requested > 0 ? requested
                       : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

ThreadPool::ThreadPool(int threads) : size_(resolveThreads(threads)) {
  for (int k = 1; k < size_; ++k) threads_.emplace_back(&ThreadPool::worker, this, k);
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard lock(m_);
    stop_ = true;
  }
  start_.notify_all();
  for (std::thread& t : threads_) t.join();
}

void ThreadPool::worker(int index) {
  long long seen = 0;
  for (;;) {
    const std::function<void(int)>* task;
    int tasks;
    {
      std::unique_lock lock(m_);
      start_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      task = task_;
      tasks = tasks_;
    }
    for (int k = index; k < tasks; k += size_) (*task)(k);
    {
      std::lock_guard lock(m_);
      if (--pending_ == 0) done_.notify_one();
    }
  }
}

void ThreadPool::run(int tasks, const std::function<void(int)>& task) {
  if (size_ == 1 || tasks <= 1) {
    for (int k = 0; k < tasks; ++k) task(k);
    return;
  }
  {
    std::lock_guard lock(m_);
    task_ = &task;
    tasks_ = tasks;
    pending_ = size_ - 1;
    ++generation_;
  }
  start_.notify_all();
  for (int k = 0; k < tasks; k += size_) task(k);
  std::unique_lock lock(m_);
  done_.wait(lock, [&] { return pending_ == 0; });
}

}  // namespace findpath
