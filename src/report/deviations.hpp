// Known, named deviations of real implementations from GL 2.1 §2.14.1
// (../shared/GL-LIGHTING.md §5–§6). A failing term is attributed to a deviation only
// when EVERY counted sample over tolerance is explained by that deviation's rule
// (state, evaluator, the sample's geometry and the value produced); otherwise it
// stays a plain failure. The status stays "fail": a deviation is a real departure
// from the spec, named so that a reader (and a test) knows which one it is.
#pragma once
#include <string>
#include <vector>
#include "compare.hpp"

namespace glp {

struct KnownDeviation {
  std::string name;         // stable id, e.g. "mesa-color-material-back-only"
  std::string description;  // one sentence: what the implementation does instead
};

/// Every deviation this build can recognise.
const std::vector<KnownDeviation>& knownDeviations();

/// Sets TermComparison::deviation (and appends to its reason) for each failing
/// result of `backend_id` whose failing samples a known deviation explains.
void classifyDeviations(const Scene& scene, const SampleSet& samples,
                        const ref::SampleEvaluation<double>& ev, const CaseTolerance& tol,
                        const RenderOutput& out, const std::string& backend_id,
                        std::vector<TermComparison>& results);

}  // namespace glp
