// core/task_queue.hpp: the tasks run (in order with one thread, inside submit with none),
// wait() waits for all of them and rethrows the first error, after which nothing new starts.
#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include "core/parallel.hpp"
#include "core/task_queue.hpp"

namespace glp {
namespace {

TEST(TaskQueue, RunsEveryTaskBeforeWaitReturns) {
  for (unsigned threads : {0u, 1u, 2u, 4u}) {
    TaskQueue q(threads);
    std::atomic<int> sum{0};
    for (int i = 1; i <= 100; ++i) q.submit([&sum, i] { sum += i; });
    q.wait();
    EXPECT_EQ(sum.load(), 5050) << threads;
    // No thread of its own where forking is unsafe (sanitized builds), whatever is asked.
    EXPECT_EQ(q.threads(), kForkUnsafeAllocator ? 0u : threads);
  }
}

TEST(TaskQueue, OneThreadRunsThemInOrderAndNoneRunsThemInsideSubmit) {
  std::vector<int> order;
  std::mutex m;
  {
    TaskQueue q(1);
    for (int i = 0; i < 50; ++i) q.submit([&, i] {
      std::lock_guard<std::mutex> lk(m);
      order.push_back(i);
    });
    q.wait();
  }
  ASSERT_EQ(order.size(), 50u);
  for (int i = 0; i < 50; ++i) EXPECT_EQ(order[size_t(i)], i);
  TaskQueue inline_queue(0);
  const std::thread::id caller = std::this_thread::get_id();
  std::thread::id ran;
  bool done = false;
  inline_queue.submit([&] {
    ran = std::this_thread::get_id();
    done = true;
  });
  EXPECT_TRUE(done) << "with no threads the task has run when submit returns";
  EXPECT_EQ(ran, caller);
}

TEST(TaskQueue, WaitRethrowsTheFirstErrorAndLaterTasksDoNotStart) {
  for (unsigned threads : {0u, 1u}) {
    TaskQueue q(threads);
    std::atomic<int> after{0};
    q.submit([] { throw std::runtime_error("first"); });
    q.submit([] { throw std::runtime_error("second"); });
    q.submit([&] { ++after; });
    try {
      q.wait();
      ADD_FAILURE() << "wait() did not rethrow";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "first") << threads;
    }
    EXPECT_EQ(after.load(), 0) << threads;
    // The error was reported: the queue takes new work again.
    q.submit([&] { ++after; });
    q.wait();
    EXPECT_EQ(after.load(), 1) << threads;
  }
}

TEST(TaskQueue, TheDestructorWaitsForTheTasks) {
  std::atomic<int> done{0};
  {
    TaskQueue q(2);
    for (int i = 0; i < 20; ++i) q.submit([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      ++done;
    });
  }
  EXPECT_EQ(done.load(), 20);
}

}  // namespace
}  // namespace glp
