// The stability analysis: reference self-agreement, empirical conditioning, bounds
// (model: stability.hpp). Judging an evaluator against it: stability_judge.cpp.
#include <algorithm>
#include <cfloat>
#include <chrono>
#include <cmath>
#include <random>

#include "reference/lighting.hpp"
#include "tools/stability/stability.hpp"
#include "tools/stability/stability_analysis_detail.hpp"
#include "tools/stability/stability_f24.hpp"
#include "judge/tolerance.hpp"

namespace glp::stability {

using namespace constants;
using namespace detail;

std::string verdictName(Verdict v) {
  switch (v) {
    case Verdict::Ok: return "ok";
    case Verdict::IllConditioned: return "ill-conditioned";
    case Verdict::Unstable: return "unstable";
    case Verdict::NonFinite: return "non-finite";
    case Verdict::Deviation: return "deviation";
    case Verdict::Undefined: return "undefined";
    case Verdict::Skip: return "skip";
    case Verdict::NotApplicable: return "n/a";
    case Verdict::Error: return "error";
  }
  return "?";
}

namespace {

constexpr double u = kUnit;
constexpr double kLn2 = 0.69314718055994530942;

/// Relative error an implementation's pow(x, a) = exp2(a·log2 x) may have
/// (tolerance.hpp's constants: llvmpipe's polynomials, GLSL's log2 and exp2).
double powRel(double x, double a) {
  using namespace tolerance_constants;
  if (a == 0 || !(x > 0) || !std::isfinite(x)) return 0;
  const double l = std::abs(std::log2(x));
  const double log2_abs = (x >= 0.5 && x <= 2) ? kLog2Abs : kLog2Ulp * u * l;
  return kPowPolyRel + kLn2 * a * log2_abs + kExp2Ulp * u * (1 + a * l);
}

// ---- perturbation ---------------------------------------------------------------------

struct Perturber {
  std::mt19937_64 rng;
  int ulps = 1;
  double operator()(double x, double hi = HUGE_VAL) {
    if (x == 0 || !std::isfinite(x)) return x;
    float f = float(x);
    bool up = (rng() & 1) != 0;
    if (f >= hi) up = false;  // stay in the legal range (cutoff 90, exponents 128)
    for (int k = 0; k < ulps; ++k) {
      const float g = std::nextafter(f, up ? INFINITY : -INFINITY);
      if (double(g) > hi) break;
      f = g;
    }
    return f;
  }
  dvec4 operator()(const dvec4& v) { return {(*this)(v.x), (*this)(v.y), (*this)(v.z), (*this)(v.w)}; }
  dvec3 operator()(const dvec3& v) { return {(*this)(v.x), (*this)(v.y), (*this)(v.z)}; }
  dmat4 operator()(const dmat4& m) {
    dmat4 r;
    for (int c = 0; c < 4; ++c)
      for (int k = 0; k < 4; ++k) r[c][k] = (*this)(m[c][k]);
    return r;
  }
  float f(float x) { return float((*this)(double(x))); }
};

struct Inputs {
  LightingState state;
  dmat4 eyeFromObject;
  SampleSet samples;
};

/// Every non-zero float input moved by ±`ulps` ULPs (random signs). Zeros, w = 0,
/// the cutoff 180 and the tiny triangles' corners stay as they are; a cutoff of 90 and
/// exponents of 128 only move down (GL's ranges).
Inputs perturbed(const Case& c, Perturber& p) {
  Inputs in{c.scene.state, p(c.scene.eyeFromObject), c.samples};
  LightingState& s = in.state;
  for (Light& L : s.lights) {
    if (!L.enabled) continue;
    L.ambient = p(L.ambient);
    L.diffuse = p(L.diffuse);
    L.specular = p(L.specular);
    L.position = p(L.position);
    L.spot_direction = p(L.spot_direction);
    L.spot_exponent = p(L.spot_exponent, 128);
    if (L.spot_cutoff != 180) L.spot_cutoff = p(L.spot_cutoff, 90);
    L.constant_attenuation = p(L.constant_attenuation);
    L.linear_attenuation = p(L.linear_attenuation);
    L.quadratic_attenuation = p(L.quadratic_attenuation);
  }
  for (Material* m : {&s.front, &s.back}) {
    m->ambient = p(m->ambient);
    m->diffuse = p(m->diffuse);
    m->specular = p(m->specular);
    m->emission = p(m->emission);
    m->shininess = p(m->shininess, 128);
  }
  s.model.ambient = p(s.model.ambient);
  s.eyeFromLight = p(s.eyeFromLight);
  SampleSet& ss = in.samples;
  for (size_t i = 0; i < ss.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      ss.pos_obj[k][i] = p.f(ss.pos_obj[k][i]);
      ss.nrm_obj[k][i] = p.f(ss.nrm_obj[k][i]);
    }
    for (int k = 0; k < 4; ++k) ss.color[k][i] = p.f(ss.color[k][i]);
  }
  return in;
}

/// The state and samples with every colour input clamped to [0, 1] (the rule check
/// "colours are clamped only after lighting").
Inputs clampedColors(const Case& c) {
  Inputs in{c.scene.state, c.scene.eyeFromObject, c.samples};
  auto cl = [](dvec4 v) { return glm::clamp(v, dvec4(0.0), dvec4(1.0)); };
  for (Light& L : in.state.lights) {
    L.ambient = cl(L.ambient);
    L.diffuse = cl(L.diffuse);
    L.specular = cl(L.specular);
  }
  for (Material* m : {&in.state.front, &in.state.back}) {
    m->ambient = cl(m->ambient);
    m->diffuse = cl(m->diffuse);
    m->specular = cl(m->specular);
    m->emission = cl(m->emission);
  }
  in.state.model.ambient = cl(in.state.model.ambient);
  for (auto& ch : in.samples.color)
    for (float& v : ch) v = std::clamp(v, 0.0f, 1.0f);
  return in;
}

uint64_t hashName(const std::string& s) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char ch : s) h = (h ^ ch) * 1099511628211ull;
  return h;
}

}  // namespace

