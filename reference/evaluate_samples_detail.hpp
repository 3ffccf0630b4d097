// Internals of reference/evaluate_samples.cpp, exposed for the tests and benchmarks.
//
// evaluateSamples() runs a blocked structure-of-arrays kernel: blocks of
// kEvaluateBlock samples, each step of reference/lighting_impl.hpp's evaluate() done
// for the whole block in one loop over plain arrays, so the compiler vectorizes it
// (SSE2 everywhere, AVX2 where the CPU has it: the double and float kernels are
// compiled twice and picked at load time). Every operation is the one evaluate()
// performs, in the same order and precision, and no multiply-add is fused, so the
// results are bit-identical to calling evaluate() per sample (tests/unit/tools/timing/test_timing.cpp
// checks it on the whole scene corpus and on random and special inputs). Only pow
// stays a scalar libm call per sample, as in evaluate(). The blocks are shared out to
// a pool of worker threads that lives as long as the process.
#pragma once
#include "reference/evaluate_samples.hpp"

namespace glp::ref {

/// Samples per kernel block.
inline constexpr size_t kEvaluateBlock = 64;

/// The definition the kernel must match bit for bit: evaluate() called per sample, on
/// one thread. Slow; for tests and benchmarks.
template <class T>
SampleEvaluation<T> evaluateSamplesPerSample(const LightingState& state, const dmat4& eyeFromObject,
                                             const SampleSet& samples);

extern template SampleEvaluation<float> evaluateSamplesPerSample<float>(const LightingState&, const dmat4&, const SampleSet&);
extern template SampleEvaluation<double> evaluateSamplesPerSample<double>(const LightingState&, const dmat4&, const SampleSet&);
extern template SampleEvaluation<long double> evaluateSamplesPerSample<long double>(const LightingState&, const dmat4&, const SampleSet&);

/// Which instruction set the double kernel runs with on this CPU: "avx2" or "sse2".
const char* evaluateKernelIsa();

}  // namespace glp::ref
