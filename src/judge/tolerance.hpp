// Derived per-term, per-channel tolerances, and the samples that lie too close to a
// step of the lighting equation to be judged ("ambiguous", docs/exclusion-rules.md).
//
// The model (all bounds are first-order forward-error bounds for a correct float
// implementation that lights the same float inputs; u = 2^-24, one float ULP ≤ 2u):
//
//  * Every term is C · X · Y: C a product of float colours (and the attenuation),
//    X the geometric factor (diffuse: n·VP; specular: (n·ĥ)^s or (R·VP_e)^s) and Y the
//    spot factor (−VP·ŝ)^e (1 without a cone).
//  * Products and sums round: |C| gets kBase[kind]·u relative; attenuation adds
//    2·ε_d + kAttPoly·u (d² doubles the distance error, the polynomial and the
//    2.5-ULP division round). pow = exp2(a·log2 x) adds kPowPolyRel (llvmpipe's
//    polynomials, 18–20 correct bits, docs/exclusion-rules.md) plus the log2 error
//    (absolute 2^-21 in [0.5,2], 3 ULP outside, GLSL 4.50 §4.7.1) times the condition
//    number a, plus exp2's (3+2|a·log2 x|) ULP.
//  * The dot products n·VP, n·ĥ, −VP·ŝ of float-normalized vectors have an absolute
//    error δ(c) = ρ·|c| + τ·sin + kDot·u, where c is the cosine, ρ the sum of the two
//    vectors' length (radial) errors and τ their direction (tangential) errors, each
//    counted from the float operations that built them (transform, subtraction,
//    normalize with inversesqrt 2 ULP). A positional light close to the vertex
//    relative to the coordinates' magnitude amplifies VP's error by (|P|+|V|)/d;
//    a short h = VP + VP_e amplifies ĥ's by 1/|h|.
//  * δ propagates through x^a exactly: Δ = max(|(x+δ)^a − x^a|, |x^a − (x−δ)^a|), so
//    x^s's condition number s, and the blow-up of a < 1 near 0, come out by themselves.
//  * A sample's bound is |ref|·(relative part) + C·(Δ_X·Y + X·Δ_Y + Δ_X·Δ_Y). The
//    term's tolerance for a channel is the LARGEST sample bound over the counted
//    samples (tails near 0 are thereby measured against the term's own scale), plus a
//    floor of kFloorUlps ULPs of the channel's peak (at least FLT_MIN, since denormals
//    may flush to zero).
//  * Sum: the per-term tolerances add (the errors of independent terms add), plus one
//    rounding per addition (kSumAdd·u per term of Σ peaks); clamping is 1-Lipschitz,
//    so it never amplifies. Alpha is d_cm's alpha copied: only the floor.
//  * Ambiguous samples: |n·VP| ≤ δ (the specular switch f_i), |−VP·ŝ − cos cutoff| ≤
//    δ + kCosCutoff·u (the cone edge), and ill-conditioned geometry (|h| <
//    kMinHalfLength, (|P|+|V|)/d > kMaxCancellation, |n| ≈ 0) may legally land on
//    either side of a step or be unspecified; they are excluded and counted apart.
//    The Sum is ambiguous where any of its terms is.
//  * Out of float range (kFloatRange, every term): where a factor that does not depend
//    on the colours, of any enabled light, exceeds FLT_MAX in exact arithmetic ((n·ĥ)^s
//    with |n| > 1 after GL_RESCALE_NORMAL on a non-uniform modelview, say, or the
//    attenuation of k0 = k1 = k2 = 0). A float implementation then holds Inf, and an
//    implementation that evaluates a light whose colours are zero (fixed function
//    does: the colours are not in its program key) gets 0·Inf = NaN in every pass. GL
//    2.1 §2.1.1 asks for magnitudes up to 2^32 only and defines x·0 = 0 only for
//    finite x, so the result is unspecified there; the reference, which leaves out
//    zero terms, stays finite. Likewise for the terms of one light where a partial
//    product of a term's factors is below FLT_MIN while the whole is not (spot^e =
//    1e-39 times (n·ĥ)^s = 1e29 with |n| > 1): a float implementation may flush the
//    partial product to zero (llvmpipe does), so the term lies anywhere from 0 to its
//    value there (kFloatUnderflow: judged against that range, not excluded).
#pragma once
#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>
#include "reference/evaluate_samples.hpp"
#include "reference/samples.hpp"
#include "core/scene.hpp"
#include "reference/terms.hpp"

