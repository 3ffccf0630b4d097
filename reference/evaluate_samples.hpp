// The reference evaluator over a whole SampleSet, term by term, multithreaded.
#pragma once
#include <vector>
#include "reference/lighting.hpp"
#include "reference/samples.hpp"
#include "reference/terms.hpp"

namespace glp::ref {

/// Per-term values for every sample, in the precision T.
template <class T> struct SampleEvaluation {
  std::vector<TermId> terms;            // activeTerms(state): ... , Sum last
  std::vector<std::vector<T>> values;   // [term][4*sample]: RGBA; terms carry the lit alpha
  /// Diagnostics per enabled light (index into `lights`), per sample:
  std::vector<int> lights;              // light indices in the plan
  std::vector<std::vector<T>> n_dot_vp; // n·VP (unclamped)
  std::vector<std::vector<T>> n_dot_h;  // n·ĥ (Blinn) or R·VP_e (Phong), unclamped
  std::vector<std::vector<T>> spot_cos; // −VP·ŝ_d (for distance to the cutoff)
};

/// Evaluates every active term at every sample. `threads` 0 = hardware concurrency.
template <class T>
SampleEvaluation<T> evaluateSamples(const LightingState& state, const dmat4& eyeFromObject,
                                    const SampleSet& samples, unsigned threads = 0);

extern template SampleEvaluation<float> evaluateSamples<float>(const LightingState&, const dmat4&, const SampleSet&, unsigned);
extern template SampleEvaluation<double> evaluateSamples<double>(const LightingState&, const dmat4&, const SampleSet&, unsigned);
extern template SampleEvaluation<long double> evaluateSamples<long double>(const LightingState&, const dmat4&, const SampleSet&, unsigned);

}  // namespace glp::ref
