// Internal to the stability analysis: the reference in float precision with double's
// exponent range (see stability_f24.cpp).
#pragma once
#include <cstdint>
#include "reference/evaluate_samples.hpp"

namespace glp::stability::detail {

/// Term values (as evaluateSamples gives them; no diagnostics) of the reference with
/// every operation rounded to 24 significant bits and no overflow or underflow; to
/// nearest when `random_seed` is 0, else randomly up or down (Monte Carlo arithmetic).
ref::SampleEvaluation<double> evaluateF24(const LightingState& state, const dmat4& eyeFromObject, const SampleSet& s,
                                          uint64_t random_seed = 0);

}  // namespace glp::stability::detail
