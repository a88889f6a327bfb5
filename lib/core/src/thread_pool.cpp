#include "findpath/core/thread_pool.hpp"

#include <algorithm>
#include <chrono>

namespace findpath {

namespace {

// How long a thread that has finished its part spins for the next job (or a caller for the
// others' parts) before it sleeps: waking a sleeping thread takes tens to hundreds of
// microseconds on a virtual machine, as long as a 10,000-object controller call's half.
constexpr auto kSpin = std::chrono::microseconds(200);

inline void relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

// Spins until done() or kSpin has passed (not at all where the pool has more threads than the
// machine has cores: the spinning thread may hold the core the others wait for); returns done().
template <class Done>
bool spin(Done done, bool allowed) {
  if (!allowed) return done();
  const auto until = std::chrono::steady_clock::now() + kSpin;
  for (int k = 1;; ++k) {
    if (done()) return true;
    relax();
    if (k % 64 == 0 && std::chrono::steady_clock::now() > until) return done();
  }
}

}  // namespace

int resolveThreads(int requested) {
  return requested > 0 ? requested
                       : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

ThreadPool::ThreadPool(int threads, Split split)
    : size_(resolveThreads(threads)),
      split_(split),
      spin_(static_cast<unsigned>(size_) <= std::max(1u, std::thread::hardware_concurrency())) {
  try {
    for (int k = 1; k < size_; ++k) threads_.emplace_back(&ThreadPool::worker, this, k);
  } catch (...) {
    // The threads started so far are joined, not left to terminate the process.
    {
      std::lock_guard lock(m_);
      stop_ = true;
    }
    start_.notify_all();
    for (std::thread& t : threads_) t.join();
    throw;
  }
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
    auto ready = [&] {
      return stop_.load(std::memory_order_acquire) ||
             generation_.load(std::memory_order_acquire) != seen;
    };
    if (!spin(ready, spin_)) {
      std::unique_lock lock(m_);
      start_.wait(lock, ready);
    }
    if (stop_.load(std::memory_order_acquire)) return;
    // task_ and tasks_ were written before the generation that published them.
    seen = generation_.load(std::memory_order_acquire);
    runTasks(index, tasks_, *task_);
    if (pending_.fetch_sub(1, std::memory_order_acq_rel) == 1) {
      std::lock_guard lock(m_);  // a caller that sleeps checks pending_ under the lock
      done_.notify_one();
    }
  }
}

// Tasks first, first + size_, ... of the job; the first exception any of them throws is kept
// for the caller (the thread's other tasks still run, so that every part of the job ends).
void ThreadPool::runTasks(int first, int tasks, const std::function<void(int)>& task) {
  for (int k = first; k < tasks; k += size_) {
    try {
      task(k);
    } catch (...) {
      std::lock_guard lock(m_);
      if (!error_) error_ = std::current_exception();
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
    error_ = nullptr;
    pending_.store(size_ - 1, std::memory_order_relaxed);
    generation_.fetch_add(1, std::memory_order_release);
  }
  start_.notify_all();
  runTasks(0, tasks, task);
  auto done = [&] { return pending_.load(std::memory_order_acquire) == 0; };
  if (!spin(done, spin_)) {
    std::unique_lock lock(m_);
    done_.wait(lock, done);
  }
  std::exception_ptr error;
  {
    std::lock_guard lock(m_);
    std::swap(error, error_);
  }
  if (error) std::rethrow_exception(error);
}

Partition Partition::uniform(int n, int parts) {
  Partition p;
  parts = std::max(1, parts);
  p.bounds.resize(parts + 1);
  for (int t = 0; t <= parts; ++t)
    p.bounds[t] = static_cast<int>(static_cast<long long>(n) * t / parts);
  return p;
}

int partsFor(const ThreadPool* pool, long long items, long long grain) {
  if (pool == nullptr || pool->size() <= 1 || items <= 1) return 1;
  const long long most = std::min<long long>(pool->size(), items);
  if (pool->split() == ThreadPool::Split::Always) return static_cast<int>(most);
  return static_cast<int>(std::clamp<long long>(items / std::max(1LL, grain), 1, most));
}

void parallelFor(ThreadPool* pool, const Partition& partition,
                 const std::function<void(int, int, int)>& f) {
  const int parts = partition.parts();
  if (parts <= 1 || pool == nullptr) {
    for (int p = 0; p < parts; ++p) f(partition.begin(p), partition.end(p), p);
    return;
  }
  pool->run(parts, [&](int p) { f(partition.begin(p), partition.end(p), p); });
}

void parallelFor(ThreadPool* pool, int n, long long grain,
                 const std::function<void(int, int, int)>& f) {
  parallelFor(pool, Partition::uniform(n, partsFor(pool, n, grain)), f);
}

}  // namespace findpath
