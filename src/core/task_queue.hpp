// Work handed to a few threads while the caller goes on: the run's images are written so
// while later cases render.
#pragma once
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace glp {

/// Runs submitted tasks on `threads` threads of its own, in the order submitted; with 0
/// threads each task runs inside submit(), on the caller's thread. wait() returns once
/// every task submitted so far has run, and rethrows the first exception a task threw
/// (after it, the tasks not yet started are dropped). The destructor waits too (and
/// swallows the exception: call wait() to see it). Every task queue of the tool runs while
/// GL children are forked, so where that is unsafe (kForkUnsafeAllocator, core/parallel.hpp)
/// it takes no thread of its own, whatever is asked: the tasks run inside submit().
class TaskQueue {
 public:
  explicit TaskQueue(unsigned threads);
  ~TaskQueue();
  TaskQueue(const TaskQueue&) = delete;
  TaskQueue& operator=(const TaskQueue&) = delete;

  void submit(std::function<void()> task);
  void wait();
  unsigned threads() const { return static_cast<unsigned>(pool_.size()); }

 private:
  void loop();
  std::mutex m_;
  std::condition_variable work_, idle_;
  std::deque<std::function<void()>> queue_;
  size_t running_ = 0;
  bool stop_ = false;
  std::exception_ptr error_;
  std::vector<std::thread> pool_;
};

}  // namespace glp
