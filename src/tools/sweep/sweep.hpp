// `glparity sweep`: many cases (cases.hpp) against the selected evaluators, each case
// through the core check (check.hpp), in parallel; a reproducer scene for every failing
// case, automatically reduced to a minimal state that still fails the same term
// (sweep_reduce.cpp); JUnit, CSV, a summary per group and a failures file that a later
// sweep takes as its baseline (sweep_output.cpp). Never prints: the CLI does.
#pragma once
#include <cstddef>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "core/backend.hpp"
#include "tools/sweep/cases.hpp"
#include "judge/compare.hpp"
#include "judge/tolerance_profile.hpp"
#include "tools/sweep/coverage.hpp"
#include "report/report.hpp"

namespace glp::sweep {

/// The outcome of one case x evaluator.
///   deviation: every failing term is explained by a known, named deviation
///   crash / timeout: the evaluator's process died or passed the deadline
/// (Outcome and outcomeName: core/outcome.hpp.)
/// Whether the outcome fails the sweep (a deviation does unless allowed).
bool failsSweep(Outcome o, bool allow_known_deviations);

/// One failing term of one evaluator.
struct TermFailure {
  std::string term;       // label: "light0.specular"
  TermKind kind = TermKind::Sum;
  int light = -1;
  std::string deviation;  // the known deviation that explains it, or ""
  double max_abs = 0, tolerance = 0, max_ulp = 0;
  size_t over = 0, nan_count = 0, inf_count = 0, counted = 0;
  WorstSample worst;
  std::string error_image;  // heat map of this term (when images were written)
  /// Its NaN/Inf only carry those that arise in another term (nonFiniteOrigin): carried_from.
  bool carried = false;
  std::string carried_from;
};

struct EvaluatorResult {
  std::string evaluator;
  Outcome outcome = Outcome::Pass;
  std::string reason;                 // skip / n/a / crash / timeout / render error, or the headline failure
                                      // (and, with NaN/Inf in several terms, where they arise)
  std::vector<TermFailure> failures;  // failing terms, in report order
  std::string deviation;              // names of the deviations (Outcome::Deviation), comma-separated
  size_t terms = 0;                   // terms compared
  double max_abs = 0, max_ulp = 0;    // over the compared terms
  double worst_ratio = 0;             // max over terms of max_abs / tolerance (> 1: over)
  double setup_ms = 0, render_ms = 0, readback_ms = 0;
  std::string renderer, version;      // GL_RENDERER and GL_VERSION ("" when it did not run)
  // After the run, for failing results:
  std::string reduced;                // path of the reduced reproducer ("" = none)
  std::string reduced_note;           // what it still fails, or why it was not reduced
  std::string replay;                 // the command that replays the failure (the reduced reproducer when there is one)
};

struct CaseOutcome {
  std::string name, group, origin;
  size_t samples = 0;
  double prepare_ms = 0;    // taking the case's scene (read or built with the catalogue)
  double reference_ms = 0;  // the double reference
  double wall_ms = 0;       // the whole case, every evaluator
  std::string reproducer;   // path of the reproducer ("" unless some evaluator failed)
  std::vector<EvaluatorResult> evaluators;
};

/// Progress after each case (called from the sweep's threads, one at a time).
struct Progress {
  size_t done = 0, total = 0;
  size_t failed = 0;        // case x evaluator results that fail (deviations included)
  double elapsed_s = 0;
  std::string last;         // the case just finished
  std::string phase;        // "cases", "reproducers", "reductions"
};

struct SweepOptions {
  std::string out_dir = "glparity-sweep";  // reproducers under DIR/repro, images under DIR/images
  unsigned jobs = 0;                       // cases in parallel (0 = sweepJobs(0))
  double timeout_s = 60;                   // per render
  bool persistent_workers = true;          // keep GL contexts across cases (common_worker.hpp)
  /// Reduction of failing results: "each" (every failing case x evaluator, except that a
  /// known deviation is reduced once per evaluator and deviation), "signature" (once per
  /// evaluator, outcome, term kind and deviation), "none".
  std::string reduce = "each";
  size_t max_reductions = 100;             // at most this many reductions in one sweep
  size_t max_evaluations = 300;            // candidate states tried per reduction
  size_t max_image_cases = 20;             // cases whose failing evaluators get images
  /// (case, evaluator) failing in the baseline: reduced and imaged after the new ones.
  std::set<std::pair<std::string, std::string>> baseline;
  std::function<void(const Progress&)> progress;
  /// Counts the decision sides the reference takes at every case's samples
  /// (coverage.hpp): a pass of its own over the samples, after each case's check.
  bool coverage = false;
  /// How the values are judged (judge/tolerance_profile.hpp), in the cases, the images
  /// and the reductions alike.
  ToleranceProfile tolerance = ToleranceProfile::Strict;
};

/// A file for the CLI to write.
struct OutputFile {
  std::string path, content;
};

struct SweepResult {
  std::vector<CaseOutcome> cases;
  std::vector<std::string> evaluators;        // ids, in order
  std::vector<OutputFile> files;              // reproducers, reduced reproducers, their GL calls
  double wall_ms = 0;                         // the cases (without reproducers and reductions)
  double total_ms = 0;                        // everything
  size_t workers_started = 0, worker_jobs = 0;
  /// With SweepOptions::coverage: the decision sides over the cases that were built.
  coverage::Table coverage;
  double coverage_ms = 0;                     // the coverage passes, summed over the case threads
};

/// The case threads a sweep runs: `requested`, or for 0 one more than the hardware
/// threads (a case thread's own work and its waits on a GL worker then overlap with the
/// other workers' compiles: +8 % states/min on 2 cores, docs/measurements.md); 1 in
/// sanitized builds (core/parallel.hpp: kForkUnsafeAllocator).
unsigned sweepJobs(unsigned requested);

/// Tunes glibc's allocator of this process, and so of the GL workers it forks later,
/// for a long sweep: blocks up to 32 MiB come from the heap, not from mmap, and up to
/// 256 MiB of freed heap stay mapped instead of going back to the kernel. Each case
/// allocates and frees the same large buffers (samples, passes, tolerances; in the
/// workers LLVM's compile of every new state), and each mmap / trim costs page faults
/// the next case pays again. +4 to 6 % states/min on 2 cores (docs/measurements.md).
/// Returns false where the allocator refuses (not glibc's, a sanitizer's).
bool keepFreedMemory();

/// Runs the cases. The evaluators must have been probed (unavailableReason) by the
/// caller; they are used from several threads. (A case's scene was read or built with
/// the catalogue: a scene file that does not parse is refused there.)
SweepResult runSweep(const std::vector<cases::Case>& cases, const std::vector<Backend*>& evaluators,
                     const SweepOptions& options);

/// The failing term that names a result: for a real failure (Outcome::Fail) the first
/// term that no known deviation explains, the first non-Sum one when there is one (a
/// case can fail one term and show a known deviation on another), preferring a term whose
/// NaN/Inf are its own to one that only carries them; else the first failing term. nullptr when there is none (a crash, a timeout, a render error).
const TermFailure* headlineFailure(const EvaluatorResult& r);

/// The sweep's view of one checked case (exposed for the tests).
std::vector<EvaluatorResult> evaluatorResults(const CaseResult& checked);

// ---- reduction (sweep_reduce.cpp) -----------------------------------------------

/// What a reduced state must still do: fail this term (kind and light) on this
/// evaluator, with this deviation (or with none), or crash the same way.
struct ReductionTarget {
  Outcome outcome = Outcome::Fail;
  TermKind kind = TermKind::Sum;
  int light = -1;
  std::string deviation;
  ToleranceProfile profile = ToleranceProfile::Strict;  // judged as the sweep judged it
};

/// The target for a failing result: its first failing term that is not the Sum (the
/// most specific), else the Sum; for a crash, the crash.
ReductionTarget reductionTarget(const EvaluatorResult& r);

struct Reduction {
  nlohmann::json scene;      // the reduced scene (a complete scene file)
  std::string term;          // the term it fails ("light0.specular"), or "crash"
  std::string failure;       // one line: what fails, by how much
  std::string summary;       // what is left of the state, one line
  size_t evaluations = 0;    // candidates tried
  size_t steps = 0;          // simplifications kept
  std::vector<std::string> kept;  // which, in order ("drop light 3", "light_model/two_side=false", ...)
};

/// Greedy reduction (delta debugging over the state): removes lights, resets features
/// to GL's defaults and simplifies values, keeping each change under which `evaluator`
/// still fails `target`. `scene_json` is the case's full scene file (sceneToJson), read
/// with `path` for messages. Stops after `max_evaluations` candidates.
Reduction reduceFailure(const nlohmann::json& scene_json, const std::string& path, Backend& evaluator,
                        const ReductionTarget& target, size_t max_evaluations);

/// Where a sweep writes the reproducer of case `case_name`: OUT/repro/<case>.json.
std::string reproducerPath(const std::string& case_name, const std::string& out_dir);

/// The reproducer of a case: its exact scene (every value explicit) as a scene file,
/// checked to read back as the very scene of the case (std::logic_error if not).
nlohmann::json reproducerScene(const cases::Case& c, const std::string& out_dir);

/// The command line that checks `scene_file` on `evaluator` alone: `glparity run FILE
/// --backends ID`, or for a user's GLSL `glparity sweep --scene FILE --user-glsl NAME=PATH
/// --reduce none` (the user's shader is not one of `run`'s evaluators); with
/// ` --tolerance P` when the profile is not the default.
std::string replayCommand(const std::string& scene_file, const Backend& evaluator,
                          ToleranceProfile profile = ToleranceProfile::Strict);

/// One line of what a state holds: "1 light (light0 positional, spot 15 deg exp 128),
/// two-sided, colour material back/diffuse, shininess 0".
std::string stateSummary(const LightingState& s);

}  // namespace glp::sweep
