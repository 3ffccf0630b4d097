// Runs a callable in a forked child process (fork without exec).
//
// Why: Mesa creates its screen, and with it picks llvmpipe or softpipe from
// GALLIUM_DRIVER / LIBGL_ALWAYS_SOFTWARE, once per process; a child per render
// lets one process use both drivers, and a driver crash or hang stays in the child.
// The parent must never have made a GL context itself (nor initialized EGL).
//
// Results come back through a MAP_SHARED | MAP_ANONYMOUS buffer mapped before the
// fork, sized by the caller: `float_count` floats plus a small header (timings,
// renderer and version strings, error message).
#pragma once
#include <cstddef>
#include <functional>
#include <string>
#include <utility>
#include <vector>
#include "core/backend.hpp"
#include "core/parallel.hpp"

namespace glp::gl {

/// The fork-safety rule lives beside the one parallel loop (core/parallel.hpp), which
/// applies it; these names are kept for the GL layer's callers.
using glp::forkSafeThreads;
using glp::kForkUnsafeAllocator;

/// The traits' name of a Gallium driver ("llvmpipe", "softpipe"; anything else: None).
inline GalliumDriver galliumDriverNamed(const std::string& name) {
  return name == "llvmpipe" ? GalliumDriver::Llvmpipe : name == "softpipe" ? GalliumDriver::Softpipe : GalliumDriver::None;
}

struct IsolateOptions {
  std::string backend;     // the id errors name, e.g. "ff-osmesa-llvmpipe"
  double timeout_s = 300;  // wall clock; then the child is killed (SIGKILL)
  /// Environment set in the child before the callable runs (an empty value unsets).
  std::vector<std::pair<std::string, std::string>> env;
};

/// The options of a child that renders on Mesa's Gallium `driver` ("llvmpipe", "softpipe"):
/// GALLIUM_DRIVER=driver and LIBGL_ALWAYS_SOFTWARE=1; with `egl` also glvnd's
/// __EGL_VENDOR_LIBRARY_FILENAMES set to Mesa's vendor file when it exists and the variable
/// is not set already (glvnd would otherwise let a GPU vendor, NVIDIA's say, claim the
/// surfaceless platform first; the software drivers live in Mesa's vendor library). An empty
/// `driver` sets nothing: the child renders on whatever renderer its library gives.
IsolateOptions driverIsolateOptions(const std::string& backend, const std::string& driver, double timeout_s, bool egl);

/// Environment every GL child (a per-render child or a persistent worker) gets after
/// its evaluator's own IsolateOptions::env: driver settings that apply to the whole
/// run, e.g. GALLIVM_PERF=nopt for `glparity sweep --fast-compile`. An empty value
/// unsets. Set it before the first render: a persistent worker keeps the environment
/// it was forked with. Thread-safe.
void setDriverEnvironment(std::vector<std::pair<std::string, std::string>> env);
std::vector<std::pair<std::string, std::string>> driverEnvironment();
/// setenv / unsetenv (empty value) for each entry, in order: a child's first step.
void applyEnvironment(const std::vector<std::pair<std::string, std::string>>& env);

/// `o` with driverEnvironment() appended to its env. Every fork site calls it in the
/// parent before forking, so a child never takes the lock (another thread of the
/// parent may have held it at the fork) and applies only its options' env.
IsolateOptions withDriverEnvironment(const IsolateOptions& o);

/// What the callable fills in the child.
struct ChildOutput {
  float* data = nullptr;  // float_count floats, zero-initialized, in shared memory
  size_t count = 0;
  std::string renderer, version;  // truncated to 255 bytes on the way back
  double setup_ms = 0, render_ms = 0, readback_ms = 0;
  // Timing mode (Backend::setTiming): per repeated frame (at most kMaxTimedFrames come
  // back), context creation, shader compilation.
  std::vector<double> frame_draw_ms, frame_readback_ms;
  double context_ms = 0, compile_ms = 0;
  int programs_compiled = 0;
};

/// Repeated frames a child reports back (the rest are dropped).
inline constexpr size_t kMaxTimedFrames = 1000;

/// What the parent gets back.
/// The child's floats and what it reported about the render (as in ChildOutput).
struct IsolatedResult : RenderStats {
  std::vector<float> data;
};

/// Forks, runs `body` in the child and waits. Rethrows in the parent, naming
/// `options.backend`: BackendUnavailable thrown by the body as BackendUnavailable,
/// any other exception as BackendError with its message; a signal as BackendError
/// "crashed with signal N (name)"; an exit without a report as BackendError
/// "exited with status N"; the timeout as BackendError "timeout after T s".
/// Throws BackendError when mmap or fork fail.
IsolatedResult runIsolated(const IsolateOptions& options, size_t float_count,
                           const std::function<void(ChildOutput&)>& body);

}  // namespace glp::gl
