// Tolerance profiles: how far from the double reference a value may land, judged the
// way a conformance engineer asks for (docs/tolerance-profiles.md).
//
//   strict   the first-order float bound of tolerance.hpp, with llvmpipe's measured
//            exp2/log2 accuracy (2^-18): what a correct float implementation on Mesa
//            may give. The default; its results are those of glparity without profiles.
//   spec     the same model with the arithmetic GL 2.1 §2.1.1 asks for (about 1 part in
//            10^5 per operation) and the GLSL precision table's exp2 / log2 bounds, from
//            which pow = exp2(y·log2 x) inherits, without llvmpipe's polynomial constant.
//   conform  the GLES1 conformance tests' colour epsilon, 1/(2^b − 1) + 2^-13 per
//            channel at the read-back's b bits (b = 8 for a float read-back), never less
//            than the strict bound.
//   piglit   piglit's probe tolerance: 0.01 per channel, or 3/2^b where that is larger
//            for a b-bit read-back (piglit_set_tolerance_for_bits), never less than the
//            strict bound.
//
// Every profile keeps the ambiguity of tolerance.hpp (the samples next to a step of the
// lighting equation stay excluded). A b-bit read-back sees clamp(value, 0, 1) rounded to
// k/(2^b − 1) (GL 2.1 §2.14.9); strict and spec judge it by the bytes their float bound
// allows (ToleranceInfo::Rule::Quantized), conform and piglit by their ε on the value
// read back (Rule::ReadbackEpsilon).
#pragma once
#include <string>
#include <vector>
#include "judge/tolerance.hpp"

namespace glp {

enum class ToleranceProfile { Strict, Spec, Conform, Piglit };

/// "strict", "spec", "conform", "piglit".
std::string profileName(ToleranceProfile p);
/// Every profile's name, in the order above.
std::vector<std::string> toleranceProfileNames();
/// The profile named `text`. Throws InputError(option, text, reason) naming the profiles
/// and the nearest one ("did you mean 'spec'?").
ToleranceProfile parseToleranceProfile(const std::string& text, const std::string& option = "--tolerance");

/// The float-arithmetic model a profile derives its bound with: the strict model for
/// strict, conform and piglit (their own ε is laid over it), specModel() for spec.
ToleranceModel toleranceModelFor(ToleranceProfile p);
/// GL 2.1 §2.1.1 "about 1 part in 10^5" per operation; the GLSL exp2 (3 + 2|x| ULP) and
/// log2 (3 ULP, absolute 2^-21 on [0.5, 2]) bounds; no implementation constant for pow.
ToleranceModel specModel();

/// Relative error of one operation under spec (GL 2.1 §2.1.1).
inline constexpr double kSpecOperationError = 1e-5;
/// The colour bits a float read-back is judged at by conform (docs/tolerance-profiles.md).
inline constexpr int kConformFloatBits = 8;

/// The GLES1 conformance colour epsilon at b bits: 1/(2^b − 1) + 2^-13.
double conformEpsilon(int bits);
/// piglit's probe tolerance: 0.01 for a float read-back (bits 0); for b bits the larger
/// of 0.01 and 3/2^b (piglit_set_tolerance_for_bits; 1.0 below 2 bits).
double piglitTolerance(int bits);
/// One step of a b-bit unsigned normalized value: 1/(2^b − 1).
double fixedPointStep(int bits);
/// The value a b-bit buffer stores for `v` (GL 2.1 §2.14.9): clamped to [0, 1], then
/// round to nearest of v·(2^b − 1); returns the integer k.
long quantize(double v, int bits);

/// The tolerance one evaluator is judged with: `base` (deriveTolerances under
/// toleranceModelFor(p)) laid under profile `p` for a read-back of `bits` bits per
/// channel (0: float). Strict and spec on a float read-back return `base` itself; the
/// others rewrite abs, rule, readback_bits and the derivation, keeping float_bound and
/// the ambiguity.
CaseTolerance judgedTolerance(const CaseTolerance& base, ToleranceProfile p, int bits);

/// One paragraph on the profile for report headers and the JSON's "tolerance_model"
/// (strict: toleranceModelSummary() itself).
std::string toleranceProfileSummary(ToleranceProfile p);

}  // namespace glp
