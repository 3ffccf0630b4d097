#include "judge/tolerance.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <stdexcept>

#include "core/format.hpp"
#include "reference/exact.hpp"

namespace glp {

namespace {

using namespace tolerance_constants;
constexpr double kLn2 = 0.69314718055994530942;

/// Error bounds of one light's factors at one sample (see the header's model).
struct LightSampleError {
  double x_spec = 0, dx_spec = 0;  // (n·ĥ)^s and its Δ
  double x_diff = 0, dx_diff = 0;  // max(n·VP,0) and its Δ
  double y = 1, dy = 0;            // spot factor and its Δ
  double att_rel = 0;              // relative error of the attenuation
  double pow_spec_rel = 0, pow_spot_rel = 0;  // the pow implementations' own error
  /// Ambiguity of this light's ambient, diffuse and specular term (AmbiguityBits). Each
  /// rule sets its bit on a term only where the values it allows differ for that term.
  std::array<uint8_t, 3> amb{};
};

/// Absolute error of a float dot of two float-built directions whose exact cosine
/// is c: ρ (length errors) scales the value, τ (direction errors) moves it along
/// the sine, and the dot itself rounds by kDot·u.
double cosError(double c, double rho, double tau, double u) {
  c = std::clamp(c, -1.0, 1.0);
  return rho * std::abs(c) + tau * std::sqrt(std::max(0.0, 1 - c * c)) + kDot * u;
}

/// max |f(x ± δ) − f(x)| for f(x) = max(x,0)^a: the exact propagation of an
/// argument error δ through the clamp and the power (std::pow(0,0) = 1, §2.1.1).
double powDelta(double x, double a, double d) {
  auto f = [a](double t) { return std::pow(std::max(t, 0.0), a); };
  const double base = f(x);
  return std::max(std::abs(f(x + d) - base), std::abs(base - f(x - d)));
}

/// Relative error of an implementation's pow(x, a) = exp2(a·log2 x) itself.
double powRel(double x, double a, const ToleranceModel& m) {
  if (a == 0 || !(x > 0)) return 0;  // x^0 = 1 and 0^a = 0 are exact
  const double u = m.fn_u;
  const double l = std::abs(std::log2(x));
  const double log2_abs = (x >= 0.5 && x <= 2) ? kLog2Abs : kLog2Ulp * u * l;
  return m.pow_poly_rel + kLn2 * a * log2_abs + kExp2Ulp * u * (1 + a * l);
}

double ulpOf(double v) {
  const float f = std::max(static_cast<float>(std::abs(v)), FLT_MIN);
  return std::nextafter(f, INFINITY) - f;
}

/// κ_F = |A|_F |A⁻¹|_F / 3 (1 for a rotation times a uniform scale): how much a
/// transformed normal's relative error exceeds the transform's rounding.
double conditionNumber(const dmat3& a) {
  auto frob = [](const dmat3& m) {
    double s = 0;
    for (int i = 0; i < 3; ++i) s += glm::dot(m[i], m[i]);
    return std::sqrt(s);
  };
  return std::max(1.0, frob(a) * frob(glm::inverse(a)) / 3);
}

double baseUnits(TermKind k) {
  switch (k) {
    case TermKind::Emission: return kBaseEmission;
    case TermKind::SceneAmbient: return kBaseSceneAmbient;
    case TermKind::Ambient: return kBaseAmbient;
    case TermKind::Diffuse: return kBaseDiffuse;
    case TermKind::Specular: return kBaseSpecular;
    case TermKind::Sum: return 0;
  }
  return 0;
}

/// Per light (plan order), per sample error bounds from a fresh double evaluation.
std::vector<std::vector<LightSampleError>> lightErrors(const Scene& scene, const SampleSet& s,
                                                       const ref::Plan<double>& plan, const ToleranceModel& model) {
  const double u = model.op_u;
  const size_t n = s.size();
  std::vector<std::vector<LightSampleError>> out(plan.lights.size(), std::vector<LightSampleError>(n));
  const double kappa = conditionNumber(dmat3(scene.eyeFromObject));
  // Normal: the inverse-transpose transform (κ-amplified), then rescale / normalize.
  const double tau_n = (kTransform * kappa + (plan.normalize ? kNormTangential : 0)) * u;
  const double rho_n = (plan.normalize ? kNormRadial : kTransform * kappa + (plan.rescale ? 2 : 0)) * u;
  // ŝ = normalize(M3·s_d), and VP_e = normalize(−V) for a local viewer.
  const double tau_s = (kTransform + kNormTangential) * u, rho_s = kNormRadial * u;
  const double tau_e = plan.local_viewer ? (kTransform + kNormTangential) * u : 0;
  const double rho_e = plan.local_viewer ? kNormRadial * u : 0;
  for (size_t i = 0; i < n; ++i) {
    const dvec3 p(s.pos_obj[0][i], s.pos_obj[1][i], s.pos_obj[2][i]);
    const dvec3 nn(s.nrm_obj[0][i], s.nrm_obj[1][i], s.nrm_obj[2][i]);
    const dvec4 c(s.color[0][i], s.color[1][i], s.color[2][i], s.color[3][i]);
    const ref::Lit<double> lit = ref::evaluate(plan, p, nn, c, s.front_facing[i] != 0);
    const uint8_t normal_zeros = ref::exactNormalZeros(scene.eyeFromObject, nn);
    const double nlen = glm::length(lit.normal_eye);
    const double vlen = glm::length(lit.position_eye);
    const double shin = lit.back ? plan.back.shininess : plan.front.shininess;
    for (size_t l = 0; l < plan.lights.size(); ++l) {
      const ref::LightPlan<double>& L = plan.lights[l];
      const ref::LightEval<double>& e = lit.light[L.index];
      LightSampleError& r = out[l][i];
      // VP: a positional light's P − V cancels when d ≪ |P| + |V|.
      double amp = 1;
      if (L.positional) amp = (glm::length(dvec3(L.position_eye) / L.position_eye.w) + vlen) / e.distance;
      // Light on the vertex: VP's direction, hence n·VP, n·ĥ and the spot cosine, is
      // undefined in float, while the distance (and so the attenuation) stays small and
      // well-defined in absolute terms.
      const bool on_vertex = !(amp < kMaxCancellation);
      // |n| ≈ 0: the direction of a normalized normal is undefined; without normalize the
      // dot products are tiny and the near-step rule below judges them.
      // With GL_NORMALIZE the length that matters is the one before normalizing: below
      // 2^-63 its float square underflows and normalize(n) has no float direction.
      const double raw_nlen = glm::length(glm::transpose(plan.eyeFromObjectInv) * nn);
      const bool zero_normal = !(nlen > 1e-30) || (plan.normalize && !(raw_nlen > 0x1p-63));
      const bool cancels_to_zero = !(amp < 0x1p22);
      if (!std::isfinite(amp)) amp = kMaxCancellation;
      const double tau_vp = (kTransform * amp + (L.positional ? 1 : 0) + kNormTangential) * u;
      const double rho_vp = kNormRadial * u;
      const double cn = nlen > 0 ? nlen : 1;
      // n·VP = 0 exactly in every float implementation: each product n_j·VP_j has a
      // factor that is exactly 0 (reference/exact.hpp), so the dot's error bound,
      // ∝ Σ|n_j·VP_j|, is 0 and f_i = 0 for everyone: nothing is ambiguous there.
      const uint8_t vp_zeros = ref::exactLightVectorZeros(scene.state.eyeFromLight,
                                                          scene.state.lights[size_t(L.index)].position,
                                                          scene.eyeFromObject, p);
      const bool exact_zero = !zero_normal && !on_vertex && e.n_dot_vp == 0 &&
                              (normal_zeros | vp_zeros) == 7;
      // Diffuse factor and the specular switch f_i.
      const double d_vp = exact_zero ? 0 : cn * cosError(e.n_dot_vp / cn, rho_n + rho_vp, tau_n + tau_vp, u);
      r.x_diff = std::max(e.n_dot_vp, 0.0);
      r.dx_diff = powDelta(e.n_dot_vp, 1, d_vp);
      const bool near_step = !exact_zero && std::abs(e.n_dot_vp) <= d_vp;
      // f_i = 0 whatever the rounding: the light is decisively behind the surface, or
      // exactly in its plane.
      const bool facing_off = !on_vertex && (exact_zero || e.n_dot_vp < -d_vp);
      // Specular factor.
      double d_h;
      bool half_short = false;
      if (plan.phong) {
        // R = 2(n·VP)n − VP: its error is about 2δ(n·VP) plus n's, VP's and VP_e's.
        d_h = cn * cn * (2 * d_vp / cn + 2 * (rho_n + tau_n) + rho_vp + tau_vp + rho_e + tau_e + (3 + kDot) * u);
      } else {
        const dvec3 to_eye = plan.local_viewer ? glm::normalize(-lit.position_eye) : dvec3(0, 0, 1);
        const double hlen = glm::length(e.vp + to_eye);
        half_short = !(hlen >= kMinHalfLength);
        const double tau_h = (rho_vp + tau_vp + rho_e + tau_e) / std::max(hlen, kMinHalfLength) +
                             (1 + kNormTangential) * u;
        d_h = cn * cosError(e.n_dot_h / cn, rho_n + kNormRadial * u, tau_n + tau_h, u);
      }
      r.x_spec = e.n_dot_vp > 0 ? std::pow(std::max(e.n_dot_h, 0.0), shin) : 0;
      r.dx_spec = e.n_dot_vp > 0 ? powDelta(e.n_dot_h, shin, d_h) : 0;
      r.pow_spec_rel = powRel(std::max(e.n_dot_h, 0.0), shin, model);
      // (n·ĥ)^s = 0 whatever the rounding: s > 0 and n·ĥ decisively ≤ 0 (Blinn, ĥ defined).
      const bool spec_base_off = !plan.phong && !on_vertex && !half_short && shin > 0 && e.n_dot_h < -d_h;
      // Spot factor and the cone edge.
      bool cone_edge = false, cone_off = false;
      if (!L.cutoff180) {
        const double y = glm::dot(-e.vp, L.spot_dir_eye);
        const double d_s = cosError(y, rho_vp + rho_s, tau_vp + tau_s, u);
        cone_edge = std::abs(y - L.cos_cutoff) <= d_s + kCosCutoff * u;
        // Outside the cone whatever the rounding: every term of the light is 0.
        cone_off = !on_vertex && y < L.cos_cutoff - (d_s + kCosCutoff * u);
        const bool inside = y >= L.cos_cutoff;
        r.y = inside ? std::pow(std::max(y, 0.0), L.spot_exponent) : 0;
        r.dy = inside ? powDelta(y, L.spot_exponent, d_s) : 0;
        r.pow_spot_rel = inside ? powRel(std::max(y, 0.0), L.spot_exponent, model) : 0;
      }
      if (L.positional && !(L.k0 == 1 && L.k1 == 0 && L.k2 == 0)) {
        const double eps_d = (kDistance + kTransform * amp) * u;
        r.att_rel = 2 * eps_d + kAttPoly * u;
      }
      // Each rule marks a term only where the alternatives it allows give different
      // values of that term (see AmbiguityBits).
      // Ambient a·att·spot: no n, no f_i, no ĥ. The cone edge switches it; a light on the
      // vertex leaves it defined when there is no cone and the attenuation does not
      // depend on the (cancelled) distance.
      // The ambient pass still evaluates the light's other factors with zeroed colours:
      // where float P − V may cancel to exactly 0 (d below an ULP of the coordinates,
      // amp ≥ 2^22) or a normalized zero normal is NaN, 0·NaN makes that pass
      // unspecified too.
      uint8_t& a_amb = r.amb[0];
      if (cone_edge) a_amb |= kNearSpotCutoff;
      if (on_vertex && (!L.cutoff180 || L.k1 != 0 || L.k2 != 0 || cancels_to_zero)) a_amb |= kLightOnVertex;
      if (zero_normal && plan.normalize) a_amb |= kZeroNormal;
      // Diffuse a·max(n·VP,0)·att·spot: continuous at n·VP = 0 (the error model covers it);
      // 0 on both sides of the cone edge when the light is decisively behind the surface.
      uint8_t& a_dif = r.amb[1];
      if (cone_edge && !facing_off) a_dif |= kNearSpotCutoff;
      if (on_vertex) a_dif |= kLightOnVertex;
      if (zero_normal && plan.normalize) a_dif |= kZeroNormal;
      // Specular a·f_i·(n·ĥ)^s·att·spot: 0 whatever the rounding when f_i = 0 decisively,
      // outside the cone decisively, or (n·ĥ)^s = 0 decisively; then no rule may hide it.
      uint8_t& a_spe = r.amb[2];
      const bool spec_off = facing_off || cone_off || spec_base_off;
      if (near_step && !cone_off && !spec_base_off) a_spe |= kNearSpecularStep;
      if (half_short && !facing_off && !cone_off) a_spe |= kHalfVectorShort;
      if (cone_edge && !facing_off && !spec_base_off) a_spe |= kNearSpotCutoff;
      if (on_vertex) a_spe |= kLightOnVertex;
      if (zero_normal && plan.normalize && !spec_off) a_spe |= kZeroNormal;
    }
  }
  return out;
}

/// Whether a product of these factors can be flushed to zero on the way although its
/// value is a normal float: the factors below 1 in magnitude, multiplied first, give
/// less than FLT_MIN while the whole product is at least FLT_MIN (and finite).
bool mayFlush(std::initializer_list<double> factors) {
  double whole = 1, small = 1;
  for (double f : factors) {
    whole *= std::abs(f);
    if (std::abs(f) < 1) small *= std::abs(f);
  }
  return whole >= double(FLT_MIN) && whole <= double(FLT_MAX) && small < double(FLT_MIN);
}

/// The material colour (channel `ch` of property `mode`) lighting sample i: the front or
/// the back material (two-sided lighting on a back face), or the vertex colour where
/// colour material tracks the property.
double materialColour(const LightingState& st, const SampleSet& s, size_t i, ColorMaterialMode mode, int ch) {
  const bool front = !(st.model.two_side && s.front_facing[i] == 0);
  if (tracksColor(st, front, mode)) return s.color[size_t(ch)][i];
  const Material& m = front ? st.front : st.back;
  switch (mode) {
    case ColorMaterialMode::Ambient: return m.ambient[ch];
    case ColorMaterialMode::Diffuse: return m.diffuse[ch];
    case ColorMaterialMode::Specular: return m.specular[ch];
    default: return m.emission[ch];
  }
}

/// Where the float range makes a term unspecified (kFloatRange), per sample.
struct RangeHazards {
  /// Every term: some enabled light's colour-independent factor (attenuation, spot,
  /// (n·ĥ)^s, n·VP, or a product of them, as an implementation may multiply them
  /// before the colour) is beyond FLT_MAX or not a number.
  std::vector<uint8_t> all;
  /// [light][kind 0 ambient, 1 diffuse, 2 specular]: the product of the term's factors
  /// below 1 in magnitude (the colours, attenuation, spot, n·VP or (n·ĥ)^s) is below
  /// FLT_MIN while the whole product is not: an implementation that multiplies those
  /// first may flush the partial product to 0 (llvmpipe does), so the term lies anywhere
  /// from 0 to its value. `scene_ambient` likewise for a_cm·a_cs.
  std::array<std::array<std::vector<uint8_t>, 3>, kMaxLights> underflow;
  std::vector<uint8_t> scene_ambient;
};

/// Lights whose colours are all zero count too (the plan leaves them out, GL does not),
/// so the factors come from a plan of the state with every colour of the lights and
/// materials set to 1.
RangeHazards floatRangeHazards(const Scene& scene, const SampleSet& s) {
  const size_t n = s.size();
  RangeHazards out;
  out.all.assign(n, 0);
  out.scene_ambient.assign(n, 0);
  for (size_t i = 0; i < n; ++i)
    for (int ch = 0; ch < 3; ++ch)
      if (mayFlush({materialColour(scene.state, s, i, ColorMaterialMode::Ambient, ch), scene.state.model.ambient[ch]}))
        out.scene_ambient[i] = kFloatUnderflow;
  LightingState all = scene.state;
  bool any = false;
  const dvec4 one(1, 1, 1, 1);
  for (Light& L : all.lights)
    if (L.enabled) {
      L.ambient = L.diffuse = L.specular = one;
      any = true;
    }
  if (!any) return out;
  for (Material* m : {&all.front, &all.back}) m->ambient = m->diffuse = m->specular = one;
  const ref::Plan<double> plan = ref::makePlan<double>(all, scene.eyeFromObject);
  for (const ref::LightPlan<double>& L : plan.lights)
    for (auto& k : out.underflow[size_t(L.index)]) k.assign(n, 0);
  const auto beyond = [](double v) { return !(std::abs(v) <= double(FLT_MAX)); };
  for (size_t i = 0; i < n; ++i) {
    const dvec3 p(s.pos_obj[0][i], s.pos_obj[1][i], s.pos_obj[2][i]);
    const dvec3 nn(s.nrm_obj[0][i], s.nrm_obj[1][i], s.nrm_obj[2][i]);
    const dvec4 c(s.color[0][i], s.color[1][i], s.color[2][i], s.color[3][i]);
    const ref::Lit<double> lit = ref::evaluate(plan, p, nn, c, s.front_facing[i] != 0);
    for (const ref::LightPlan<double>& L : plan.lights) {
      const ref::LightEval<double>& e = lit.light[L.index];
      const double att = e.attenuation, spot = e.spot;
      const double diffuse = std::max(e.n_dot_vp, 0.0);
      const double att_spot = att * spot;
      if (beyond(att) || beyond(spot) || beyond(e.spec_factor) || beyond(diffuse) || beyond(att_spot) ||
          beyond(att_spot * e.spec_factor) || beyond(att_spot * diffuse))
        out.all[i] = kFloatRange;
      const double x[3] = {1, diffuse, e.spec_factor};
      const Light& SL = scene.state.lights[size_t(L.index)];
      const dvec4* light_colour[3] = {&SL.ambient, &SL.diffuse, &SL.specular};
      const ColorMaterialMode mode[3] = {ColorMaterialMode::Ambient, ColorMaterialMode::Diffuse,
                                         ColorMaterialMode::Specular};
      for (int k = 0; k < 3; ++k)
        for (int ch = 0; ch < 3; ++ch) {
          const double m = materialColour(scene.state, s, i, mode[k], ch);
          if (mayFlush({m, (*light_colour[k])[ch], att, spot, x[k]}))
            out.underflow[size_t(L.index)][size_t(k)][i] = kFloatUnderflow;
        }
    }
  }
  return out;
}

int lightSlot(const ref::Plan<double>& plan, int light_index) {
  for (size_t l = 0; l < plan.lights.size(); ++l)
    if (plan.lights[l].index == light_index) return static_cast<int>(l);
  return -1;
}

/// Three significant digits, for the derivation text.
std::string sig3(double v) { return fmt::formatted(v, "%.3g"); }

void finishInfo(ToleranceInfo& t, const std::array<double, 4>& bound) {
  for (int c = 0; c < t.channel_count; ++c) {
    t.floor[c] = std::max(kFloorUlps * ulpOf(t.peak[c]), static_cast<double>(FLT_MIN));
    t.abs[c] = bound[c] + t.floor[c];
  }
}

}  // namespace

std::string ambiguityReason(uint8_t bits) {
  static const std::pair<uint8_t, const char*> kReasons[] = {
      {kNearSpecularStep, "n\u00b7VP within its float error of 0 (the specular switch f_i may go either way)"},
      {kNearSpotCutoff, "\u2212VP\u00b7\u015d within its float error of cos(cutoff) (the spot cone's edge)"},
      {kHalfVectorShort, "ill-conditioned: |h| = |VP + VP_e| \u2248 0, the half vector's direction is undefined in float"},
      {kFloatRange, "a light factor beyond the float range (above FLT_MAX): the result is unspecified (GL 2.1 \u00a72.1.1)"},
      {kLightOnVertex, "ill-conditioned: |VP| \u2248 0, the light sits on the vertex and VP's direction is undefined in float"},
      {kZeroNormal, "ill-conditioned: |n| \u2248 0, the normal's direction is undefined"},
      {kNearRoundingBoundary, "within its tolerance of a fixed-point rounding boundary (k + 0.5)/(2^b \u2212 1): either stored value is correct"},
      {kFloatUnderflow, "a partial product of the term's factors below FLT_MIN: the term may be flushed, judged between 0 and its value"},
  };
  std::string out;
  for (const auto& [bit, text] : kReasons)
    if (bits & bit) out += (out.empty() ? "" : "; ") + std::string(text);
  return out;
}

double ToleranceInfo::maxAbs() const { return std::max({abs[0], abs[1], abs[2]}); }

CaseTolerance deriveTolerances(const Scene& scene, const SampleSet& s,
                               const ref::SampleEvaluation<double>& ev, const ToleranceModel& model) {
  const double u = model.op_u;
  const size_t n = s.size();
  for (const auto& v : ev.values)
    if (v.size() != 4 * n) throw std::invalid_argument("deriveTolerances: evaluation does not match the samples");
  if (ev.terms.empty() || !(ev.terms.back().kind == TermKind::Sum))
    throw std::invalid_argument("deriveTolerances: evaluation has no Sum term");
  const ref::Plan<double> plan = ref::makePlan<double>(scene.state, scene.eyeFromObject);
  const auto le = lightErrors(scene, s, plan, model);
  const double shin = std::max(plan.front.shininess, plan.two_side ? plan.back.shininess : 0.0);

  CaseTolerance ct;
  ct.terms.resize(ev.terms.size());
  ct.ambiguous.assign(ev.terms.size(), std::vector<uint8_t>(n, 0));
  const size_t sum_t = ev.terms.size() - 1;
  const RangeHazards range = floatRangeHazards(scene, s);
  std::array<double, 4> sum_bound{}, sum_peaks{};
  for (size_t t = 0; t < sum_t; ++t) {
    const TermId id = ev.terms[t];
    ToleranceInfo& info = ct.terms[t];
    const int slot = id.light >= 0 ? lightSlot(plan, id.light) : -1;
    const std::vector<LightSampleError>* L = slot >= 0 ? &le[slot] : nullptr;
    std::vector<uint8_t>& amb = ct.ambiguous[t];
    if (L) {
      const size_t k = id.kind == TermKind::Ambient ? 0 : id.kind == TermKind::Diffuse ? 1 : 2;
      for (size_t i = 0; i < n; ++i) amb[i] = (*L)[i].amb[k];
      const ref::LightPlan<double>& lp = plan.lights[slot];
      if (!lp.cutoff180) info.spot_exponent = lp.spot_exponent;
    }
    for (size_t i = 0; i < n; ++i) amb[i] |= range.all[i];
    if (id.kind == TermKind::SceneAmbient)
      for (size_t i = 0; i < n; ++i) amb[i] |= range.scene_ambient[i];
    if (id.light >= 0 && id.kind != TermKind::Emission && id.kind != TermKind::SceneAmbient) {
      const int k = id.kind == TermKind::Ambient ? 0 : id.kind == TermKind::Diffuse ? 1 : 2;
      const std::vector<uint8_t>& under = range.underflow[size_t(id.light)][size_t(k)];
      for (size_t i = 0; i < under.size() && i < n; ++i) amb[i] |= under[i];
    }
    if (id.kind == TermKind::Specular) info.shininess = shin;
    info.has_pow = info.shininess != 0 || info.spot_exponent != 0;
    // factor F = X·Y and its Δ at sample i (emission, scene ambient: F = 1, Δ = 0).
    auto factor = [&](size_t i, double* dF) {
      *dF = 0;
      if (!L) return 1.0;
      const LightSampleError& r = (*L)[i];
      double x = 1, dx = 0;
      if (id.kind == TermKind::Diffuse) { x = r.x_diff; dx = r.dx_diff; }
      if (id.kind == TermKind::Specular) { x = r.x_spec; dx = r.dx_spec; }
      *dF = dx * r.y + x * r.dy + dx * r.dy;
      return x * r.y;
    };
    auto relative = [&](size_t i) {
      double rel = baseUnits(id.kind) * u;
      if (L) {
        const LightSampleError& r = (*L)[i];
        rel += r.att_rel + r.pow_spot_rel + (id.kind == TermKind::Specular ? r.pow_spec_rel : 0);
      }
      return rel;
    };
    const std::vector<double>& v = ev.values[t];
    // Pass 1: peaks, and the largest colour scale C = |v|/F (used where F = 0 but the
    // perturbed factor is not, e.g. diffuse just behind the terminator).
    std::array<double, 4> cmax{};
    for (size_t i = 0; i < n; ++i) {
      if (amb[i]) continue;
      double dF;
      const double F = factor(i, &dF);
      for (int c = 0; c < 3; ++c) {
        const double a = std::abs(v[4 * i + c]);
        if (!std::isfinite(a)) continue;
        info.peak[c] = std::max(info.peak[c], a);
        if (F > 1e-290) cmax[c] = std::max(cmax[c], a / F);
      }
    }
    // Pass 2: each sample's bound; the tolerance is the largest.
    std::array<double, 4> bound{};
    double worst = -1;
    for (size_t i = 0; i < n; ++i) {
      if (amb[i]) continue;
      double dF;
      const double F = factor(i, &dF);
      const double rel = relative(i);
      for (int c = 0; c < 3; ++c) {
        const double a = std::abs(v[4 * i + c]);
        if (!std::isfinite(a)) continue;
        const double C = F > 1e-290 ? a / F : cmax[c];
        const double b = a * rel + C * dF;
        if (b > bound[c]) bound[c] = b;
        if (b > worst) { worst = b; info.bound_sample = i; }
      }
    }
    finishInfo(info, bound);
    for (int c = 0; c < 3; ++c) {
      sum_bound[c] += info.abs[c];
      sum_peaks[c] += info.peak[c];
    }
    const int mc = static_cast<int>(std::max_element(info.abs.begin(), info.abs.begin() + 3) - info.abs.begin());
    info.derivation = id.label() + ": max_i[|ref|·(" + sig3(baseUnits(id.kind)) + "u" +
                      (info.has_pow ? " + pow" : "") + (L ? " + att" : "") + ")" +
                      (L && id.kind != TermKind::Ambient ? " + C·Δ(" +
                           std::string(id.kind == TermKind::Specular ? "(n·h)^" + sig3(info.shininess) : "n·VP") +
                           (info.spot_exponent != 0 ? "·spot^" + sig3(info.spot_exponent) : "") + ")" : "") +
                      "] + " + sig3(kFloorUlps) + " ulp(peak) = " + sig3(info.abs[mc]) + " (" +
                      sig3(info.peak[mc] > 0 ? info.abs[mc] / info.peak[mc] : 0) + " of peak " +
                      sig3(info.peak[mc]) + ")";
    if (!model.derivation_prefix.empty()) info.derivation = model.derivation_prefix + info.derivation;
  }
  // Sum: the terms' bounds add; one rounding per addition; clamping does not amplify.
  ToleranceInfo& sum = ct.terms[sum_t];
  sum.channel_count = 4;
  sum.shininess = shin;
  for (size_t t = 0; t < sum_t; ++t) {
    sum.has_pow = sum.has_pow || ct.terms[t].has_pow;
    sum.spot_exponent = std::max(sum.spot_exponent, ct.terms[t].spot_exponent);
  }
  std::vector<uint8_t>& samb = ct.ambiguous[sum_t];
  for (size_t t = 0; t < sum_t; ++t)
    for (size_t i = 0; i < n; ++i) samb[i] |= ct.ambiguous[t][i];
  // The Sum also switches specular on at n·VP = 0 for every light with specular.
  for (size_t l = 0; l < plan.lights.size(); ++l)
    if (plan.lights[l].has_specular)
      for (size_t i = 0; i < n; ++i) samb[i] |= le[l][i].amb[2];
  const std::vector<double>& sv = ev.values[sum_t];
  for (size_t i = 0; i < n; ++i) {
    if (samb[i]) continue;
    for (int c = 0; c < 4; ++c)
      if (std::isfinite(sv[4 * i + c])) sum.peak[c] = std::max(sum.peak[c], std::abs(sv[4 * i + c]));
  }
  const double n_add = static_cast<double>(sum_t);
  for (int c = 0; c < 3; ++c) sum_bound[c] += kSumAdd * n_add * u * sum_peaks[c];
  sum_bound[3] = 0;  // alpha: copied from d_cm (clamped), no arithmetic
  finishInfo(sum, sum_bound);
  const int mc = static_cast<int>(std::max_element(sum.abs.begin(), sum.abs.begin() + 3) - sum.abs.begin());
  sum.derivation = "sum: Σ term tolerances + " + sig3(kSumAdd * n_add) + "u·Σ peaks" +
                   (scene.state.clamp_color ? " (clamp: 1-Lipschitz)" : "") + " + " + sig3(kFloorUlps) +
                   " ulp(peak) = " + sig3(sum.abs[mc]) + "; alpha: floor " + sig3(sum.abs[3]);
  if (!model.derivation_prefix.empty()) sum.derivation = model.derivation_prefix + sum.derivation;
  for (ToleranceInfo& t : ct.terms) {
    t.profile = model.name;
    t.float_bound = t.abs;
  }
  return ct;
}

std::string toleranceModelSummary() {
  return "tolerance per term and channel = max over samples of |ref|*(products K*u + pow + attenuation)"
         " + C*Delta(factor), where Delta propagates the dot products' float error"
         " delta = rho*|cos| + tau*sin + 3u through x^s exactly (condition number s);"
         " pow adds 2^-18 (llvmpipe) + ln2*s*2^-21 (log2); plus 4 ULP of the peak."
         " Sum = sum of the term tolerances (clamping does not amplify). u = 2^-24."
         " Samples within delta of n.VP = 0 or of the spot cutoff, and where a light factor exceeds FLT_MAX (unspecified, GL 2.1 2.1.1), are ambiguous (excluded).";
}

}  // namespace glp
