#include "core/task_queue.hpp"

#include "core/parallel.hpp"

namespace glp {

TaskQueue::TaskQueue(unsigned threads) {
  if (kForkUnsafeAllocator) threads = 0;
  for (unsigned t = 0; t < threads; ++t) pool_.emplace_back([this] { loop(); });
}

TaskQueue::~TaskQueue() {
  {
    std::unique_lock<std::mutex> lk(m_);
    idle_.wait(lk, [&] { return queue_.empty() && running_ == 0; });
    stop_ = true;
  }
  work_.notify_all();
  for (std::thread& t : pool_) t.join();
}

void TaskQueue::submit(std::function<void()> task) {
  if (pool_.empty()) {
    if (error_) return;
    try {
      task();
    } catch (...) {
      error_ = std::current_exception();
    }
    return;
  }
  {
    std::lock_guard<std::mutex> lk(m_);
    if (error_) return;  // a task failed: nothing new starts
    queue_.push_back(std::move(task));
  }
  work_.notify_one();
}

void TaskQueue::wait() {
  std::exception_ptr e;
  {
    std::unique_lock<std::mutex> lk(m_);
    idle_.wait(lk, [&] { return queue_.empty() && running_ == 0; });
    e = error_;
    error_ = nullptr;
  }
  if (e) std::rethrow_exception(e);
}

void TaskQueue::loop() {
  std::unique_lock<std::mutex> lk(m_);
  for (;;) {
    work_.wait(lk, [&] { return stop_ || !queue_.empty(); });
    if (queue_.empty()) return;  // stopping
    std::function<void()> task = std::move(queue_.front());
    queue_.pop_front();
    ++running_;
    lk.unlock();
    std::exception_ptr e;
    try {
      task();
    } catch (...) {
      e = std::current_exception();
    }
    task = nullptr;
    lk.lock();
    --running_;
    if (e && !error_) {
      error_ = e;
      queue_.clear();
    }
    if (queue_.empty() && running_ == 0) idle_.notify_all();
  }
}

}  // namespace glp
