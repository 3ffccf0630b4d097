// The reference evaluated in "float precision, double range": every operation is
// computed in double and rounded to a 24-bit significand, with double's exponent
// range (no overflow at 3.4e38, no denormals or flush below 1.2e-38).
//
// This is the rounding a correct float implementation of the spec's formulas cannot
// avoid (h = VP + VPe cancelling near h = 0, cos rounding to 1 near a cone of cutoff 0,
// ...), without the failures of float's range (|v|^2 overflowing above ~1.8e19 or
// flushing below ~1e-19) that a robust implementation avoids. The analysis takes the
// former into the bound and judges the latter.
//
// The F24 type and its std:: overloads must be declared before lighting.hpp's
// templates are defined (qualified calls such as std::sqrt are looked up there), so this
// file includes nothing of the project before them.
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

namespace glp::stability::detail {

/// Rounding mode of the current thread's F24 arithmetic: to nearest, or random
/// (each result rounded up or down with probability 1/2, as Monte Carlo arithmetic
/// does to sample the rounding a different but correct implementation makes:
/// rsqrt for 1/sqrt, fused operations, another summation order).
struct RoundingMode {
  bool random = false;
  uint64_t state = 0x9e3779b97f4a7c15ull;
  bool bit() {  // xorshift64*
    state ^= state >> 12;
    state ^= state << 25;
    state ^= state >> 27;
    return ((state * 0x2545F4914F6CDD1Dull) >> 63) != 0;
  }
};
inline thread_local RoundingMode g_rounding;

inline double round24(double x) {
  if (x == 0 || !std::isfinite(x)) return x;
  int e = 0;
  const double m = std::ldexp(std::frexp(x, &e), 24);  // |m| in [2^23, 2^24)
  double r;
  if (g_rounding.random) {
    const double lo = std::floor(m);
    r = (lo == m || !g_rounding.bit()) ? lo : lo + 1;
  } else {
    r = std::nearbyint(m);  // ties to even
  }
  return std::ldexp(r, e - 24);
}

struct F24 {
  double v;
  F24() = default;
  template <class U, std::enable_if_t<std::is_arithmetic_v<U>, int> = 0>
  F24(U x) : v(round24(double(x))) {}
  explicit operator double() const { return v; }
  F24& operator+=(F24 o) { v = round24(v + o.v); return *this; }
  F24& operator-=(F24 o) { v = round24(v - o.v); return *this; }
  F24& operator*=(F24 o) { v = round24(v * o.v); return *this; }
  F24& operator/=(F24 o) { v = round24(v / o.v); return *this; }
};
inline F24 raw(double x) { F24 f; f.v = round24(x); return f; }
inline F24 operator+(F24 a, F24 b) { return raw(a.v + b.v); }
inline F24 operator-(F24 a, F24 b) { return raw(a.v - b.v); }
inline F24 operator*(F24 a, F24 b) { return raw(a.v * b.v); }
inline F24 operator/(F24 a, F24 b) { return raw(a.v / b.v); }
inline F24 operator-(F24 a) { F24 f; f.v = -a.v; return f; }
inline F24 operator+(F24 a) { return a; }
inline bool operator<(F24 a, F24 b) { return a.v < b.v; }
inline bool operator>(F24 a, F24 b) { return a.v > b.v; }
inline bool operator<=(F24 a, F24 b) { return a.v <= b.v; }
inline bool operator>=(F24 a, F24 b) { return a.v >= b.v; }
inline bool operator==(F24 a, F24 b) { return a.v == b.v; }
inline bool operator!=(F24 a, F24 b) { return a.v != b.v; }

}  // namespace glp::stability::detail

namespace std {
template <> struct numeric_limits<glp::stability::detail::F24> : numeric_limits<double> {
  static constexpr bool is_iec559 = true;  // what glm asks of a floating-point type
};
// Correctly rounded (to 24 bits) elementary functions. Overloads in std are what the
// reference's qualified calls (std::sqrt, std::pow, std::cos) find.
inline glp::stability::detail::F24 sqrt(glp::stability::detail::F24 x) { return glp::stability::detail::raw(std::sqrt(x.v)); }
inline glp::stability::detail::F24 pow(glp::stability::detail::F24 x, glp::stability::detail::F24 y) {
  return glp::stability::detail::raw(std::pow(x.v, y.v));
}
inline glp::stability::detail::F24 cos(glp::stability::detail::F24 x) { return glp::stability::detail::raw(std::cos(x.v)); }
inline glp::stability::detail::F24 sin(glp::stability::detail::F24 x) { return glp::stability::detail::raw(std::sin(x.v)); }
inline glp::stability::detail::F24 abs(glp::stability::detail::F24 x) { return glp::stability::detail::raw(std::abs(x.v)); }
inline bool isfinite(glp::stability::detail::F24 x) { return std::isfinite(x.v); }
}  // namespace std

#include "tools/stability/stability_f24.hpp"

namespace glp::stability::detail {

ref::SampleEvaluation<double> evaluateF24(const LightingState& state, const dmat4& eyeFromObject, const SampleSet& s,
                                          uint64_t random_seed) {
  using T = F24;
  struct Mode {
    RoundingMode saved = g_rounding;
    ~Mode() { g_rounding = saved; }
  } restore;
  g_rounding.random = random_seed != 0;
  g_rounding.state = random_seed | 1;
  const ref::Plan<T> plan = ref::makePlan<T>(state, eyeFromObject);
  ref::SampleEvaluation<double> out;
  out.terms = activeTerms(state);
  const size_t n = s.size();
  out.values.assign(out.terms.size(), std::vector<double>(4 * n, 0.0));
  for (size_t i = 0; i < n; ++i) {
    const ref::vec3<T> p(T(s.pos_obj[0][i]), T(s.pos_obj[1][i]), T(s.pos_obj[2][i]));
    const ref::vec3<T> nn(T(s.nrm_obj[0][i]), T(s.nrm_obj[1][i]), T(s.nrm_obj[2][i]));
    const ref::vec4<T> c(T(s.color[0][i]), T(s.color[1][i]), T(s.color[2][i]), T(s.color[3][i]));
    const ref::Lit<T> lit = ref::evaluate(plan, p, nn, c, s.front_facing[i] != 0);
    for (size_t t = 0; t < out.terms.size(); ++t) {
      const TermId& id = out.terms[t];
      ref::vec3<T> v(0);
      switch (id.kind) {
        case TermKind::Emission: v = lit.emission; break;
        case TermKind::SceneAmbient: v = lit.scene_ambient; break;
        case TermKind::Ambient: v = lit.light[size_t(id.light)].ambient; break;
        case TermKind::Diffuse: v = lit.light[size_t(id.light)].diffuse; break;
        case TermKind::Specular: v = lit.light[size_t(id.light)].specular; break;
        case TermKind::Sum: v = ref::vec3<T>(lit.color); break;
      }
      double* dst = &out.values[t][4 * i];
      dst[0] = double(v.x);
      dst[1] = double(v.y);
      dst[2] = double(v.z);
      dst[3] = double(id.kind == TermKind::Sum ? lit.color.w : lit.primary.w);
    }
  }
  return out;
}

}  // namespace glp::stability::detail
