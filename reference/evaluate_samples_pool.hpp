// The pool of worker threads evaluateSamples() shares its blocks out to
// (reference/evaluate_samples_pool.cpp).
#pragma once
#include <cstddef>
#include <functional>

namespace glp::ref::detail {

/// Calls part(k) for every k in [0, parts), on up to `threads` threads (the caller
/// included) of a pool that lives as long as the process, and returns when all are
/// done. A caller that finds the pool busy (another thread evaluating) runs every
/// part on its own thread.
void runOnPool(unsigned threads, size_t parts, const std::function<void(size_t)>& part);

}  // namespace glp::ref::detail
