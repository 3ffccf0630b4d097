// `glparity timing [SCENE]`: every available evaluator and variant on a
// scene, each with its error against the double reference and its run time.
//
// Variants (each only where the scene needs it, i.e. where it applies and runs here):
//   reference-float / -double / -long-double   the C++ reference (reference/), all cores;
//   reference-double-1thread                    the same on one thread (the scaling);
//   ff-{osmesa,egl}-{llvmpipe,softpipe}         fixed-function GL;
//   glsl-{vertex,fragment}-{llvmpipe,softpipe}  the GLSL specialized to the scene's state;
//   glsl-{vertex,fragment}-uber-llvmpipe        one uber-shader, every feature behind a uniform;
//   mesh/<evaluator>/sphere-<level>             mesh mode on a procedural sphere fitted to the
//                                               scene's mesh, at several tessellation levels,
//                                               against the per-pixel reference;
//   size/<evaluator>/<N>                        the scene at N x N pixels (64 .. 1024).
//
// Time. A GL render runs in a forked child (src/gl/common_isolate.*) that creates its
// context, compiles its programs and draws every pass once (the "first frame", which
// includes the driver's lazy compiles at the first draw); then, in the same context, it
// draws every pass again `warmup` + `repeats` times (Backend::setTiming) and reports
// each repeated frame: the per-frame time is the median of those. One frame is all the
// passes of the case (one per term: state or uniforms, clear, draw, finish) and their
// readback, i.e. every term at every sample, as one reference evaluation computes them.
// Setup (context creation, shader compile and link) is reported apart. The reference's
// frame is one evaluateSamples() call, median of `repeats` after `warmup`.
//
// Error. Per term and for the Sum, over the samples the comparison counts (not
// ambiguous, finite reference; src/judge/compare.hpp): the largest |value − reference|
// and the RMS over those samples and the term's channels, against the double reference
// (for reference-double itself: 0 by definition; reference-long-double shows double's
// own rounding). The GL evaluators' values are float; the reference variants' are
// compared in their own precision. Mesh mode: against the per-pixel double reference
// (mesh_compare.hpp), so a per-vertex evaluator shows its Gouraud interpolation error.
//
// The Pareto front (error against time, both minimized) is taken over the variants of
// the scene itself (same samples, same work); the sweeps are reported beside it.
// Library code: throws, never prints.
#pragma once
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/backend.hpp"
#include "core/scene.hpp"

