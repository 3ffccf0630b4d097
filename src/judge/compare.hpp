// Term-by-term comparison of one evaluator's RenderOutput against the double
// reference: error statistics per channel, the worst sample, and a status.
//
// Samples are "counted" unless ambiguous (near a step, see tolerance.hpp) or the
// reference itself is not finite (an unspecified result, GL 2.1 §2.1.1). A sample whose
// only hazard is a flushable partial product (kFloatUnderflow) is counted with its
// distance from [0, reference] as the error (docs/exclusion-rules.md). Statistics
// (max_abs, rms, max_ulp, over) are over counted samples; NaN/Inf are counted over
// every sample whose reference is finite. A term fails when any counted sample is
// over its channel's tolerance (|err| > tolerance; equal passes) or any NaN/Inf
// appears where the reference is finite.
#pragma once
#include <array>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>
#include "core/backend.hpp"
#include "reference/evaluate_samples.hpp"
#include "judge/tolerance.hpp"

namespace glp {

/// A term's status is an Outcome (core/outcome.hpp): pass, fail, skip or n/a; a known
/// deviation stays a fail with its name in TermComparison::deviation.
using Status = Outcome;

/// One sample's error, with the geometry that explains it.
struct WorstSample {
  bool valid = false;
  size_t sample = std::numeric_limits<size_t>::max();
  int x = -1, y = -1, channel = -1;  // pixel (GL convention, (0,0) lower-left) and channel
  double value = 0, reference = 0, abs_error = 0;
  int light = -1;                    // light whose diagnostics follow (-1: none)
  double n_dot_vp = 0, n_dot_h = 0, spot_cos = 0;
  bool has_diagnostics = false;
};

/// Statistics of one channel of one term of one evaluator.
struct ChannelStats {
  double max_abs = 0;        // max |value − reference| over counted samples
  double rms = 0;            // sqrt(mean err²) over counted samples
  double max_ulp = 0;        // max |err| / ULP(float(reference)) (ULP of FLT_MIN for |ref| < FLT_MIN)
  double max_steps8 = 0;     // max |err| · 255
  double tolerance = 0;      // the derived absolute tolerance
  size_t counted = 0;        // samples that took part
  size_t over = 0;           // counted samples with |err| > tolerance
  size_t nan_count = 0, inf_count = 0;  // where the reference is finite
  size_t ambiguous = 0;      // excluded: near a step
  size_t undefined = 0;      // excluded: reference not finite
  WorstSample worst;         // largest |err| (or the first NaN/Inf) of this channel
};

/// One term × one evaluator.
struct TermComparison {
  TermId term;
  std::string backend;
  Status status = Outcome::Pass;
  std::string reason;        // why fail / skip / n/a (empty for pass)
  std::string deviation;     // a known, named deviation that explains the failure (deviations.hpp)
  size_t samples = 0;
  int channel_count = 3;     // 3 (RGB) for terms, 4 (RGBA) for the Sum
  std::array<ChannelStats, 4> channels{};
  ToleranceInfo tolerance;
  // Over the channels:
  double max_abs = 0, rms = 0, max_ulp = 0, max_steps8 = 0;
  size_t over = 0, nan_count = 0, inf_count = 0, ambiguous = 0, undefined = 0;
  WorstSample worst;
  /// The samples (ascending) where some channel is NaN or Inf while the reference is
  /// finite: what nonFiniteOrigin compares between terms.
  std::vector<size_t> nonfinite_samples;
  /// The AmbiguityBits (and kMeshNearEdge) of the excluded samples, OR-ed together.
  uint8_t ambiguous_bits = 0;
  /// ambiguous / samples (0 without samples).
  double excludedFraction() const;
};

/// "gave 140 NaN and 2 Inf where the reference is finite" (a zero count left out);
/// empty when both are 0.
std::string nonFiniteText(size_t nan_count, size_t inf_count);

/// Where the NaN/Inf of one evaluator arise. A pass renders every enabled light with
/// only one term's colours left, so a light factor that goes non-finite (a spot factor,
/// a pow) poisons the passes of emission, scene ambient and the other terms too
/// (0 · NaN = NaN): those terms carry the NaN, the light's own term is where it arises.
/// A light term whose non-finite samples include those of every other non-finite term
/// is the origin (all such terms of one light together); failing that, when the light
/// terms' samples together include those of every other term, the light terms are;
/// without any light term non-finite, a term covering the others is. When terms of
/// several lights each cover all others (every term non-finite at the same samples),
/// or nothing covers, it cannot be attributed.
struct NonFiniteOrigin {
  bool any = false;             // some term of the evaluator has NaN/Inf where the reference is finite
  bool attributed = false;      // `origin` names where they arise
  std::vector<size_t> origin;   // indices into the results: the terms they arise in (report order)
  std::vector<size_t> carriers; // the other terms with NaN/Inf (report order)
  /// The origin in a word: its label ("light0.specular"), the light ("light0") when several
  /// of one light's terms, else "light0.diffuse, light1.specular". Empty if not attributed.
  std::string origin_name;
  /// One sentence: "NaN/Inf arise in light0.specular (gave 3 NaN where the reference is
  /// finite); emission, sum carry them", "every term is NaN at the same samples: ...".
  std::string text;
};

/// The origin of the NaN/Inf among `results` of evaluator `backend_id` (see NonFiniteOrigin).
NonFiniteOrigin nonFiniteOrigin(const std::vector<TermComparison>& results, const std::string& backend_id);

/// Compares `out` (passes in the order of makePasses(scene.state), i.e. ev.terms)
/// with the reference, using precomputed tolerances `tol` (deriveTolerances). An
/// output with the wrong number or size of passes gives Fail for every term, with
/// the reason.
std::vector<TermComparison> compareEvaluator(const Scene& scene, const SampleSet& samples,
                                             const ref::SampleEvaluation<double>& ev,
                                             const CaseTolerance& tol, const RenderOutput& out,
                                             const std::string& backend_id);

/// Same, deriving the tolerances itself (use the overload above for several evaluators).
std::vector<TermComparison> compareEvaluator(const Scene& scene, const SampleSet& samples,
                                             const ref::SampleEvaluation<double>& ev,
                                             const RenderOutput& out, const std::string& backend_id);

/// One entry per term with status Skip or NotApplicable and `reason` (no statistics).
std::vector<TermComparison> notCompared(const ref::SampleEvaluation<double>& ev, const CaseTolerance& tol,
                                        const std::string& backend_id, Status status,
                                        const std::string& reason);

/// Overall status of one evaluator's results: Fail if any term fails, else Pass if
/// any passes, else Skip / NotApplicable as the entries say (Skip if mixed or empty).
Status overallStatus(const std::vector<TermComparison>& results, const std::string& backend_id);

}  // namespace glp
