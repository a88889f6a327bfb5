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

ThreadPool::ThreadPool(int threads)
    : size_(resolveThreads(threads)),
      spin_(static_cast<unsigned>(size_) <= std::max(1u, std::thread::hardware_concurrency())) {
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
    const std::function<void(int)>* task = task_;
    const int tasks = tasks_;
    for (int k = index; k < tasks; k += size_) (*task)(k);
    if (pending_.fetch_sub(1, std::memory_order_acq_rel) == 1) {
      std::lock_guard lock(m_);  // a caller that sleeps checks pending_ under the lock
      done_.notify_one();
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
    pending_.store(size_ - 1, std::memory_order_relaxed);
    generation_.fetch_add(1, std::memory_order_release);
  }
  start_.notify_all();
  for (int k = 0; k < tasks; k += size_) task(k);
  auto done = [&] { return pending_.load(std::memory_order_acquire) == 0; };
  if (!spin(done, spin_)) {
    std::unique_lock lock(m_);
    done_.wait(lock, done);
  }
}

}  // namespace findpath
