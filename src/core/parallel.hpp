// One parallel loop for the whole tool: the evaluators of a case, the sweep's cases,
// the stability catalogue's jobs.
#pragma once
#include <cstddef>
#include <functional>

namespace glp {

/// Calls f(0) ... f(n-1) on up to `jobs` threads (this one included; 0 or 1: in order,
/// on this thread). Indices are handed out in order, one at a time. The first exception
/// thrown is rethrown here once every thread has stopped; no index starts after it.
/// Callers that fork GL children from these threads bound `jobs` with
/// gl::forkSafeThreads() first.
void parallelFor(size_t n, unsigned jobs, const std::function<void(size_t)>& f);

}  // namespace glp
