#include "judge/tolerance_profile.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/errors.hpp"
#include "core/format.hpp"
#include "core/scene_json.hpp"

namespace glp {

namespace {

constexpr ToleranceProfile kAll[] = {ToleranceProfile::Strict, ToleranceProfile::Spec, ToleranceProfile::Conform,
                                     ToleranceProfile::Piglit};

std::string sig3(double v) { return fmt::formatted(v, "%.3g"); }

}  // namespace

std::string profileName(ToleranceProfile p) {
  switch (p) {
    case ToleranceProfile::Strict: return "strict";
    case ToleranceProfile::Spec: return "spec";
    case ToleranceProfile::Conform: return "conform";
    case ToleranceProfile::Piglit: return "piglit";
  }
  return "strict";
}

std::vector<std::string> toleranceProfileNames() {
  std::vector<std::string> v;
  for (ToleranceProfile p : kAll) v.push_back(profileName(p));
  return v;
}

ToleranceProfile parseToleranceProfile(const std::string& text, const std::string& option) {
  for (ToleranceProfile p : kAll)
    if (profileName(p) == text) return p;
  // Four names: the nearest is always offered (the first of equals), beside the list.
  std::string near;
  size_t best = SIZE_MAX;
  for (const std::string& n : toleranceProfileNames())
    if (const size_t d = scene_detail::editDistance(text, n); d < best) {
      best = d;
      near = n;
    }
  throw InputError(option, text,
                   "unknown tolerance profile (did you mean '" + near +
                       "'?); known: strict, spec, conform, piglit (docs/tolerance-profiles.md)");
}

ToleranceModel specModel() {
  ToleranceModel m;
  m.name = "spec";
  m.op_u = kSpecOperationError;
  m.pow_poly_rel = 0;
  m.fn_u = kUnitRoundoff;
  m.derivation_prefix = "spec (u = 1e-5 per operation, GL 2.1 \u00a72.1.1; pow from the GLSL exp2/log2 bounds): ";
  return m;
}

ToleranceModel toleranceModelFor(ToleranceProfile p) {
  if (p == ToleranceProfile::Spec) return specModel();
  return ToleranceModel{};
}

double fixedPointStep(int bits) { return 1.0 / (std::ldexp(1.0, bits) - 1.0); }

double conformEpsilon(int bits) { return fixedPointStep(bits) + 0x1p-13; }

double piglitTolerance(int bits) {
  if (bits <= 0) return 0.01;
  if (bits < 2) return 1.0;
  return std::max(0.01, 3.0 / std::ldexp(1.0, bits));
}

long quantize(double v, int bits) {
  const double m = std::ldexp(1.0, bits) - 1.0;
  const double c = std::clamp(v, 0.0, 1.0);
  return static_cast<long>(std::floor(c * m + 0.5));
}

CaseTolerance judgedTolerance(const CaseTolerance& base, ToleranceProfile p, int bits) {
  const bool fixed = bits > 0;
  if (!fixed && (p == ToleranceProfile::Strict || p == ToleranceProfile::Spec)) return base;
  CaseTolerance out = base;
  const double half_step = fixed ? 0.5 * fixedPointStep(bits) : 0.0;
  const std::string read = fixed ? std::to_string(bits) + "-bit read-back" : "float read-back";
  for (ToleranceInfo& t : out.terms) {
    t.profile = profileName(p);
    t.readback_bits = bits;
    // The float-arithmetic bound, and what it allows at most once the buffer rounds.
    std::array<double, 4> pushed{};
    for (int c = 0; c < t.channel_count; ++c) pushed[size_t(c)] = t.float_bound[size_t(c)] + half_step;
    std::string head;
    if (p == ToleranceProfile::Strict || p == ToleranceProfile::Spec) {
      t.rule = ToleranceInfo::Rule::Quantized;
      t.abs = pushed;
      head = profileName(p) + " on a " + read + ": the stored value must be one that [ref \u2212 b, ref + b] rounds to"
             " (b the float bound), i.e. |err| \u2264 b + 0.5/" + sig3(std::ldexp(1.0, bits) - 1) + " = " +
             sig3(t.maxAbs()) + "; where that interval holds a rounding boundary the sample is ambiguous";
    } else {
      const int b = fixed ? bits : kConformFloatBits;
      const double eps = p == ToleranceProfile::Conform ? conformEpsilon(b) : piglitTolerance(bits);
      t.rule = fixed ? ToleranceInfo::Rule::ReadbackEpsilon : ToleranceInfo::Rule::Float;
      for (int c = 0; c < t.channel_count; ++c) t.abs[size_t(c)] = std::max(eps, pushed[size_t(c)]);
      const std::string strict_part = fixed ? "strict bound + half a step " : "strict bound ";
      if (p == ToleranceProfile::Conform)
        head = "conform on a " + read + ": max(\u03b5 = 1/(2^" + std::to_string(b) + " \u2212 1) + 2^-13 = " + sig3(eps) +
               (fixed ? "" : " (a float buffer judged as 8-bit)") + ", " + strict_part + sig3(pushed[0]) + "..) = " +
               sig3(t.maxAbs());
      else
        head = "piglit on a " + read + ": max(" +
               (fixed ? "0.01, 3/2^" + std::to_string(bits) + " = " + sig3(eps)
                      : std::string("0.01 (piglit's default probe tolerance)")) +
               ", " + strict_part + sig3(pushed[0]) + "..) = " + sig3(t.maxAbs());
    }
    t.derivation = head + "; float bound: " + t.derivation;
  }
  return out;
}

std::string toleranceProfileSummary(ToleranceProfile p) {
  switch (p) {
    case ToleranceProfile::Strict: return toleranceModelSummary();
    case ToleranceProfile::Spec:
      return "profile spec: the strict model's first-order bound with u = 1e-5 per operation (GL 2.1 2.1.1: about 1 part"
             " in 10^5) and pow = exp2(y*log2 x) bounded by the GLSL precision table alone (exp2 3 + 2|x| ULP, log2 3 ULP or"
             " absolute 2^-21 on [0.5, 2]), without llvmpipe's 2^-18; samples near a step excluded as in strict (bands"
             " widened by the larger error). A b-bit read-back must hold a value that [ref - tol, ref + tol] rounds to.";
    case ToleranceProfile::Conform:
      return "profile conform: per channel max(1/(2^b - 1) + 2^-13, strict bound) at the read-back's b bits (GLES1"
             " conformance colour epsilon; a float read-back is judged as b = 8), on the clamped value a b-bit buffer"
             " holds; samples near a step excluded as in strict.";
    case ToleranceProfile::Piglit:
      return "profile piglit: per channel max(0.01, strict bound) on a float read-back, max(0.01, 3/2^b, strict bound)"
             " on a b-bit one (piglit's default probe tolerance and piglit_set_tolerance_for_bits), on the clamped value a"
             " b-bit buffer holds; samples near a step excluded as in strict.";
  }
  return toleranceModelSummary();
}

}  // namespace glp
