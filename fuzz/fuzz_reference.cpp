// libFuzzer harness: the reference evaluator (reference/lighting.hpp, the GL 2.1
// §2.14.1 lighting equation) driven with arbitrary lighting states, matrices and
// vertices, in float, double and long double, plus evaluateSamples and the term
// list.
//
// Two modes, chosen by the first byte:
//  * raw: every number is an arbitrary bit pattern (NaN, infinities, huge values,
//    GL-invalid values). The evaluator may return anything, but must not trap:
//    no crash, no sanitizer report.
//  * defined: a GL-valid state (shininess and spot exponent in [0,128], cutoff in
//    [0,90] or 180, attenuations >= 0) with bounded magnitudes, and the inputs
//    checked against every place where the spec leaves the result undefined
//    (a division by zero: normalizing a zero vector, a zero attenuation
//    denominator, a singular modelview, a vertex at a light's position, a half
//    vector of zero length), and against float overflow (an eye-space normal
//    longer than 1.05 without GL_NORMALIZE lets (n.h)^128 exceed float's range).
//    There the result must be finite, the clamped colour in [0,1], and a second
//    evaluation bit-identical.
#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include "reference/evaluate_samples.hpp"
#include "reference/lighting.hpp"
#include "reference/terms.hpp"

namespace {

using namespace glp;

struct Gen {
  FuzzedDataProvider& fdp;
  bool raw;
  /// Raw: any double bit pattern. Defined: a float in [lo, hi].
  double num(double lo, double hi) {
    if (raw) {
      const uint64_t bits = fdp.ConsumeIntegral<uint64_t>();
      double d;
      std::memcpy(&d, &bits, sizeof d);
      return d;
    }
    return double(float(fdp.ConsumeFloatingPointInRange<double>(lo, hi)));
  }
  dvec4 color() { return {num(-2, 2), num(-2, 2), num(-2, 2), num(-2, 2)}; }
  bool flag() { return fdp.ConsumeBool(); }
  /// Affine (defined mode) matrix with entries in [-4, 4].
  dmat4 matrix() {
    dmat4 m(1.0);
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r)
        if (raw || r < 3) m[c][r] = num(-4, 4);
    return m;
  }
};

LightingState makeState(Gen& g) {
  LightingState s = defaultLightingState();
  for (Light& l : s.lights) {
    l.enabled = g.flag();
    if (!g.flag()) continue;  // keep GL's defaults for this light
    l.ambient = g.color();
    l.diffuse = g.color();
    l.specular = g.color();
    l.position = {g.num(-8, 8), g.num(-8, 8), g.num(-8, 8), g.flag() ? 0.0 : g.num(-2, 2)};
    l.spot_direction = {g.num(-1, 1), g.num(-1, 1), g.num(-1, 1)};
    l.spot_exponent = g.num(0, 128);
    l.spot_cutoff = g.raw ? g.num(0, 0) : (g.flag() ? 180.0 : g.num(0, 90));
    l.constant_attenuation = g.num(0, 2);
    l.linear_attenuation = g.num(0, 2);
    l.quadratic_attenuation = g.num(0, 2);
  }
  for (Material* m : {&s.front, &s.back}) {
    m->ambient = g.color();
    m->diffuse = g.color();
    m->specular = g.color();
    m->emission = g.color();
    m->shininess = g.num(0, 128);
  }
  s.model.ambient = g.color();
  s.model.local_viewer = g.flag();
  s.model.two_side = g.flag();
  s.model.separate_specular = g.flag();
  s.color_material.enabled = g.flag();
  s.color_material.face = static_cast<Face>(g.fdp.ConsumeIntegralInRange<int>(0, 2));
  s.color_material.mode = static_cast<ColorMaterialMode>(g.fdp.ConsumeIntegralInRange<int>(0, 4));
  s.normalize = g.flag();
  s.rescale_normal = g.flag();
  s.specular_model = g.flag() ? SpecularModel::Phong : SpecularModel::Blinn;
  s.clamp_color = g.flag();
  s.eyeFromLight = g.matrix();
  return s;
}

/// double -> float without the undefined conversion of out-of-range values.
float toF(double x) {
  if (std::isnan(x)) return NAN;
  if (x >= 0x1.ffffffp+127) return INFINITY;
  if (x <= -0x1.ffffffp+127) return -INFINITY;
  return float(x);
}

double len(const dvec3& v) { return std::sqrt(glm::dot(v, v)); }
double det3(const dmat4& m) { return glm::determinant(dmat3(m)); }

