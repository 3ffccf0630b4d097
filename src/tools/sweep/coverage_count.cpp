// Counting observable decision coverage (coverage.hpp): per sample, the side each
// decision takes, whether a term it feeds is judged there, and whether another side's
// value, computed by the reference itself, would leave that term's tolerance.
#include <algorithm>
#include <cmath>
#include <optional>

#include "tools/sweep/coverage.hpp"
#include "tools/sweep/coverage_index.hpp"
#include "reference/evaluate_samples.hpp"
#include "reference/lighting.hpp"
#include "reference/terms.hpp"
#include "judge/tolerance.hpp"

namespace glp::coverage {
namespace {

using namespace index;
using Plan = ref::Plan<double>;
using Lit = ref::Lit<double>;

int clampSide(double v) { return v > 1 ? 0 : v < 0 ? 1 : 2; }

/// Where a term of `light` sits in `terms`, or -1.
int termIndex(const std::vector<TermId>& terms, TermKind kind, int light) {
  for (size_t t = 0; t < terms.size(); ++t)
    if (terms[t].kind == kind && terms[t].light == light) return int(t);
  return -1;
}

bool inPlan(const Plan& p, int light) {
  for (const auto& L : p.lights)
    if (L.index == light) return true;
  return false;
}

/// A term's value in `lit` (lit by `plan`): RGB for a term, RGBA for the Sum.
dvec4 termValue(const Plan& plan, const Lit& lit, const TermId& id) {
  switch (id.kind) {
    case TermKind::Emission: return dvec4(lit.emission, 0);
    case TermKind::SceneAmbient: return dvec4(lit.scene_ambient, 0);
    case TermKind::Sum: return lit.color;
    default: break;
  }
  if (!inPlan(plan, id.light)) return dvec4(0);
  const ref::LightEval<double>& e = lit.light[size_t(id.light)];
  return dvec4(id.kind == TermKind::Ambient ? e.ambient : id.kind == TermKind::Diffuse ? e.diffuse : e.specular, 0);
}

/// The state lit instead, for the decisions a state expresses: its plan.
struct AltPlans {
  std::vector<Plan> plans;
  size_t add(const LightingState& st, const dmat4& m) {
    plans.push_back(ref::makePlan<double>(st, m));
    return plans.size() - 1;
  }
};

}  // namespace

Counts countDecisions(const Scene& scene, const SampleSet& s) {
  Counts out;
  const LightingState& st = scene.state;
  const dmat4& M = scene.eyeFromObject;
  const Plan plan = ref::makePlan<double>(st, M);
  const size_t n = s.size();

  // The bands of the tolerance model (the cone edge, n·VP = 0) depend on the geometry
  // only, but it derives them for the terms a state has: with every light and material
  // colour set to 1, every enabled light has all three terms.
  Scene ones;
  ones.eyeFromObject = scene.eyeFromObject;
  ones.clipFromEye = scene.clipFromEye;
  ones.width = scene.width;
  ones.height = scene.height;
  ones.state = st;
  const dvec4 one(1, 1, 1, 1);
  for (Light& L : ones.state.lights) L.ambient = L.diffuse = L.specular = one;
  for (Material* m : {&ones.state.front, &ones.state.back}) m->ambient = m->diffuse = m->specular = one;
  const ref::SampleEvaluation<double> ev = ref::evaluateSamples<double>(ones.state, ones.eyeFromObject, s);
  const CaseTolerance tol_ones = deriveTolerances(ones, s, ev);
  // The n·VP = 0 band as geometry: the model marks the specular term only where the
  // switch can change its value, so the band is read where nothing else decides it
  // (shininess 0: (n·ĥ)^0 = 1; no cone: spot = 1).
  Scene open = ones;
  for (Light& L : open.state.lights) L.spot_cutoff = 180;
  for (Material* m : {&open.state.front, &open.state.back}) m->shininess = 0;
  const ref::SampleEvaluation<double> ev_open = ref::evaluateSamples<double>(open.state, open.eyeFromObject, s);
  const CaseTolerance tol_open = deriveTolerances(open, s, ev_open);

  // What the comparison judges, and how closely: the scene's own terms and strict tolerances.
  const ref::SampleEvaluation<double> ev_real = ref::evaluateSamples<double>(st, M, s);
  const CaseTolerance tol = deriveTolerances(scene, s, ev_real);
  const std::vector<TermId>& terms = ev_real.terms;
  const size_t sum_t = terms.size() - 1;

  struct LightInfo {
    const std::vector<uint8_t>* edge = nullptr;  // kNearSpotCutoff of the light's terms
    const std::vector<uint8_t>* step = nullptr;  // kNearSpecularStep of its specular term
    std::vector<size_t> terms;                   // the light's terms in `terms`, and the Sum
    size_t type = 0, w = 0, mirror = 0, exponent = 0;  // its AltPlans
  };
  AltPlans alt;
  std::vector<LightInfo> li(plan.lights.size());
  for (size_t l = 0; l < plan.lights.size(); ++l) {
    const ref::LightPlan<double>& L = plan.lights[l];
    const int a = termIndex(ev.terms, TermKind::Ambient, L.index);
    const int sp = termIndex(ev.terms, TermKind::Specular, L.index);
    if (a >= 0) li[l].edge = &tol_ones.ambiguous[size_t(a)];
    if (sp >= 0) li[l].step = &tol_open.ambiguous[size_t(sp)];
    for (size_t t = 0; t < sum_t; ++t)
      if (terms[t].light == L.index) li[l].terms.push_back(t);
    li[l].terms.push_back(sum_t);
    LightingState x = st;
    Light& xl = x.lights[size_t(L.index)];
    // light.type: a directional light taken as the point (x, y, z, 1), a positional one
    // as the direction (x, y, z, 0).
    xl.position.w = st.lights[size_t(L.index)].position.w == 0 ? 1 : 0;
    li[l].type = alt.add(x, M);
    // light.position_w: P not divided by its w.
    x = st;
    x.lights[size_t(L.index)].position.w = 1;
    li[l].w = alt.add(x, M);
    // spot.facing: −VP·ŝ's sign turned, the spot direction reversed.
    x = st;
    x.lights[size_t(L.index)].spot_direction = -st.lights[size_t(L.index)].spot_direction;
    li[l].mirror = alt.add(x, M);
    // spot.exponent: 0 for a real power, 1 for 0.
    x = st;
    x.lights[size_t(L.index)].spot_exponent = st.lights[size_t(L.index)].spot_exponent == 0 ? 1 : 0;
    li[l].exponent = alt.add(x, M);
  }
  LightingState x = st;
  x.model.local_viewer = !st.model.local_viewer;
  const size_t viewer_alt = alt.add(x, M);
  x = st;
  x.specular_model = st.specular_model == SpecularModel::Phong ? SpecularModel::Blinn : SpecularModel::Phong;
  const size_t model_alt = alt.add(x, M);
  x = st;
  x.model.separate_specular = !st.model.separate_specular;
  const size_t separate_alt = alt.add(x, M);
  x = st;
  x.clamp_color = !st.clamp_color;
  const size_t clamp_alt = alt.add(x, M);
  // specular.shininess: each face's 0 taken as 1, any other as 0.
  const size_t shininess_alt = alt.plans.size();
  alt.plans.push_back(plan);
  for (ref::FaceMaterial<double>* f : {&alt.plans.back().front, &alt.plans.back().back})
    f->shininess = f->shininess == 0 ? 1 : 0;
  // color_material: off, then MODE/FACE (side 1 + mode·3 + face).
  std::vector<size_t> cm_alt;
  x = st;
  x.color_material.enabled = false;
  cm_alt.push_back(alt.add(x, M));
  for (int mode = 0; mode < 5; ++mode)
    for (int face = 0; face < 3; ++face) {
      x = st;
      x.color_material.enabled = true;
      x.color_material.mode = ColorMaterialMode(mode);
      x.color_material.face = Face(face);
      cm_alt.push_back(alt.add(x, M));
    }
  // normals: neither, normalize, rescale, both.
  std::vector<size_t> normals_alt;
  for (int k = 0; k < 4; ++k) {
    x = st;
    x.normalize = k == 1 || k == 3;
    x.rescale_normal = k == 2 || k == 3;
    normals_alt.push_back(alt.add(x, M));
  }

  const int normals = plan.normalize ? (plan.rescale ? 3 : 1) : (plan.rescale ? 2 : 0);
  int cm_side = 0;
  if (st.color_material.enabled) cm_side = 1 + int(st.color_material.mode) * 3 + int(st.color_material.face);
  bool any_specular = false;
  for (const auto& L : plan.lights) any_specular = any_specular || L.has_specular;
  std::vector<size_t> all_terms(terms.size());
  for (size_t t = 0; t < terms.size(); ++t) all_terms[t] = t;
  const std::vector<size_t> sum_only{sum_t};

  std::vector<uint8_t> judged(terms.size());
  std::vector<std::optional<Lit>> alt_lit(alt.plans.size());
  for (size_t i = 0; i < n; ++i) {
    const ref::vec3<double> p(s.pos_obj[0][i], s.pos_obj[1][i], s.pos_obj[2][i]);
    const ref::vec3<double> nn(s.nrm_obj[0][i], s.nrm_obj[1][i], s.nrm_obj[2][i]);
    const ref::vec4<double> col(s.color[0][i], s.color[1][i], s.color[2][i], s.color[3][i]);
    const bool front_facing = s.front_facing[i] != 0;
    const Lit lit = ref::evaluate(plan, p, nn, col, front_facing);
    const ref::FaceMaterial<double>& m = lit.back ? plan.back : plan.front;
    // Judged: no exclusion bit (kFloatUnderflow is judged, against [0, value]).
    for (size_t t = 0; t < terms.size(); ++t) judged[t] = (tol.ambiguous[t][i] & ~kFloatUnderflow) == 0;
    for (auto& a : alt_lit) a.reset();

    // Whether `al` (lit by `ap`) moves a judged term of `ts` out of its tolerance
    // (channel `ch` only, or every channel).
    auto differs = [&](const std::vector<size_t>& ts, const Plan& ap, const Lit& al, int ch) {
      for (size_t t : ts) {
        if (!judged[t]) continue;
        const dvec4 r = termValue(plan, lit, terms[t]), a = termValue(ap, al, terms[t]);
        const ToleranceInfo& ti = tol.terms[t];
        const bool range = (tol.ambiguous[t][i] & kFloatUnderflow) != 0;
        for (int c = ch < 0 ? 0 : ch; c < (ch < 0 ? ti.channel_count : std::min(ch + 1, ti.channel_count)); ++c) {
          if (!std::isfinite(r[c])) continue;
          if (!std::isfinite(a[c])) return true;
          const double e = ti.abs[size_t(c)];
          const double lo = (range ? std::min(r[c], 0.0) : r[c]) - e, hi = (range ? std::max(r[c], 0.0) : r[c]) + e;
          if (a[c] < lo || a[c] > hi) return true;
        }
      }
      return false;
    };
    auto byPlan = [&](const std::vector<size_t>& ts, size_t k, int ch = -1) {
      if (!alt_lit[k]) alt_lit[k] = ref::evaluate(alt.plans[k], p, nn, col, front_facing);
      return differs(ts, alt.plans[k], *alt_lit[k], ch);
    };
    auto byForce = [&](const std::vector<size_t>& ts, const ref::Forced& f, int ch = -1) {
      return differs(ts, plan, ref::evaluate(plan, p, nn, col, front_facing, f), ch);
    };
    // One count on side k of d; judged where a term of ts is; observable where observed().
    auto count = [&](D d, size_t k, const std::vector<size_t>& ts, auto&& observed) {
      ++out.samples[d][k];
      if (std::none_of(ts.begin(), ts.end(), [&](size_t t) { return judged[t] != 0; })) return;
      ++out.judged[d][k];
      if (observed()) ++out.observable[d][k];
    };

    for (size_t l = 0; l < plan.lights.size(); ++l) {
      const ref::LightPlan<double>& L = plan.lights[l];
      const ref::LightEval<double>& e = lit.light[size_t(L.index)];
      const std::vector<size_t>& ts = li[l].terms;
      ref::Forced f;
      f.light = L.index;
      auto forced = [&](auto set) {
        ref::Forced g = f;
        set(g);
        return byForce(ts, g);
      };
      count(kLightType, L.positional ? 1 : 0, ts, [&] { return byPlan(ts, li[l].type); });
      if (L.positional) {
        const bool w1 = L.position_eye.w == 1;
        count(kLightW, w1 ? 0 : 1, ts, [&] { return !w1 && byPlan(ts, li[l].w); });
      }
      const bool att_on = L.positional && !(L.k0 == 1 && L.k1 == 0 && L.k2 == 0);
      count(kAttenuation, att_on ? 1 : 0, ts, [&] { return forced([&](ref::Forced& g) { g.attenuation = att_on ? 0 : 1; }); });
      count(kSpotCutoff, L.cutoff180 ? 0 : 1, ts,
            [&] { return forced([&](ref::Forced& g) { g.spot = L.cutoff180 ? 1 : 0; }); });
      if (!L.cutoff180) {
        const double y = glm::dot(-e.vp, L.spot_dir_eye);
        const bool edge = li[l].edge && ((*li[l].edge)[i] & kNearSpotCutoff);
        const int cone = edge ? 1 : y >= L.cos_cutoff ? 0 : 2;
        count(kSpotCone, size_t(cone), ts, [&] {
          return (cone != 0 && forced([](ref::Forced& g) { g.cone = 0; })) ||
                 (cone != 2 && forced([](ref::Forced& g) { g.cone = 1; }));
        });
        count(kSpotFacing, y >= 0 ? 0 : -y >= L.cos_cutoff ? 2 : 1, ts, [&] { return byPlan(ts, li[l].mirror); });
        if (cone == 0) count(kSpotExponent, L.spot_exponent == 0 ? 0 : 1, ts, [&] { return byPlan(ts, li[l].exponent); });
      }
      // n·VP = 0: the tolerance model's band around it, or exactly 0.
      const bool step = (li[l].step && ((*li[l].step)[i] & kNearSpecularStep)) || e.n_dot_vp == 0;
      const int ndv = step ? 1 : e.n_dot_vp > 0 ? 0 : 2;
      if (L.has_diffuse)
        count(kDiffuseNdotVP, size_t(ndv), ts, [&] {
          return (ndv != 2 && forced([](ref::Forced& g) { g.diffuse = 1; })) ||
                 (ndv != 0 && forced([](ref::Forced& g) { g.diffuse = 0; }));
        });
      if (L.has_specular) {
        count(kSpecularNdotVP, size_t(ndv), ts, [&] {
          return (ndv != 2 && forced([](ref::Forced& g) { g.f = 0; })) ||
                 (ndv != 0 && forced([](ref::Forced& g) { g.f = 1; }));
        });
        count(kViewer, plan.local_viewer ? 1 : 0, ts, [&] { return byPlan(ts, viewer_alt); });
        count(kModel, plan.phong ? 1 : 0, ts, [&] { return byPlan(ts, model_alt); });
        if (ndv == 0) {
          const bool base_positive = e.n_dot_h > 0;
          count(kSpecularNdotH, base_positive ? 0 : 1, ts,
                [&] { return forced([&](ref::Forced& g) { g.base = base_positive ? 1 : 0; }); });
          count(kSpecularShininess, m.shininess == 0 ? 0 : 1, ts, [&] { return byPlan(ts, shininess_alt); });
          if (!base_positive)
            count(kSpecularZeroBase, m.shininess == 0 ? 0 : 1, ts,
                  [&] { return forced([&](ref::Forced& g) { g.zero_power = m.shininess == 0 ? 0 : 1; }); });
        }
      }
    }

    ref::Forced flip;
    flip.flip_face = 1;
    count(kFace, size_t((plan.two_side ? 2 : 0) + (front_facing ? 0 : 1)), all_terms,
          [&] { return byForce(all_terms, flip); });
    // A mode and face tracked: the other side is the material untracked (off); off: any
    // mode and face tracking the vertex colour.
    count(kColorMaterial, size_t(cm_side), all_terms, [&] {
      if (cm_side != 0) return byPlan(all_terms, cm_alt[0]);
      for (size_t k = 1; k < cm_alt.size(); ++k)
        if (byPlan(all_terms, cm_alt[k])) return true;
      return false;
    });
    if (st.color_material.enabled) {
      const bool face_front = !lit.back;
      const bool tracks = face_front ? faceHasFront(st.color_material.face) : faceHasBack(st.color_material.face);
      // The other face only (tracks), or both faces (keeps).
      const int other_face = tracks ? (face_front ? int(Face::Back) : int(Face::Front)) : int(Face::FrontAndBack);
      const size_t k = size_t(1 + int(st.color_material.mode) * 3 + other_face);
      count(kColorMaterialFace, tracks ? 0 : 1, all_terms, [&] { return byPlan(all_terms, cm_alt[k]); });
    }
    count(kNormals, size_t(normals), all_terms, [&] {
      for (int k = 0; k < 4; ++k)
        if (k != normals && byPlan(all_terms, normals_alt[size_t(k)])) return true;
      return false;
    });
    if (any_specular)
      count(kSeparateSpecular, plan.separate_specular ? 1 : 0, sum_only, [&] { return byPlan(sum_only, separate_alt); });
    count(kClamp, plan.clamp ? 0 : 1, sum_only, [&] { return byPlan(sum_only, clamp_alt); });
    if (plan.clamp) {
      // The clamps' other branches, each forced on every channel: [0..2] c_pri's,
      // [3..5] c_sec's, [6..7] the sum's, [8..10] alpha's.
      std::array<std::optional<Lit>, 11> clamped;
      auto branch = [&](size_t slot, int side, int ch) {
        if (!clamped[slot]) {
          ref::Forced g;
          const int which = slot < 3 ? 0 : slot < 6 ? 1 : slot < 8 ? 2 : 3;
          (which == 0 ? g.clamp_primary : which == 1 ? g.clamp_secondary : which == 2 ? g.clamp_sum : g.clamp_alpha) = side;
          clamped[slot] = ref::evaluate(plan, p, nn, col, front_facing, g);
        }
        return differs(sum_only, plan, *clamped[slot], ch);
      };
      auto three = [&](D d, double v, size_t first, int ch) {
        const int side = clampSide(v);
        count(d, size_t(side), sum_only, [&] {
          for (int k = 0; k < 3; ++k)
            if (k != side && branch(first + size_t(k), k, ch)) return true;
          return false;
        });
      };
      for (int ch = 0; ch < 3; ++ch) {
        const double pri = lit.primary[ch];
        three(kClampPrimary, pri, 0, ch);
        if (plan.separate_specular) {
          const double sec = lit.secondary[ch];
          three(kClampSecondary, sec, 3, ch);
          const double sum = std::clamp(pri, 0.0, 1.0) + std::clamp(sec, 0.0, 1.0);
          const int side = sum > 1 ? 0 : 1;
          count(kClampSum, size_t(side), sum_only, [&] { return branch(size_t(6 + (1 - side)), 1 - side, ch); });
        }
      }
      three(kClampAlpha, lit.primary.w, 8, 3);
    }
  }
  return out;
}

}  // namespace glp::coverage
