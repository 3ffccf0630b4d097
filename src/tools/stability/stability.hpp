// `glparity stability`: a catalogue of stiff and extreme lighting cases, run through
// every evaluator, with for each case
//   * the reference's own stability (double against long double),
//   * the conditioning: an empirical condition number from perturbing every float input
//     by one ULP, and from it the error bound a correct float implementation needs,
//   * each evaluator's observed error, NaN/Inf counts and a verdict.
//
// The bound of one sample, term and channel (u = 2^-24; ref = the double reference):
//   Δ1 = max over trials |ref(x') − ref(x)|, x' = every non-zero float input moved by
//        ±1 ULP (random signs; zeros, w = 0 and the special cutoff 180 stay as they are)
//   ΔK = the same with ±K ULPs (K = kBackwardUlps): a correct float implementation is
//        the exact result of inputs perturbed by a few ULPs, which also decides on
//        which side of a step (n·VP = 0, the cone edge) a sample near it may land
//   ΔF = max over trials |ref_F24(x') − ref(x)|: the reference with every operation
//        rounded to float's 24-bit significand but double's exponent range
//        (stability_f24.cpp): the rounding a correct float implementation of the spec's
//        formulas cannot avoid (VP + VPe cancelling near h = 0, ...), without float's
//        overflow and flush (|v|^2 beyond ~1.8e19 or below ~1e-19), which are judged
//   κ  = Δ1 / (2u · max(|ref|, tiny)): the empirical condition number
//   B  = max(K·Δ1, ΔK, kFloatTrialFactor·ΔF, kMinRelative·u·|ref|) + pow + floor
//        where pow is the precision GLSL grants pow = exp2(y·log2 x) (with llvmpipe's
//        18-bit polynomials, tolerance.hpp) and floor = kFloorUlps · FLT_MIN (results
//        below FLT_MIN may flush to zero)
//   Bwc = kWellConditioned·u·|ref| + pow + floor: what a well-conditioned input allows.
// Verdicts (per sample, term and channel; a case × evaluator takes the worst):
//   undefined       GL leaves the result unspecified (the double reference is NaN/Inf,
//                   e.g. a division by zero, or the case placed the sample on such a
//                   configuration): the evaluator's value is reported, not judged
//   non-finite      NaN/Inf where float(ref) is finite
//   deviation       a spec rule is broken (x^0 = 1 and 0^0 = 1 with shininess or spot
//                   exponent 0; colours clamped only after lighting); where one of the
//                   core check's known deviations (deviations.hpp) explains every
//                   deviating and unstable value of a term, it is named
//                   (EvaluatorResult::deviation_names, e.g. llvmpipe-pow-0-0)
//   unstable        |err| > max(B, Bwc)
//   ill-conditioned Bwc < |err| <= B (or at a sample the tolerance model marks as
//                   lying on a step, any |err| up to B plus the term's peak)
//   ok              |err| <= Bwc
// Library code: throws, never prints.
#pragma once
#include <array>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/backend.hpp"
#include "reference/evaluate_samples.hpp"