namespace glp::timing {

struct TimingOptions {
  int warmup = 1;    // frames / evaluations discarded before the timed ones
  int repeats = 7;   // timed frames / evaluations (the median is reported)
  unsigned threads = 0;  // reference threads (0 = every core)
  /// Evaluators (ids or globs, comma-separated, as `run --backends`), "" = all.
  std::string backends;
  /// Image-size sweep: square sizes; empty = none.
  std::vector<int> sizes = {64, 128, 256, 512, 1024};
  /// Evaluators in the size sweep ("" = all the scene's variants).
  std::string size_backends;
  /// Mesh-mode sweep: sphere tessellation levels (makeSphere); empty = none.
  std::vector<int> levels = {2, 4, 8, 16, 32, 64};
  /// Evaluators in the mesh sweep.
  std::string mesh_backends = "ff-osmesa-llvmpipe,glsl-vertex-llvmpipe,glsl-fragment-llvmpipe";
  /// The case the sweeps run on: its name (e.g. "default/blinn-23"), or "" for the first
  /// case that every evaluator can express (no n/a), else the first case.
  std::string sweep_case;
  /// Timeout of one GL child (s).
  double timeout_s = 600;
};

/// Error of one term (or the Sum) against the reference.
struct TermError {
  std::string term;   // TermId::label(): "light0.specular", "sum", ...
  double max_abs = 0;
  double rms = 0;
  size_t counted = 0;  // sample (or pixel) x channel values that took part
};

struct VariantResult {
  std::string section;   // "scene" | "size" | "mesh"
  std::string variant;   // "reference-double", "ff-osmesa-llvmpipe", ...
  std::string evaluator; // the evaluator (variant without the section's suffix)
  std::string group;     // "reference", "fixed-function", "glsl", "glsl-uber"
  GalliumDriver driver = GalliumDriver::None;  // the evaluator's traits (Backend::traits)
  std::string status;    // "ok", "skip" (cannot run here), "n/a" (cannot express the scene), "error"
  std::string reason;    // why skip / n/a / error
  std::string parity;    // "pass"/"fail" against the derived tolerance ("" where not judged)
  std::string renderer;  // GL_RENDERER or "glparity reference (double)"
  int width = 0, height = 0;
  size_t samples = 0;    // samples lit per frame (mesh: covered pixels of the reference)
  int level = 0;         // mesh: sphere level
  size_t triangles = 0;  // mesh: triangles drawn
  size_t passes = 0;     // passes (terms) per frame
  // time, ms
  double setup_ms = 0;        // everything before the first draw (context, state, compile)
  double context_ms = 0;      // context creation
  double compile_ms = 0;      // shader compile and link
  int programs_compiled = 0;  // programs compiled for `passes` passes (GLSL)
  double first_frame_ms = 0;  // the first frame (draw + readback), lazy driver compiles included
  double frame_ms = 0;        // median of the timed frames (draw + readback)
  double draw_ms = 0, readback_ms = 0;  // medians of the parts
  double frame_min_ms = 0, frame_max_ms = 0;
  int frames = 0;             // timed frames
  double cpu_ms = 0;          // reference: process CPU time per evaluation (all threads)
  unsigned threads = 0;       // reference: threads used
  double samples_per_s = 0;   // samples / frame time
  // error
  std::vector<TermError> terms;  // per term, then "sum" last
  std::string error_against;     // "double reference" | "per-pixel reference"
  bool pareto = false;           // on the scene's error/time Pareto front
  const TermError* sum() const { return terms.empty() ? nullptr : &terms.back(); }
};

struct CaseTiming {
  std::string scene, scene_path;
  int width = 0, height = 0;
  size_t samples = 0;
  bool sweeps = false;  // the sweeps ran on this case
  std::vector<VariantResult> variants;  // "scene" section first, then "size", then "mesh"
};

/// Headline figures of one case (what docs/measurements.md quotes), from its "scene" section.
struct Headline {
  double reference_double_samples_per_s = 0;  // all threads
  double reference_double_1thread_samples_per_s = 0;
  double reference_double_cpu_samples_per_s = 0;  // samples per CPU-second (all threads)
  unsigned reference_threads = 0;
  std::string ff_llvmpipe;  // the faster fixed-function llvmpipe variant
  double ff_llvmpipe_frame_ms = 0, reference_double_frame_ms = 0;
  double ff_llvmpipe_ratio = 0;  // its frame time / reference-double's
  double uber_vertex_ratio = 0, uber_fragment_ratio = 0;  // uber frame / specialized frame
  double uber_vertex_compile_ms = 0, specialized_vertex_compile_ms = 0;
};
Headline headline(const CaseTiming& c);

struct Machine {
  std::string cpu;            // /proc/cpuinfo model name
  unsigned hardware_threads = 0;
  std::string kernel;         // uname -sr
  std::string kernel_isa;     // the reference kernel's instruction set (avx2 / sse2)
  double load_start = -1, load_end = -1;  // the 1-minute system load (/proc/loadavg) before and after
  std::string gl_renderer, gl_version;    // of the first GL variant that ran
  /// Mesa's on-disk shader cache: "on" (compiles of programs seen in earlier runs are
  /// cheaper) or "off" (MESA_SHADER_CACHE_DISABLE set: every compile is cold).
  std::string shader_cache;
};

struct TimingReport {
  Machine machine;
  TimingOptions options;
  std::vector<CaseTiming> cases;
  double wall_s = 0;
};

/// Measures `scenes` (one case each). `progress` (optional) gets one line per
/// measurement about to start. Throws InputError for bad options (unknown evaluator
/// glob, bad sweep case), never for an evaluator that cannot run (that is a row).
TimingReport runTiming(const std::vector<Scene>& scenes, const TimingOptions& options,
                       const std::function<void(const std::string&)>& progress = {});

/// Indices of the Pareto-optimal points (x and y both minimized; ties kept): a point is
/// on the front when no other point is <= in both and < in one. NaN points never are.
std::vector<size_t> paretoFront(const std::vector<double>& x, const std::vector<double>& y);

/// The text report: per case a time table, the per-term error table of the scene's
/// variants, the sweeps, and the headline lines.
std::string formatTimingText(const TimingReport& report);
/// CSV, one row per case x variant x term (the Sum included, term "sum"); header first.
std::string timingCsv(const TimingReport& report);
/// JSON: {machine, options, wall_s, cases: [{scene, ..., headline, variants: [...]}]}.
/// The schema version of `timing --json` (changes when a key is renamed, removed or
/// changes its meaning).
inline constexpr int kTimingJsonSchemaVersion = 1;
nlohmann::json timingJson(const TimingReport& report);

/// gnuplot scripts for one case: error against per-frame time (log-log, one point per
/// variant, the Pareto front marked; the mesh sweep as its own series), and per-frame
/// time against the samples of the size sweep (one line per evaluator). Each writes a
/// pngcairo image to `png_path`. The size plot is "" when the case has no size sweep.
std::string errorTimePlotScript(const CaseTiming& c, const Machine& m, const std::string& png_path);
std::string sizePlotScript(const CaseTiming& c, const Machine& m, const std::string& png_path);

/// One image of every case: the cases' plots stacked as panels (gnuplot multiplot), so
/// that `--plot FILE` writes FILE whatever the number of cases. The size plot is "" when
/// no case has a size sweep.
std::string errorTimePlotScript(const std::vector<CaseTiming>& cases, const Machine& m, const std::string& png_path);
std::string sizePlotScript(const std::vector<CaseTiming>& cases, const Machine& m, const std::string& png_path);

/// Why gnuplot cannot plot here ("gnuplot not found in PATH (Debian: apt-get install
/// gnuplot-nox)", or its pngcairo terminal missing), or nullopt.
std::optional<std::string> gnuplotUnavailable();
/// Runs gnuplot on `script` (fed on its standard input). Throws std::runtime_error with
/// gnuplot's messages when it fails.
void runGnuplot(const std::string& script);

/// The machine as the report describes it (its system load now).
Machine describeMachine();

}  // namespace glp::timing