/// False where GL 2.1 leaves the lighting of this vertex undefined (or where the
/// margins are too thin for float): only then may the result be NaN or infinite.
bool defined(const LightingState& s, const dmat4& mv, const dvec3& p, const dvec3& n) {
  if (std::fabs(det3(mv)) < 1e-2 || std::fabs(det3(s.eyeFromLight)) < 1e-2) return false;
  const dmat3 inv = glm::inverse(dmat3(mv));
  dvec3 n_eye = glm::transpose(inv) * n;
  if (len(n_eye) < 1e-3) return false;  // normalize(0), and a zero normal for the dot products
  if (s.rescale_normal && !s.normalize) n_eye /= len(dvec3(inv[0][2], inv[1][2], inv[2][2]));
  // Not undefined, but out of float's range: with |n| > 1 the specular power
  // (n.h)^128 overflows float; the comparison is made only where it cannot.
  if (!s.normalize && len(n_eye) > 1.05) return false;
  const dvec3 v = dvec3(mv * dvec4(p, 1.0));
  if ((s.model.local_viewer) && len(v) < 1e-2) return false;  // normalize(-V) at the eye
  for (const Light& l : s.lights) {
    if (!l.enabled) continue;
    const dvec4 pe = s.eyeFromLight * l.position;
    dvec3 vp;
    if (pe.w == 0) {
      if (len(dvec3(pe)) < 1e-2) return false;
      vp = glm::normalize(dvec3(pe));
    } else {
      if (std::fabs(pe.w) < 1e-2) return false;
      const dvec3 to = dvec3(pe) / pe.w - v;
      const double d = len(to);
      if (d < 1e-2) return false;  // the vertex sits on the light
      if (l.constant_attenuation + l.linear_attenuation * d + l.quadratic_attenuation * d * d < 1e-3) return false;
      vp = to / d;
    }
    if (l.spot_cutoff != 180 && len(dmat3(s.eyeFromLight) * l.spot_direction) < 1e-3) return false;
    const dvec3 e = s.model.local_viewer ? glm::normalize(-v) : dvec3(0, 0, 1);
    if (s.specular_model == SpecularModel::Blinn && len(vp + e) < 1e-3) return false;  // ĥ of a zero h
  }
  return true;
}

template <class T> bool finite(const ref::Lit<T>& r) {
  for (int k = 0; k < 4; ++k)
    if (!std::isfinite(double(r.color[k])) || !std::isfinite(double(r.primary[k]))) return false;
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(double(r.secondary[k]))) return false;
  return true;
}

template <class T>
void run(const LightingState& s, const dmat4& mv, const dvec3& p, const dvec3& n, const dvec4& c, bool front,
         bool must_be_finite) {
  using V3 = ref::vec3<T>;
  using V4 = ref::vec4<T>;
  const ref::Plan<T> plan = ref::makePlan<T>(s, mv);
  auto t = [](double x) { return sizeof(T) == sizeof(float) ? T(toF(x)) : T(x); };
  const V3 pt(t(p.x), t(p.y), t(p.z)), nt(t(n.x), t(n.y), t(n.z));
  const V4 ct(t(c.x), t(c.y), t(c.z), t(c.w));
  const ref::Lit<T> a = ref::evaluate(plan, pt, nt, ct, front);
  if (!must_be_finite) return;
  if (!finite(a)) {
    std::fprintf(stderr, "non-finite result (%zu-byte scalar) where the spec defines it\n", sizeof(T));
    std::abort();
  }
  if (s.clamp_color)
    for (int k = 0; k < 4; ++k)
      if (!(a.color[k] >= T(0) && a.color[k] <= T(1))) std::abort();
  // Determinism: the same inputs give the same bits.
  const ref::Lit<T> b = ref::evaluate(ref::makePlan<T>(s, mv), pt, nt, ct, front);
  // (Compared by value: long double's 16 bytes hold 6 of padding.)
  for (int k = 0; k < 4; ++k)
    if (!(a.color[k] == b.color[k]) || !(a.primary[k] == b.primary[k])) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  FuzzedDataProvider fdp(data, size);
  Gen g{fdp, fdp.ConsumeBool()};
  const LightingState s = makeState(g);
  const dmat4 mv = g.matrix();
  const dvec3 p(g.num(-4, 4), g.num(-4, 4), g.num(-4, 4));
  const dvec3 n(g.num(-1, 1), g.num(-1, 1), g.num(-1, 1));
  const dvec4 c = g.color();
  const bool front = g.flag();
  const bool must = !g.raw && defined(s, mv, p, n);
  if (std::getenv("GLP_FUZZ_REFERENCE_STATS")) {  // how often the strict check applies
    static size_t runs = 0, strict = 0;
    ++runs;
    strict += must ? 1 : 0;
    if ((runs & (runs - 1)) == 0) std::fprintf(stderr, "fuzz_reference: %zu of %zu inputs checked strictly\n", strict, runs);
  }
  run<float>(s, mv, p, n, c, front, must);
  run<double>(s, mv, p, n, c, front, must);
  run<long double>(s, mv, p, n, c, front, must);

  // The term list, the passes and the multi-sample path (single thread).
  (void)activeTerms(s);
  (void)makePasses(s);
  SampleSet ss;
  const size_t count = fdp.ConsumeIntegralInRange<size_t>(0, 4);
  ss.resize(count);
  for (size_t i = 0; i < count; ++i) {
    for (int k = 0; k < 3; ++k) ss.pos_obj[k][i] = toF(k == 0 ? p.x + double(i) * 0.01 : p[k]);
    for (int k = 0; k < 3; ++k) ss.nrm_obj[k][i] = toF(n[k]);
    for (int k = 0; k < 4; ++k) ss.color[k][i] = toF(c[k]);
    ss.front_facing[i] = front ? 1 : 0;
  }
  const auto ev = ref::evaluateSamples<double>(s, mv, ss, 1);
  if (ev.terms.empty() || ev.values.size() != ev.terms.size()) std::abort();
  return 0;
}
