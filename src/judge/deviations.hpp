// Known, named deviations of real implementations from GL 2.1 §2.14.1
// (docs/deviations.md). A failing term is attributed to a deviation only
// when EVERY counted sample over tolerance is explained by that deviation's rule
// (state, evaluator, the sample's geometry and the value produced); otherwise it
// stays a plain failure. The status stays "fail": a deviation is a real departure
// from the spec, named so that a reader (and a test) knows which one it is.
#pragma once
#include <string>
#include <vector>
#include "judge/compare.hpp"

namespace glp {

struct KnownDeviation {
  std::string name;         // stable id, e.g. "mesa-color-material-back-only"
  std::string description;  // one sentence: what the implementation does instead
};

/// Every deviation this build can recognise.
const std::vector<KnownDeviation>& knownDeviations();

/// One value of a term that lies outside what a correct implementation may produce.
struct FailingValue {
  size_t sample = 0;
  int channel = 0;
  double value = 0, reference = 0;
  double tolerance = 0;  // what a correct float implementation is allowed here
  /// Half a step of a fixed-point read-back (0.5/(2^b − 1)), 0 for a float one: the
  /// value is clamp(v, 0, 1) rounded, and a deviation's model is compared so.
  double half_step = 0;
};

/// The name of the known deviation whose rule explains EVERY value in `failing` (all of
/// term `term`, an index into ev.terms, produced by an evaluator with these traits: the
/// rules apply by kind, driver and client API, never by id); failing that, the
/// names joined by '+' (rule order) of the deviations that together explain every value,
/// each at least one; or "" when no such set exists or `failing` is empty. Used by the
/// core check and by `glparity stability`.
std::string explainDeviation(const Scene& scene, const SampleSet& samples,
                             const ref::SampleEvaluation<double>& ev, size_t term,
                             const std::vector<FailingValue>& failing, const EvaluatorTraits& evaluator);

/// The description of a known deviation by name, or of each part of an "a+b" name
/// ("" if any part is unknown).
std::string deviationDescription(const std::string& name);

/// Sets TermComparison::deviation (and appends to its reason) for each failing
/// result of `backend_id` whose failing samples a known deviation explains.
void classifyDeviations(const Scene& scene, const SampleSet& samples,
                        const ref::SampleEvaluation<double>& ev, const CaseTolerance& tol,
                        const RenderOutput& out, const std::string& backend_id,
                        const EvaluatorTraits& evaluator, std::vector<TermComparison>& results);

}  // namespace glp
