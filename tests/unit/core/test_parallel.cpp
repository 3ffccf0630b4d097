// The one parallel loop bounds its own threads: where the allocator is not fork-safe
// (sanitized builds), a caller that asks for several threads gets one, so no command or
// test can fork GL children from a multi-threaded parent there.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

#include "core/parallel.hpp"

using namespace glp;

namespace {

/// The distinct threads that ran f over `n` indices with `jobs` asked for. Each call
/// waits (up to 2 s) until `want` calls are in flight at once, so a loop that has the
/// threads really runs them side by side.
std::set<std::thread::id> threadsUsed(size_t n, unsigned jobs, unsigned want) {
  std::mutex m;
  std::condition_variable cv;
  unsigned inside = 0;
  std::set<std::thread::id> seen;
  parallelFor(n, jobs, [&](size_t) {
    std::unique_lock<std::mutex> lk(m);
    seen.insert(std::this_thread::get_id());
    ++inside;
    cv.notify_all();
    cv.wait_for(lk, std::chrono::seconds(2), [&] { return inside >= want; });
  });
  return seen;
}

}  // namespace

TEST(ParallelFor, BoundsItsThreadsWhereForkingIsUnsafe) {
  const std::set<std::thread::id> used = threadsUsed(4, 2, 2);
  EXPECT_EQ(forkSafeThreads(2), kForkUnsafeAllocator ? 1u : 2u);
  if (kForkUnsafeAllocator) {
    ASSERT_EQ(used.size(), 1u) << "a sanitized build must run the loop on one thread whatever is asked";
    EXPECT_EQ(*used.begin(), std::this_thread::get_id());
  } else {
    EXPECT_EQ(used.size(), 2u) << "two jobs asked for, two threads side by side";
  }
}

TEST(ParallelFor, ZeroOrOneJobRunsInOrderOnThisThread) {
  for (unsigned jobs : {0u, 1u}) {
    std::vector<size_t> order;
    const std::thread::id here = std::this_thread::get_id();
    parallelFor(5, jobs, [&](size_t i) {
      EXPECT_EQ(std::this_thread::get_id(), here);
      order.push_back(i);
    });
    EXPECT_EQ(order, (std::vector<size_t>{0, 1, 2, 3, 4})) << jobs << " jobs";
  }
}

TEST(ParallelFor, RethrowsTheFirstErrorAndStartsNothingAfterIt) {
  for (unsigned jobs : {1u, 2u}) {
    std::atomic<size_t> calls{0};
    EXPECT_THROW(parallelFor(100, jobs,
                             [&](size_t i) {
                               ++calls;
                               if (i == 3) throw std::runtime_error("index 3");
                             }),
                 std::runtime_error)
        << jobs << " jobs";
    // In order on one thread: indices 0 to 3, nothing after the throw.
    if (forkSafeThreads(jobs) == 1) {
      EXPECT_EQ(calls.load(), 4u) << jobs << " jobs";
    }
  }
}