namespace glp::stability {

// ---- the catalogue ------------------------------------------------------------------

/// What is known about one sample of a case.
struct SampleNote {
  double axis = 0;         // the case's hazard coordinate here (what the plots use)
  std::string label;       // short, e.g. "n.h=-1e-08"
  bool undefined = false;  // placed on a configuration GL leaves unspecified
  std::string undefined_reason;
  /// Defined, but so close to a degenerate configuration that the double reference's
  /// own formula loses more than 1e-12 there (e.g. h = VP + VPe formed from rounded unit
  /// vectors at |h| < 1e-4: ~1e-16/|h|). Judged as usual (the double's error stays far
  /// below the float bound), left out of the 1e-12 self-agreement and reported apart.
  bool reference_limited = false;
};

/// One case: a scene (state, modelview, projection, image size) and its samples,
/// placed by hand ON the hazard and at graded distances from it.
struct Case {
  std::string name;         // "shininess-0", also the scene file stem
  std::string group;        // exponents, steps, degenerate, magnitudes, attenuation, transforms, colours, non-finite
  std::string description;  // one sentence
  std::string axis;         // what SampleNote::axis measures, e.g. "n.h", "cos - cos(cutoff)", "|V|"
  bool axis_log = false;    // plots show |axis| on a log scale
  Scene scene;              // mesh empty: the samples are placed directly
  SampleSet samples;
  std::vector<SampleNote> notes;  // one per sample
  /// The term the plots and the per-sample table show (Sum when the light is -1).
  TermKind focus = TermKind::Sum;
  int focus_light = -1;
  /// For a case with one light per magnitude (lights[k] differ only in one value):
  /// the value per light index, plotted against that light's focus term.
  std::vector<double> per_light_axis;
  /// False when the scene format cannot express the case (NaN/Inf inputs, zero
  /// normals): no scene file.
  bool replayable = true;
  std::string not_replayable_reason;
  std::string scene_file;  // "scenes/stability/<name>.json" (relative to the source tree), "" if none
  /// Lights whose inputs GL leaves unspecified (an Inf position): their terms and the
  /// Sum are undefined at every sample.
  std::vector<int> undefined_lights;
  std::string undefined_lights_reason;
  /// Colours outside [0,1] on purpose: check "colours are clamped only after lighting".
  bool color_rule = false;
  /// What is known beforehand (spec facts, known implementation behaviour), for the report.
  std::vector<std::string> notes_text;
};

/// The whole catalogue (at least 30 cases), in report order. Deterministic.
std::vector<Case> catalogue();

/// The scene file of `c` (format: docs/scene-format.md) and the mesh file it names:
/// one tiny triangle per sample, all three corners at the sample's depth with its
/// normal and colour, so that `glparity run` rasterizes the same samples back (to
/// within one float ULP in x and y; exact in depth, normal and colour). Returns
/// {scene json text, mesh json text}; `mesh_path` is written into the scene as given.
/// Throws std::invalid_argument for a case that is not replayable.
std::pair<std::string, std::string> sceneFiles(const Case& c, const std::string& mesh_path);

// ---- the analysis -------------------------------------------------------------------

enum class Verdict { Ok, IllConditioned, Unstable, NonFinite, Deviation, Undefined, Skip, NotApplicable, Error };

/// "ok", "ill-conditioned", "unstable", "non-finite", "deviation", "undefined", "skip", "n/a", "error".
std::string verdictName(Verdict v);

namespace constants {
inline constexpr double kUnit = 0x1p-24;           // u
inline constexpr double kBackwardUlps = 16;        // K
inline constexpr double kFloatTrialFactor = 4;     // other formulas than the reference's (rsqrt, fma, ...)
inline constexpr double kMinRelative = 32;         // in u
inline constexpr double kWellConditioned = 256;    // in u (≈ 1.5e-5 relative)
inline constexpr double kFloorUlps = 4;
inline constexpr int kTrials = 12;                 // per perturbation kind
/// The reference's self-agreement the tests assert (double vs long double, relative).
inline constexpr double kReferenceAgreement = 1e-12;
}  // namespace constants

/// The reference's own stability on one case.
struct ReferenceCheck {
  /// double vs long double, |d − ld| / max(|ld|, 2^-30 · the term's peak, FLT_MIN), over
  /// defined values of samples not marked reference_limited (values more than nine
  /// decades below the term's peak, far below any float evaluator's resolution, are
  /// measured against 2^-30 of the peak).
  double max_rel_diff = 0;
  double max_rel_diff_limited = 0;  // the same over the reference_limited samples
  size_t limited = 0;          // values of reference_limited samples
  double max_diff_over_bound = 0;  // max |d − ld| / max(B, Bwc) over every defined value
  size_t compared = 0;         // defined (sample, term, channel) values compared
  size_t undefined = 0;        // values excluded: unspecified by GL
  size_t step_flips = 0;       // samples where double and long double fall on different
                               // sides of a step (excluded; reported)
  std::string worst;           // where the largest difference is
};

/// One evaluator on one case.
struct EvaluatorResult {
  std::string id, description, renderer;
  Verdict verdict = Verdict::Ok;
  std::string reason;          // skip / n/a / error text
  std::array<size_t, 6> counts{};  // values per Verdict Ok..Undefined (sample × term × channel)
  size_t nan = 0, inf = 0;         // over defined values
  size_t undefined_nan = 0, undefined_inf = 0, undefined_finite = 0;  // what it produced where GL leaves it open
  double max_abs_error = 0;    // over defined finite values
  double max_error_over_bound = 0;  // max |err| / max(B, Bwc)
  std::vector<std::string> deviations;  // rules broken
  /// The known, named deviations (src/judge/deviations.cpp, as `run` names them) that
  /// explain every deviating or unstable value of a term, e.g. "llvmpipe-pow-0-0".
  std::vector<std::string> deviation_names;
  double setup_ms = 0, render_ms = 0;
  /// Per sample: the worst verdict over terms and channels, and the focus term's error
  /// (max over channels; NaN when non-finite).
  std::vector<Verdict> sample_verdict;
  std::vector<double> sample_error;
  std::vector<std::array<float, 4>> sample_value;  // focus term value (RGBA)
  /// Per term: the verdict and the largest error.
  struct Term {
    std::string label;
    Verdict verdict = Verdict::Ok;
    double max_abs_error = 0, max_error_over_bound = 0;
    size_t nan = 0, inf = 0;
  };
  std::vector<Term> terms;
};

/// Everything known about one case after the run.
struct CaseResult {
  std::string name, group, description, axis, scene_file;
  bool axis_log = false;
  size_t samples = 0;
  std::vector<std::string> terms;   // term labels
  ReferenceCheck reference;
  double kappa_max = 0;             // over defined (sample, term, channel)
  double bound_max_abs = 0;         // max B over defined values
  double bound_max_rel = 0;         // max B / |ref| where |ref| >= the term's peak · 2^-10
  size_t undefined_samples = 0;     // samples where the focus term is unspecified
  /// Per sample (focus term, max over channels): axis, label, ref, κ, B, Bwc, undefined.
  std::vector<SampleNote> notes;
  std::vector<std::array<double, 4>> sample_ref;
  std::vector<double> sample_kappa, sample_bound, sample_bound_wc;
  std::vector<uint8_t> sample_undefined;
  std::vector<double> per_light_axis;
  std::vector<int> per_light_index;  // term index of each light's focus term (-1: none)
  std::vector<double> term_bound_max;  // per term: max over defined values of max(B, Bwc)
  std::vector<std::string> notes_text;
  std::vector<EvaluatorResult> evaluators;
  double analysis_ms = 0;
};

struct Options {
  /// At most this many renders (isolated child processes) and analyses at once.
  unsigned jobs = 2;
  int trials = constants::kTrials;
  /// Called (from worker threads, serialized) after each finished step; may be empty.
  std::function<void(const std::string&)> progress;
};

/// The analysis of one case that needs no evaluator: reference check, conditioning,
/// bounds (exposed for the tests and for callers that judge outputs themselves).
struct CaseAnalysis {
  // Indices: [term][4*sample + channel] for values, [term][sample] for flags; terms in
  // makePasses / activeTerms order (the Sum last).
  std::vector<Pass> passes;
  ref::SampleEvaluation<double> d;
  ref::SampleEvaluation<long double> ld;
  size_t n = 0;
  // [term][4*sample + channel]
  std::vector<std::vector<double>> bound, bound_wc, kappa, alt;
  std::vector<std::vector<uint8_t>> undefined;  // [term][sample]
  std::vector<std::vector<uint8_t>> step;       // [term][sample]: on a step (tolerance model)
  std::vector<std::vector<uint8_t>> rule;       // [term][sample]: RuleBits that apply
  std::vector<std::array<double, 4>> peak;      // [term][channel]
  std::vector<uint8_t> flip;                    // [sample]: double and long double disagree on a step
  int focus = -1;                               // term index the plots show
  ReferenceCheck refcheck;
  double analysis_ms = 0;
};

std::shared_ptr<CaseAnalysis> analyze(const Case& c, int trials = constants::kTrials);
ReferenceCheck referenceCheck(const CaseAnalysis& a);

/// Judges one evaluator's output (passes in makePasses order) against the analysis; its
/// traits select the known deviations that can apply (judge/deviations.hpp).
EvaluatorResult judge(const Case& c, const CaseAnalysis& a, const RenderOutput& out, const std::string& id,
                      const EvaluatorTraits& evaluator);

/// Runs every case through every backend (the backends' unavailableReason is asked
/// once each). Unavailable → skip, notApplicable → n/a, BackendError → error.
std::vector<CaseResult> runCatalogue(const std::vector<Case>& cases, const std::vector<Backend*>& backends,
                                     const Options& options);

// ---- robust vs plain ------------------------------------------------------------------

/// One plain GLSL evaluator against its robust twin.
struct RobustPair {
  std::string plain, robust;
  std::vector<std::string> repaired;   // cases: plain unstable/non-finite/deviation, robust ok/ill-conditioned
  std::vector<std::string> regressed;  // the reverse
  std::vector<std::string> both_bad;   // neither is ok or ill-conditioned
  double plain_frame_ms = -1, robust_frame_ms = -1;  // per frame (one full-state pass), -1 = not measured
  size_t frame_samples = 0;
  std::string cost_note;
};

/// Pairs glsl-<stage>-<driver> with glsl-<stage>-robust-<driver> among the results.
std::vector<RobustPair> compareRobust(const std::vector<CaseResult>& results);

/// Measures the cost per frame of each pair on a benchmark scene (a sphere at
/// `size` x `size`, a positional attenuated spot light and a directional light, local
/// viewer) with the backends' timing mode: the median of `frames` timed frames (a
/// quarter as many on softpipe) of the full-state pass, plain and robust alternating,
/// best of `repeats` (one on softpipe). Needs the timing mode, which persistent workers
/// do not serve: call it with gl::setPersistentWorkers(false).
void measureRobustCost(std::vector<RobustPair>& pairs, const std::vector<Backend*>& backends, int size = 160,
                       int frames = 15, int repeats = 3);

// ---- reporting ---------------------------------------------------------------------------

/// The text report: the model, the verdict table (case × evaluator), per-case
/// reference stability and conditioning, the robust comparison.
std::string formatText(const std::vector<CaseResult>& results, const std::vector<RobustPair>& robust);

/// The JSON report (non-finite numbers as null, listed under "nonfinite").
/// The schema version of `stability --json` (changes when a key is renamed, removed or
/// changes its meaning).
inline constexpr int kStabilityJsonSchemaVersion = 1;
nlohmann::json toJson(const std::vector<CaseResult>& results, const std::vector<RobustPair>& robust);

/// Writes DIR/plots/*.dat and *.gp (error against shininess, |V|, |n|, distance to the
/// cutoff, n·VP) and, when gnuplot is found on PATH, renders them to PNG with the
/// pngcairo terminal. Returns one line per plot or a line saying why PNGs were skipped.
/// Also writes DIR/<case>.tsv (the per-sample table). Throws std::runtime_error on I/O errors.
std::vector<std::string> writePlots(const std::vector<CaseResult>& results, const std::string& dir);

}  // namespace glp::stability