// ---- the per-case analysis -------------------------------------------------------------------

std::shared_ptr<CaseAnalysis> analyze(const Case& c, int trials) {
  const auto t0 = std::chrono::steady_clock::now();
  auto a = std::make_shared<CaseAnalysis>();
  const LightingState& st = c.scene.state;
  const SampleSet& S = c.samples;
  a->passes = makePasses(st);
  a->d = ref::evaluateSamples<double>(st, c.scene.eyeFromObject, S, 1);
  a->ld = ref::evaluateSamples<long double>(st, c.scene.eyeFromObject, S, 1);
  const size_t T = a->d.terms.size(), n = S.size();
  a->n = n;
  for (size_t t = 0; t < T; ++t) {
    const TermId& id = a->d.terms[t];
    if (id.kind == c.focus && (c.focus == TermKind::Sum || id.light == c.focus_light)) a->focus = int(t);
  }
  if (a->focus < 0) a->focus = int(T) - 1;  // the Sum

  // Undefined: the case says so, a light's inputs are unspecified, or the double
  // reference itself is not finite (a division by zero, a non-finite input).
  a->undefined.assign(T, std::vector<uint8_t>(n, 0));
  for (size_t t = 0; t < T; ++t) {  // the Sum (last) also takes every term's undefinedness below
    const TermId& id = a->d.terms[t];
    const bool light_undef =
        std::find(c.undefined_lights.begin(), c.undefined_lights.end(), id.light) != c.undefined_lights.end() ||
        (id.kind == TermKind::Sum && !c.undefined_lights.empty());
    for (size_t i = 0; i < n; ++i) {
      bool u_ = light_undef || (i < c.notes.size() && c.notes[i].undefined);
      for (int k = 0; k < channelsOf(id); ++k) u_ = u_ || !std::isfinite(a->d.values[t][4 * i + k]);
      a->undefined[t][i] = u_ ? 1 : 0;
    }
  }
  // A term built on an unspecified intermediate is unspecified even where the reference's
  // comparisons swallowed the NaN (NaN > 0 is false, so f_i = 0 and the term is 0):
  // n·VP (VP or n undefined) for the diffuse and specular terms, n·ĥ (h = 0) for the
  // specular term where f_i = 1 could hold, −VP·ŝ (ŝ or VP undefined) for every term of
  // a spot light.
  {
    std::vector<int> plan_index(kMaxLights, -1);
    for (size_t l = 0; l < a->d.lights.size(); ++l) plan_index[size_t(a->d.lights[l])] = int(l);
    for (size_t t = 0; t + 1 < T; ++t) {
      const TermId& id = a->d.terms[t];
      if (id.light < 0 || plan_index[size_t(id.light)] < 0) continue;
      const size_t l = size_t(plan_index[size_t(id.light)]);
      const bool spot = st.lights[size_t(id.light)].spot_cutoff != 180;
      for (size_t i = 0; i < n; ++i) {
        const double ndv = a->d.n_dot_vp[l][i];
        bool u_ = spot && !std::isfinite(a->d.spot_cos[l][i]);
        if (id.kind == TermKind::Diffuse || id.kind == TermKind::Specular) u_ = u_ || !std::isfinite(ndv);
        if (id.kind == TermKind::Specular) u_ = u_ || (!(ndv <= 0) && !std::isfinite(a->d.n_dot_h[l][i]));
        if (u_) a->undefined[t][i] = 1;
      }
    }
  }
  for (size_t t = 0; t + 1 < T; ++t)
    for (size_t i = 0; i < n; ++i) a->undefined[T - 1][i] |= a->undefined[t][i];
  // Peaks over defined values.
  a->peak.assign(T, {0, 0, 0, 0});
  for (size_t t = 0; t < T; ++t)
    for (size_t i = 0; i < n; ++i)
      if (!a->undefined[t][i])
        for (int k = 0; k < 4; ++k) a->peak[t][k] = std::max(a->peak[t][k], std::abs(a->d.values[t][4 * i + k]));

  // Steps on which double and long double disagree (per sample, any light).
  a->flip.assign(n, 0);
  for (size_t l = 0; l < a->d.lights.size(); ++l) {
    const Light& L = st.lights[size_t(a->d.lights[l])];
    const double ccd = ref::cosDegrees<double>(L.spot_cutoff);
    const long double ccl = ref::cosDegrees<long double>(L.spot_cutoff);
    for (size_t i = 0; i < n; ++i) {
      const bool fd = a->d.n_dot_vp[l][i] > 0, fl = a->ld.n_dot_vp[l][i] > 0;
      bool flip = fd != fl;
      if (L.spot_cutoff != 180) flip = flip || ((a->d.spot_cos[l][i] >= ccd) != (a->ld.spot_cos[l][i] >= ccl));
      if (flip) a->flip[i] = 1;
    }
  }

  // The reference's self-agreement over defined, unflipped values.
  ReferenceCheck& rc = a->refcheck;
  for (size_t t = 0; t < T; ++t) {
    const TermId& id = a->d.terms[t];
    for (size_t i = 0; i < n; ++i) {
      if (a->undefined[t][i]) {
        rc.undefined += size_t(channelsOf(id));
        continue;
      }
      if (a->flip[i]) continue;
      for (int k = 0; k < channelsOf(id); ++k) {
        const long double x = a->ld.values[t][4 * i + k];
        const double y = a->d.values[t][4 * i + k];
        if (!std::isfinite(double(x))) continue;
        const long double den =
            std::max({std::abs(x), (long double)(a->peak[t][size_t(k)] * 0x1p-30), (long double)FLT_MIN});
        const double rel = double(std::abs((long double)y - x) / den);
        if (i < c.notes.size() && c.notes[i].reference_limited) {
          ++rc.limited;
          rc.max_rel_diff_limited = std::max(rc.max_rel_diff_limited, rel);
          continue;
        }
        ++rc.compared;
        if (rel > rc.max_rel_diff) {
          rc.max_rel_diff = rel;
          rc.worst = id.label() + " sample " + std::to_string(i) + " channel " + std::to_string(k);
        }
      }
    }
  }
  for (uint8_t f : a->flip) rc.step_flips += f;

  // Perturbation trials.
  std::vector<std::vector<double>> d1(T, std::vector<double>(4 * n, 0.0)), dk = d1, df = d1;
  auto accumulate = [&](std::vector<std::vector<double>>& acc, const auto& ev) {
    for (size_t t = 0; t < T; ++t)
      for (size_t j = 0; j < 4 * n; ++j) {
        const double r = a->d.values[t][j];
        if (!std::isfinite(r)) continue;
        const double v = double(ev.values[t][j]);
        const double full = 2 * std::max(std::abs(r), a->peak[t][j % 4]);
        const double dv = std::isfinite(v) ? std::abs(v - r) : full;
        acc[t][j] = std::max(acc[t][j], dv);
      }
  };
  Perturber p{std::mt19937_64(hashName(c.name)), 1};
  accumulate(df, detail::evaluateF24(st, c.scene.eyeFromObject, S));
  for (int k = 0; k < trials; ++k) {
    p.ulps = 1;
    Inputs in1 = perturbed(c, p);
    accumulate(d1, ref::evaluateSamples<double>(in1.state, in1.eyeFromObject, in1.samples, 1));
    accumulate(df, detail::evaluateF24(in1.state, in1.eyeFromObject, in1.samples, hashName(c.name) + uint64_t(k) + 1));
    p.ulps = int(kBackwardUlps);
    Inputs ink = perturbed(c, p);
    accumulate(dk, ref::evaluateSamples<double>(ink.state, ink.eyeFromObject, ink.samples, 1));
  }

  // The pow allowance of every term at every sample.
  std::vector<std::vector<double>> powa(T, std::vector<double>(4 * n, 0.0));
  {
    std::vector<int> plan_index(kMaxLights, -1);
    for (size_t l = 0; l < a->d.lights.size(); ++l) plan_index[size_t(a->d.lights[l])] = int(l);
    const size_t sum_t = T - 1;
    for (size_t t = 0; t + 1 < T; ++t) {
      const TermId& id = a->d.terms[t];
      if (id.light < 0) continue;
      const int l = plan_index[size_t(id.light)];
      if (l < 0) continue;
      const Light& L = st.lights[size_t(id.light)];
      for (size_t i = 0; i < n; ++i) {
        double rel = 0;
        if (L.spot_cutoff != 180) rel += powRel(std::max(a->d.spot_cos[size_t(l)][i], 0.0), L.spot_exponent);
        if (id.kind == TermKind::Specular) {
          const bool back = st.model.two_side && !S.front_facing[i];
          rel += powRel(std::max(a->d.n_dot_h[size_t(l)][i], 0.0), back ? st.back.shininess : st.front.shininess);
        }
        for (int k = 0; k < 3; ++k) {
          const double r = a->d.values[t][4 * i + k];
          if (!std::isfinite(r)) continue;
          powa[t][4 * i + k] = rel * std::abs(r);
          powa[sum_t][4 * i + k] += rel * std::abs(r);
        }
      }
    }
    // The Sum clamps (1-Lipschitz, into [0,1]): an allowance cannot exceed 1, and none is
    // needed where the unclamped sum lies beyond [0,1] by more than the allowance.
    if (st.clamp_color)
      for (size_t i = 0; i < n; ++i)
        for (int k = 0; k < 3; ++k) {
          double unclamped = 0;
          for (size_t t = 0; t + 1 < T; ++t) unclamped += a->d.values[t][4 * i + size_t(k)];
          double& al = powa[sum_t][4 * i + size_t(k)];
          if (unclamped - al > 1 || unclamped + al < 0) al = 0;
          al = std::min(al, 1.0);
        }
  }

  // Steps (the tolerance model's ambiguity) and the rules that apply.
  a->step.assign(T, std::vector<uint8_t>(n, 0));
  try {
    const CaseTolerance tol = deriveTolerances(c.scene, S, a->d);
    for (size_t t = 0; t < T && t < tol.ambiguous.size(); ++t)
      for (size_t i = 0; i < n; ++i)
        a->step[t][i] = (tol.ambiguous[t][i] & (kNearSpecularStep | kNearSpotCutoff)) ? 1 : 0;
  } catch (const std::exception&) {
    // No tolerance model for this case (e.g. non-finite inputs): no step allowance.
  }
  a->rule.assign(T, std::vector<uint8_t>(n, 0));
  {
    std::vector<int> plan_index(kMaxLights, -1);
    for (size_t l = 0; l < a->d.lights.size(); ++l) plan_index[size_t(a->d.lights[l])] = int(l);
    for (size_t t = 0; t + 1 < T; ++t) {
      const TermId& id = a->d.terms[t];
      if (id.light < 0 || plan_index[size_t(id.light)] < 0) continue;
      const size_t l = size_t(plan_index[size_t(id.light)]);
      const Light& L = st.lights[size_t(id.light)];
      const double cc = ref::cosDegrees<double>(L.spot_cutoff);
      for (size_t i = 0; i < n; ++i) {
        if (a->step[t][i] || a->flip[i]) continue;
        const bool back = st.model.two_side && !S.front_facing[i];
        const double shin = back ? st.back.shininess : st.front.shininess;
        uint8_t bits = 0;
        if (id.kind == TermKind::Specular && shin == 0 && a->d.n_dot_vp[l][i] > 1e-6) bits |= kRuleShininess0;
        if (L.spot_cutoff != 180 && L.spot_exponent == 0 && a->d.spot_cos[l][i] > cc + 1e-6) bits |= kRuleSpotExponent0;
        a->rule[t][i] |= bits;
        a->rule[T - 1][i] |= bits;
      }
    }
  }
  if (c.color_rule) {
    const Inputs cl = clampedColors(c);
    const auto ev = ref::evaluateSamples<double>(cl.state, cl.eyeFromObject, cl.samples, 1);
    a->alt = ev.values;
  }

  // Bounds and condition numbers.
  a->bound.assign(T, std::vector<double>(4 * n, 0.0));
  a->bound_wc = a->kappa = a->bound;
  for (size_t t = 0; t < T; ++t) {
    for (size_t j = 0; j < 4 * n; ++j) {
      const int k = int(j % 4);
      const double r = a->d.values[t][j];
      if (!std::isfinite(r)) continue;
      const double ar = std::abs(r);
      const double floor_ = kFloorUlps * double(FLT_MIN);
      const double pw = powa[t][j];
      a->bound_wc[t][j] = kWellConditioned * u * ar + pw + floor_;
      a->bound[t][j] = std::max({kBackwardUlps * d1[t][j], dk[t][j], kFloatTrialFactor * df[t][j], kMinRelative * u * ar}) +
                       pw + floor_;
      const double scale = std::max({ar, a->peak[t][size_t(k)] * 0x1p-20, double(FLT_MIN)});
      a->kappa[t][j] = d1[t][j] / (2 * u * scale);
    }
  }
  // How far the double reference is from long double, against the bound.
  for (size_t t = 0; t < T; ++t)
    for (size_t i = 0; i < n; ++i) {
      if (a->undefined[t][i] || a->flip[i]) continue;
      for (int k = 0; k < channelsOf(a->d.terms[t]); ++k) {
        const size_t j = 4 * i + size_t(k);
        const double diff = double(std::abs((long double)a->d.values[t][j] - a->ld.values[t][j]));
        const double b = std::max(a->bound[t][j], a->bound_wc[t][j]);
        if (std::isfinite(diff) && b > 0) rc.max_diff_over_bound = std::max(rc.max_diff_over_bound, diff / b);
      }
    }
  a->analysis_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return a;
}

ReferenceCheck referenceCheck(const CaseAnalysis& a) { return a.refcheck; }

}  // namespace glp::stability