namespace glp {

/// Float unit roundoff; one float ULP of a value is at most 2u of it.
inline constexpr double kUnitRoundoff = 0x1p-24;

namespace tolerance_constants {
/// Roundings in a 3-term float dot product, relative to Σ|a_i b_i| (Higham γ_3).
inline constexpr double kDot = 3;
/// Length error of normalize(v) = v·inversesqrt(v·v): the dot 3u, halved by the
/// square root 1.5u, inversesqrt 2 ULP = 4u, the scaling multiply 1u: 6.5u ≤ 7u.
inline constexpr double kNormRadial = 7;
/// Direction error added by normalize(v): the scaling multiply rounds each
/// component by ≤ 1u, i.e. ≤ √3·u of direction.
inline constexpr double kNormTangential = 2;
/// A 4-term matrix·vector row (γ_4 = 4u) plus the double→float rounding of the
/// matrix entries given to GL (1u), relative to |M|·|v|.
inline constexpr double kTransform = 5;
/// Distance d = sqrt(v·v): dot 1.5u, sqrt as 1/inversesqrt (2 + 2.5 ULP = 9u), the
/// subtraction P − V 1u: ≈ 12u (before the cancellation factor).
inline constexpr double kDistance = 12;
/// k0 + k1·d + k2·d²: four roundings (4u) and the 2.5-ULP division (5u).
inline constexpr double kAttPoly = 9;
/// Colour products and the addition into the colour, per term kind (in u):
/// emission is copied (1u for an implementation that adds zeros or multiplies by 1),
/// scene ambient a_cm·a_cs + add, ambient a_cm·a_cli·att·spot + add, diffuse and
/// specular one more multiply (the dot / the pow).
inline constexpr double kBaseEmission = 1, kBaseSceneAmbient = 2, kBaseAmbient = 4,
                        kBaseDiffuse = 5, kBaseSpecular = 5;
/// One rounding per term added into the Sum, relative to Σ of the term peaks.
inline constexpr double kSumAdd = 1;
/// llvmpipe's exp2/log2 polynomials give 18–20 correct bits (docs/exclusion-rules.md).
inline constexpr double kPowPolyRel = 0x1p-18;
/// GLSL log2 absolute error inside [0.5, 2] (GLSL 4.50 §4.7.1).
inline constexpr double kLog2Abs = 0x1p-21;
/// log2 outside [0.5,2] (3 ULP) and exp2's base (3 ULP), in u.
inline constexpr double kLog2Ulp = 6, kExp2Ulp = 6;
/// cos(cutoff·π/180) in float: the angle's 3 roundings times θ·sin θ ≤ 1.6, plus cos.
inline constexpr double kCosCutoff = 6;
/// ULPs of the channel peak allowed everywhere (exactly-zero terms, flushed denormals).
inline constexpr double kFloorUlps = 4;
/// Below this |h| (VP ≈ −VP_e) ĥ's direction is amplified > 256×: treated as undefined.
inline constexpr double kMinHalfLength = 0x1p-8;
/// Above this (|P|+|V|)/d a positional light sits on the vertex: VP is undefined-ish.
inline constexpr double kMaxCancellation = 0x1p10;
}  // namespace tolerance_constants

/// Why a sample is excluded from a term's count (bits). A bit is set on a term only
/// where the values the rule allows differ for that term: where the spec decides the
/// term's value whatever the float rounding (f_i = 0 decisively, outside the cone
/// decisively, a factor that does not depend on the ill-conditioned quantity), the
/// sample is counted.
enum AmbiguityBits : uint8_t {
  kNearSpecularStep = 1,  // |n·VP| within the dot's error: f_i may switch either way
  kNearSpotCutoff = 2,    // −VP·ŝ within error of cos(cutoff): cone edge
  kHalfVectorShort = 4,   // |h| = |VP + VP_e| ≈ 0: ĥ's direction is undefined in float
  kFloatRange = 8,        // a colour-independent factor of an enabled light exceeds FLT_MAX
  kLightOnVertex = 16,    // a positional light (almost) on the vertex: VP's direction is undefined
  kZeroNormal = 32,       // |n| ≈ 0: the normal's direction is undefined
  /// A fixed-point read-back (judge/tolerance_profile.hpp): the interval [ref − tol,
  /// ref + tol] holds a rounding boundary (k + 0.5)/(2^b − 1), so either of two stored
  /// values is correct. Set by the comparison, per channel, never by deriveTolerances.
  kNearRoundingBoundary = 64,
  /// A partial product of a term's factors below FLT_MIN while the whole is a normal
  /// float: an implementation may flush it, so the term lies between 0 and its value.
  /// Not excluded: the comparison judges the sample against that range (not the Sum,
  /// whose range would need every term's share).
  kFloatUnderflow = 128,
  /// The three ill-conditioned-geometry rules together.
  kIllConditioned = kHalfVectorShort | kLightOnVertex | kZeroNormal,
};

/// The reasons `bits` stand for, in words ("n·VP within its float error of 0 (the
/// specular switch f_i)", ...), joined by "; ". Empty for 0.
std::string ambiguityReason(uint8_t bits);

/// The derived tolerance of one term.
struct ToleranceInfo {
  int channel_count = 3;           // 3 (RGB) for terms, 4 (RGBA) for the Sum
  std::array<double, 4> abs{};     // absolute tolerance per channel
  std::array<double, 4> peak{};    // max |reference| over counted samples, per channel
  std::array<double, 4> floor{};   // the floor part of abs
  double shininess = 0;            // exponents the term carries (0 if none)
  double spot_exponent = 0;
  bool has_pow = false;
  size_t bound_sample = std::numeric_limits<size_t>::max();  // sample whose bound set abs (max channel)
  std::string derivation;          // one line, human readable
  /// The tolerance profile that judged (judge/tolerance_profile.hpp): "strict", "spec",
  /// "conform" or "piglit".
  std::string profile = "strict";
  /// How a value is judged against `abs` (judge/tolerance_profile.hpp):
  ///   Float: |value − ref| ≤ abs (a float read-back);
  ///   Quantized: a b-bit read-back judged by the bytes that [ref − float_bound,
  ///     ref + float_bound] rounds to (abs = float_bound + 0.5/(2^b − 1), what that allows
  ///     at most); where it rounds to two, the sample-channel is ambiguous
  ///     (kNearRoundingBoundary);
  ///   ReadbackEpsilon: a b-bit read-back, |value − clamp(ref, 0, 1)| ≤ abs (the suites'
  ///     ε on the value read back).
  enum class Rule : uint8_t { Float, Quantized, ReadbackEpsilon };
  Rule rule = Rule::Float;
  int readback_bits = 0;           // bits per channel of the read-back; 0: float
  std::array<double, 4> float_bound{};  // the float-arithmetic bound before the profile and read-back (= abs for strict on float)
  /// max over RGB of abs (what the text table shows).
  double maxAbs() const;
};

/// Tolerances and ambiguity of a whole case, parallel to ev.terms.
struct CaseTolerance {
  std::vector<ToleranceInfo> terms;
  /// [term][sample]: 0 = counted, else AmbiguityBits.
  std::vector<std::vector<uint8_t>> ambiguous;
};

/// The arithmetic the first-order model assumes (docs/tolerance-profiles.md). The
/// default is the strict model of this header; `spec` (tolerance_profile.hpp
/// specModel) takes GL 2.1 §2.1.1's 1 part in 10^5 per operation and the GLSL bounds of
/// exp2 / log2 without llvmpipe's polynomial constant.
struct ToleranceModel {
  std::string name = "strict";
  /// Relative error of one arithmetic operation (products, sums, dots, transforms,
  /// normalize, the distance, the attenuation polynomial, the cone's cosine).
  double op_u = kUnitRoundoff;
  /// The pow implementation's own relative error on top of the exp2 / log2 bounds.
  double pow_poly_rel = tolerance_constants::kPowPolyRel;
  /// The unit of the exp2 / log2 ULP bounds (a float ULP ≤ 2 of it).
  double fn_u = kUnitRoundoff;
  /// Put in front of every derivation ("" for strict).
  std::string derivation_prefix;
};

/// Derives every term's tolerance and ambiguity for `scene` lit at `samples`, with the
/// double reference `ev` (from evaluateSamples<double> on the same scene and samples),
/// under `model` (default: the strict model). Throws std::invalid_argument if `ev` does
/// not match the samples.
CaseTolerance deriveTolerances(const Scene& scene, const SampleSet& samples,
                               const ref::SampleEvaluation<double>& ev,
                               const ToleranceModel& model = ToleranceModel{});

/// The one-paragraph description of the model, for report headers.
std::string toleranceModelSummary();

}  // namespace glp
