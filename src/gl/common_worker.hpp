// Persistent worker processes for the GL evaluators (opt-in; `glparity sweep` uses them).
//
// By default every render runs in a fresh forked child (common_isolate.hpp): one
// context per render, so a crash stays local, at the price of creating a context and
// compiling every program again for each case. A worker is a forked child that keeps
// its context (and the driver's and the evaluator's compiled programs) across renders:
// the parent sends it one job at a time over a socket (the scene's matrices and state,
// the samples, the passes) and reads the passes back. A worker that crashes or passes
// the deadline is killed and reported exactly as runIsolated() reports it ("crashed with
// signal N (name)", "timeout after T s (worker killed)"); the next job starts a fresh
// one. Workers are keyed by evaluator id; concurrent callers each get their own worker.
//
// Workers are forked from one thread that lives as long as the process, so
// PR_SET_PDEATHSIG (which fires when the forking THREAD ends) kills them only when the
// process ends. As with runIsolated, the parent must never make a GL context itself.
#pragma once
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <typeinfo>
#include <vector>

#include "core/backend.hpp"
#include "gl/common_context.hpp"
#include "gl/common_isolate.hpp"
#include "reference/samples.hpp"
#include "core/scene.hpp"
#include "reference/terms.hpp"

namespace glp::gl {

/// Process-wide switch, off by default: while on, the evaluators that support it
/// (fixed function, GLSL, user GLSL) render through persistent workers. Set it before
/// the evaluators render (the workers are forked with this process's state).
void setPersistentWorkers(bool on);
bool persistentWorkersEnabled();

/// Jobs a worker serves before it is replaced by a fresh one (bounds the memory held
/// by the driver's program caches). Default 400; 0 = never.
void setWorkerRecycleJobs(size_t jobs);

/// One job as the worker receives it. `scene` carries everything but the mesh (name,
/// size, matrices, state); `samples` everything the draw needs (not triangle/bary).
struct WorkerJob {
  Scene scene;
  SampleSet samples;
  std::vector<Pass> passes;
};

/// How an evaluator renders a job inside its worker: its own render(), which there
/// runs its body in the worker's process (see runEvaluatorBody).
using Replay = std::function<RenderOutput(const Scene&, const SampleSet&, const std::vector<Pass>&)>;

/// The one call an evaluator's render() makes to run its body (a callable that makes
/// or reuses a context, draws every pass and fills `out`):
///   - inside a worker: here, in this process;
///   - with persistent workers on: in a worker for `options.backend`, which replays
///     the job through `replay` (forked with `options.env` at first use, or after the
///     previous one died or was recycled), waiting at most options.timeout_s;
///   - otherwise: in a fresh isolated child, runIsolated(options, float_count, body).
/// Returns and throws as runIsolated() does. Thread-safe.
IsolatedResult runEvaluatorBody(const IsolateOptions& options, size_t float_count,
                                const std::function<void(ChildOutput&)>& body, const Scene& scene,
                                const SampleSet& samples, const std::vector<Pass>& passes, const Replay& replay);

/// True in a worker process.
bool inWorker();

/// The context to draw with: inside a worker, the one it keeps under `key` (made
/// with `make` the first time, or when the key changes: another size, say);
/// elsewhere a new one from `make`. Dropped after a job that failed.
std::shared_ptr<GlContext> reuseContext(const std::string& key, const std::function<std::unique_ptr<GlContext>()>& make);

/// An object of type T that lives as long as the current context: inside a worker,
/// as long as the context reuseContext() keeps; in a per-render child, for its one
/// render. For compiled programs and the like (GL names, no GL calls on destruction).
std::shared_ptr<void>& contextAttachmentSlot(const std::type_info& type);
template <class T> T& contextAttachment() {
  std::shared_ptr<void>& slot = contextAttachmentSlot(typeid(T));
  if (!slot) slot = std::make_shared<T>();
  return *static_cast<T*>(slot.get());
}

/// Ends every idle worker (each exits when its socket closes; one that does not within
/// a second is killed). Safe to call at any time; later jobs start fresh workers.
void stopWorkers();

/// Counters since the process started (for `glparity sweep`'s summary and the tests).
struct WorkerStats {
  size_t started = 0, jobs = 0, crashed = 0, timed_out = 0, recycled = 0;
};
WorkerStats workerStats();

/// Runs `body` in a forked child (environment from `options`, deadline
/// options.timeout_s) and returns the text it returns: for queries that must not
/// initialize EGL or GL in this process (listing EGL devices). Throws as runIsolated().
std::string runIsolatedText(const IsolateOptions& options, const std::function<std::string()>& body);

}  // namespace glp::gl
