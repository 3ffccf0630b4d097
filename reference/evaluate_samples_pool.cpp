// A pool of worker threads, alive for the whole process (evaluate_samples_pool.hpp).
//
// Spawning threads per call cost more than the work on a small scene. The pool runs
// one job at a time; a caller that finds it busy (another thread evaluating) runs its
// job on its own thread. Forked children (src/gl/common_isolate.*) never use it.
#include "reference/evaluate_samples_pool.hpp"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

namespace glp::ref::detail {

namespace {

class Pool {
 public:
  static Pool& instance() {
    static Pool* pool = new Pool;  // never destroyed: workers may sleep until exit
    return *pool;
  }
  unsigned workers() const { return unsigned(threads_.size()); }

  /// Calls part(k) for every k in [0, parts), on up to `threads` threads (the caller
  /// included), and returns when all are done.
  void run(unsigned threads, size_t parts, const std::function<void(size_t)>& part) {
    std::unique_lock<std::mutex> job(job_mutex_, std::try_to_lock);
    if (!job.owns_lock() || threads <= 1 || workers() == 0 || parts <= 1) {
      for (size_t k = 0; k < parts; ++k) part(k);
      return;
    }
    {
      std::lock_guard<std::mutex> lk(m_);
      part_ = &part;
      parts_ = parts;
      next_.store(0);
      done_ = 0;
      wanted_ = std::min<unsigned>(threads - 1, workers());
      ++generation_;
    }
    cv_work_.notify_all();
    const size_t mine = drain();
    std::unique_lock<std::mutex> lk(m_);
    done_ += mine;
    cv_done_.wait(lk, [&] { return done_ == parts_ && active_ == 0; });
    part_ = nullptr;
  }

 private:
  Pool() {
    const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
    for (unsigned t = 0; t + 1 < hw; ++t) threads_.emplace_back([this, t] { loop(t); });
    for (auto& th : threads_) th.detach();
  }
  size_t drain() {
    size_t count = 0;
    for (size_t k; (k = next_.fetch_add(1)) < parts_;) {
      (*part_)(k);
      ++count;
    }
    return count;
  }
  void loop(unsigned t) {
    uint64_t seen = 0;
    for (;;) {
      {
        std::unique_lock<std::mutex> lk(m_);
        cv_work_.wait(lk, [&] { return generation_ != seen && t < wanted_; });
        seen = generation_;
        ++active_;
      }
      const size_t mine = drain();
      {
        std::lock_guard<std::mutex> lk(m_);
        done_ += mine;
        --active_;
      }
      cv_done_.notify_all();
    }
  }

  std::vector<std::thread> threads_;
  std::mutex job_mutex_;  // one job at a time
  std::mutex m_;
  std::condition_variable cv_work_, cv_done_;
  const std::function<void(size_t)>* part_ = nullptr;
  size_t parts_ = 0, done_ = 0;
  unsigned wanted_ = 0, active_ = 0;
  uint64_t generation_ = 0;
  std::atomic<size_t> next_{0};
};

}  // namespace

void runOnPool(unsigned threads, size_t parts, const std::function<void(size_t)>& part) {
  Pool::instance().run(threads, parts, part);
}

}  // namespace glp::ref::detail
