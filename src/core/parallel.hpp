// One parallel loop for the whole tool: the evaluators of a case, the sweep's cases,
// the stability catalogue's jobs. Every caller of it forks GL children (each evaluator
// renders in a child process), so the loop itself bounds its threads where forking from a
// multi-threaded parent is unsafe: no caller can ask for more.
#pragma once
#include <cstddef>
#include <functional>

namespace glp {

/// True in builds whose allocator is not fork-safe: GCC 12's (and clang 14's)
/// AddressSanitizer and ThreadSanitizer runtimes do not lock their allocator across
/// fork(), so a child forked while another thread of the parent allocates can start with
/// a lock held forever and hang (a render that runs into its timeout).
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
inline constexpr bool kForkUnsafeAllocator = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
inline constexpr bool kForkUnsafeAllocator = true;
#else
inline constexpr bool kForkUnsafeAllocator = false;
#endif
#else
inline constexpr bool kForkUnsafeAllocator = false;
#endif

/// How many threads parallelFor runs for a request of `requested`: `requested`, or 1
/// where kForkUnsafeAllocator. For the thread counts a command reports; parallelFor
/// applies it itself.
inline unsigned forkSafeThreads(unsigned requested) { return kForkUnsafeAllocator ? 1u : requested; }

/// Calls f(0) ... f(n-1) on up to forkSafeThreads(jobs) threads (this one included; 0 or
/// 1: in order, on this thread). Indices are handed out in order, one at a time. The
/// first exception thrown is rethrown here once every thread has stopped; no index
/// starts after it.
void parallelFor(size_t n, unsigned jobs, const std::function<void(size_t)>& f);

}  // namespace glp
