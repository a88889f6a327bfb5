// The run's threads and the one rule that splits work among them.
#include <catch2/catch.hpp>

#include <atomic>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

#include "findpath/core/thread_pool.hpp"

using namespace findpath;

TEST_CASE("partsFor: one part per thread, none smaller than the grain, always split on demand",
          "[thread_pool]") {
  ThreadPool three(3), always(3, ThreadPool::Split::Always);
  CHECK(partsFor(nullptr, 1000000, 1) == 1);
  CHECK(partsFor(&three, 999, 1000) == 1);
  CHECK(partsFor(&three, 2000, 1000) == 2);
  CHECK(partsFor(&three, 1000000, 1000) == 3);
  CHECK(partsFor(&always, 5, 1000) == 3);
  CHECK(partsFor(&always, 2, 1000) == 2);
  CHECK(partsFor(&always, 1, 1000) == 1);
  const Partition p = Partition::uniform(10, 3);
  CHECK(p.bounds == std::vector<int>{0, 3, 6, 10});
}

TEST_CASE("parallelFor covers every item once, part p on thread p, and the same for any pool",
          "[thread_pool]") {
  for (int threads : {1, 2, 3, 4}) {
    ThreadPool pool(threads, ThreadPool::Split::Always);
    const int n = 1001;
    std::vector<std::atomic<int>> seen(n);
    std::vector<std::thread::id> where(threads);
    std::mutex m;
    std::set<std::thread::id> ids;
    parallelFor(&pool, n, 1, [&](int begin, int end, int part) {
      for (int i = begin; i < end; ++i) ++seen[i];
      where[part] = std::this_thread::get_id();
      std::lock_guard lock(m);
      ids.insert(std::this_thread::get_id());
    });
    INFO(threads << " threads");
    for (int i = 0; i < n; ++i) REQUIRE(seen[i] == 1);
    // Part 0 is the caller's; every part ran on a thread of its own.
    CHECK(where[0] == std::this_thread::get_id());
    CHECK(static_cast<int>(ids.size()) == threads);
  }
}

TEST_CASE("A task's exception reaches the caller once every part has ended, and the pool goes on",
          "[thread_pool]") {
  ThreadPool pool(3);
  std::atomic<int> ran{0};
  CHECK_THROWS_AS(pool.run(6,
                           [&](int k) {
                             ++ran;
                             if (k == 4) throw std::runtime_error("part 4");
                           }),
                  std::runtime_error);
  CHECK(ran == 6);
  // The next job runs as if nothing happened, many times over.
  for (int job = 0; job < 200; ++job) {
    std::atomic<int> sum{0};
    pool.run(3, [&](int k) { sum += k + 1; });
    REQUIRE(sum == 6);
  }
}
