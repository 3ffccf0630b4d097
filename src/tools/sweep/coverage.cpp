#include "tools/sweep/coverage.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "reference/evaluate_samples.hpp"
#include "reference/lighting.hpp"
#include "reference/terms.hpp"
#include "judge/tolerance.hpp"

namespace glp::coverage {
namespace {

// Indices into decisions(); keep in its order.
enum D : size_t {
  kLightType,
  kLightW,
  kAttenuation,
  kSpotCutoff,
  kSpotCone,
  kSpotFacing,
  kSpotExponent,
  kDiffuseNdotVP,
  kSpecularNdotVP,
  kSpecularNdotH,
  kSpecularShininess,
  kSpecularZeroBase,
  kViewer,
  kModel,
  kFace,
  kColorMaterial,
  kColorMaterialFace,
  kNormals,
  kSeparateSpecular,
  kClamp,
  kClampPrimary,
  kClampSecondary,
  kClampSum,
  kClampAlpha,
  kDecisionCount
};

const char* const kModes[] = {"emission", "ambient", "diffuse", "specular", "ambient_and_diffuse"};
const char* const kFaces[] = {"front", "back", "front_and_back"};

std::vector<Decision> makeDecisions() {
  const std::string pl = "sample x light", ps = "sample";
  std::vector<Decision> v(kDecisionCount);
  v[kLightType] = {"light.type", {"directional", "positional"}, pl, "P_i's w = 0 or not: VP = P̂ or P/w − V (every light)"};
  v[kLightW] = {"light.position_w", {"one", "other"}, pl, "a positional light's w: 1, or a homogeneous P that P/w divides"};
  v[kAttenuation] = {"light.attenuation", {"off", "on"}, pl,
                     "att_i = 1 (directional, or k = (1, 0, 0)) or 1/(k0 + k1 d + k2 d²)"};
  v[kSpotCutoff] = {"spot.cutoff", {"180", "cone"}, pl, "spot_i = 1 (cutoff 180) or the cone's factor"};
  v[kSpotCone] = {"spot.cone", {"inside", "edge", "outside"}, pl,
                  "−VP·ŝ ≥ cos cutoff (spot = (−VP·ŝ)^e), within the tolerance model's cone-edge band, or below "
                  "(spot = 0); lights with a cone"};
  v[kSpotFacing] = {"spot.facing", {"front", "behind", "behind_in_mirrored_cone"}, pl,
                    "−VP·ŝ ≥ 0, < 0, or ≤ −cos cutoff (behind the light, where |−VP·ŝ| would be inside the cone); "
                    "lights with a cone"};
  v[kSpotExponent] = {"spot.exponent", {"zero", "nonzero"}, pl,
                      "e = 0 ((−VP·ŝ)^0 = 1) or not; samples inside the cone (not on its edge)"};
  v[kDiffuseNdotVP] = {"diffuse.n_dot_vp", {"positive", "zero", "negative"}, pl,
                       "n ⊙ VP: n·VP > 0, within the tolerance model's band around 0, or < 0 (clamped to 0); lights "
                       "with a diffuse term"};
  v[kSpecularNdotVP] = {"specular.n_dot_vp", {"positive", "zero", "negative"}, pl,
                        "f_i = 1 or 0: n·VP > 0, within the band around 0, or < 0; lights with a specular term"};
  v[kSpecularNdotH] = {"specular.n_dot_h", {"positive", "nonpositive"}, pl,
                       "n ⊙ ĥ (Blinn) or R·VP_e (Phong) > 0 or clamped to 0; where f_i = 1"};
  v[kSpecularShininess] = {"specular.shininess", {"zero", "nonzero"}, pl,
                           "s_rm of the face lit: 0 ((n ⊙ ĥ)^0 = 1) or not; where f_i = 1"};
  v[kSpecularZeroBase] = {"specular.zero_base", {"shininess_zero", "shininess_nonzero"}, pl,
                          "n ⊙ ĥ = 0 raised to s: 0^0 = 1 (GL 2.1 §2.1.1) or 0^s = 0; where f_i = 1 and n·ĥ ≤ 0"};
  v[kViewer] = {"viewer", {"infinite", "local"}, pl, "VP_e = (0, 0, 1) or normalize(−V); lights with a specular term"};
  v[kModel] = {"specular.model", {"blinn", "phong"}, pl,
               "n·ĥ (GL) or the article's R·VP_e (a scene's specular_model); lights with a specular term"};
  v[kFace] = {"face", {"front_one_sided", "back_one_sided", "front_two_sided", "back_two_sided"}, ps,
              "the facing of the sample's triangle and GL_LIGHT_MODEL_TWO_SIDE: back + two-sided lights with the "
              "back material and −n"};
  Decision cm{"color_material", {"off"}, ps, "glColorMaterial(face, mode) in force, or GL_COLOR_MATERIAL off"};
  for (const char* m : kModes)
    for (const char* f : kFaces) cm.sides.push_back(std::string(m) + "/" + f);
  v[kColorMaterial] = cm;
  v[kColorMaterialFace] = {"color_material.face_lit", {"tracks", "keeps_material"}, ps,
                           "with colour material on: the face lit takes the vertex colour, or keeps its material "
                           "(colour material applies to the other face only)"};
  v[kNormals] = {"normals", {"neither", "normalize", "rescale", "both"}, ps,
                 "GL_NORMALIZE and GL_RESCALE_NORMAL (GL 2.1 §2.11.3; both: normalize wins)"};
  v[kSeparateSpecular] = {"separate_specular", {"off", "on"}, ps,
                          "GL_SEPARATE_SPECULAR_COLOR: the specular terms go to c_sec, or into c_pri"};
  v[kClamp] = {"clamp", {"on", "off"}, ps, "GL_CLAMP_VERTEX_COLOR: the colours are clamped to [0, 1], or not"};
  v[kClampPrimary] = {"clamp.primary", {"above_1", "below_0", "inside"}, "sample x channel",
                      "c_pri's R, G, B before the clamp; clamping on"};
  v[kClampSecondary] = {"clamp.secondary", {"above_1", "below_0", "inside"}, "sample x channel",
                        "c_sec's R, G, B before the clamp; separate specular and clamping on"};
  v[kClampSum] = {"clamp.sum", {"above_1", "inside"}, "sample x channel",
                  "clamp(c_pri) + clamp(c_sec) before the last clamp; separate specular and clamping on"};
  v[kClampAlpha] = {"clamp.alpha", {"above_1", "below_0", "inside"}, ps,
                    "the lit alpha (d_cm's alpha) before the clamp; clamping on"};
  return v;
}

int clampSide(double v) { return v > 1 ? 0 : v < 0 ? 1 : 2; }

/// Where a term of `light` sits in `terms`, or -1.
int termIndex(const std::vector<TermId>& terms, TermKind kind, int light) {
  for (size_t t = 0; t < terms.size(); ++t)
    if (terms[t].kind == kind && terms[t].light == light) return int(t);
  return -1;
}

}  // namespace

const std::vector<Decision>& decisions() {
  static const std::vector<Decision> v = makeDecisions();
  return v;
}

Counts::Counts() {
  for (const Decision& d : decisions()) samples.emplace_back(d.sides.size(), 0);
}

Counts countDecisions(const Scene& scene, const SampleSet& s) {
  Counts out;
  auto& c = out.samples;
  const LightingState& st = scene.state;
  const ref::Plan<double> plan = ref::makePlan<double>(st, scene.eyeFromObject);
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
  const CaseTolerance tol = deriveTolerances(ones, s, ev);
  // The n·VP = 0 band as geometry: the model marks the specular term only where the
  // switch can change its value, so the band is read where nothing else decides it
  // (shininess 0: (n·ĥ)^0 = 1; no cone: spot = 1).
  Scene open = ones;
  for (Light& L : open.state.lights) L.spot_cutoff = 180;
  for (Material* m : {&open.state.front, &open.state.back}) m->shininess = 0;
  const ref::SampleEvaluation<double> ev_open = ref::evaluateSamples<double>(open.state, open.eyeFromObject, s);
  const CaseTolerance tol_open = deriveTolerances(open, s, ev_open);

  struct LightBands {
    const std::vector<uint8_t>* edge = nullptr;  // kNearSpotCutoff of the light's terms
    const std::vector<uint8_t>* step = nullptr;  // kNearSpecularStep of its specular term
  };
  std::vector<LightBands> bands(plan.lights.size());
  for (size_t l = 0; l < plan.lights.size(); ++l) {
    const int a = termIndex(ev.terms, TermKind::Ambient, plan.lights[l].index);
    const int sp = termIndex(ev.terms, TermKind::Specular, plan.lights[l].index);
    if (a >= 0) bands[l].edge = &tol.ambiguous[size_t(a)];
    if (sp >= 0) bands[l].step = &tol_open.ambiguous[size_t(sp)];
  }

  const int normals = plan.normalize ? (plan.rescale ? 3 : 1) : (plan.rescale ? 2 : 0);
  int cm_side = 0;
  if (st.color_material.enabled) cm_side = 1 + int(st.color_material.mode) * 3 + int(st.color_material.face);
  bool any_specular = false;
  for (const auto& L : plan.lights) any_specular = any_specular || L.has_specular;

  for (size_t i = 0; i < n; ++i) {
    const ref::vec3<double> p(s.pos_obj[0][i], s.pos_obj[1][i], s.pos_obj[2][i]);
    const ref::vec3<double> nn(s.nrm_obj[0][i], s.nrm_obj[1][i], s.nrm_obj[2][i]);
    const ref::vec4<double> col(s.color[0][i], s.color[1][i], s.color[2][i], s.color[3][i]);
    const bool front_facing = s.front_facing[i] != 0;
    const ref::Lit<double> lit = ref::evaluate(plan, p, nn, col, front_facing);
    const ref::FaceMaterial<double>& m = lit.back ? plan.back : plan.front;

    for (size_t l = 0; l < plan.lights.size(); ++l) {
      const ref::LightPlan<double>& L = plan.lights[l];
      const ref::LightEval<double>& e = lit.light[size_t(L.index)];
      ++c[kLightType][L.positional ? 1 : 0];
      if (L.positional) ++c[kLightW][L.position_eye.w == 1 ? 0 : 1];
      ++c[kAttenuation][L.positional && !(L.k0 == 1 && L.k1 == 0 && L.k2 == 0) ? 1 : 0];
      ++c[kSpotCutoff][L.cutoff180 ? 0 : 1];
      if (!L.cutoff180) {
        const double y = glm::dot(-e.vp, L.spot_dir_eye);
        const bool edge = bands[l].edge && ((*bands[l].edge)[i] & kNearSpotCutoff);
        const int cone = edge ? 1 : y >= L.cos_cutoff ? 0 : 2;
        ++c[kSpotCone][size_t(cone)];
        ++c[kSpotFacing][y >= 0 ? 0 : -y >= L.cos_cutoff ? 2 : 1];
        if (cone == 0) ++c[kSpotExponent][L.spot_exponent == 0 ? 0 : 1];
      }
      const bool step = bands[l].step && ((*bands[l].step)[i] & kNearSpecularStep);
      const int ndv = step ? 1 : e.n_dot_vp > 0 ? 0 : 2;
      if (L.has_diffuse) ++c[kDiffuseNdotVP][size_t(ndv)];
      if (L.has_specular) {
        ++c[kSpecularNdotVP][size_t(ndv)];
        ++c[kViewer][plan.local_viewer ? 1 : 0];
        ++c[kModel][plan.phong ? 1 : 0];
        if (ndv == 0) {
          const bool base_positive = e.n_dot_h > 0;
          ++c[kSpecularNdotH][base_positive ? 0 : 1];
          ++c[kSpecularShininess][m.shininess == 0 ? 0 : 1];
          if (!base_positive) ++c[kSpecularZeroBase][m.shininess == 0 ? 0 : 1];
        }
      }
    }

    ++c[kFace][(plan.two_side ? 2 : 0) + (front_facing ? 0 : 1)];
    ++c[kColorMaterial][size_t(cm_side)];
    if (st.color_material.enabled) {
      const bool face_front = !lit.back;
      const bool tracks = face_front ? faceHasFront(st.color_material.face) : faceHasBack(st.color_material.face);
      ++c[kColorMaterialFace][tracks ? 0 : 1];
    }
    ++c[kNormals][size_t(normals)];
    if (any_specular) ++c[kSeparateSpecular][plan.separate_specular ? 1 : 0];
    ++c[kClamp][plan.clamp ? 0 : 1];
    if (plan.clamp) {
      for (int ch = 0; ch < 3; ++ch) {
        const double pri = lit.primary[ch];
        ++c[kClampPrimary][size_t(clampSide(pri))];
        if (plan.separate_specular) {
          const double sec = lit.secondary[ch];
          ++c[kClampSecondary][size_t(clampSide(sec))];
          const double sum = std::clamp(pri, 0.0, 1.0) + std::clamp(sec, 0.0, 1.0);
          ++c[kClampSum][sum > 1 ? 0 : 1];
        }
      }
      ++c[kClampAlpha][size_t(clampSide(lit.primary.w))];
    }
  }
  return out;
}

Table::Table() {
  for (const Decision& d : decisions()) {
    samples.emplace_back(d.sides.size(), 0);
    cases.emplace_back(d.sides.size(), 0);
  }
}

void Table::add(const Counts& c) {
  ++case_count;
  for (size_t d = 0; d < samples.size(); ++d)
    for (size_t k = 0; k < samples[d].size(); ++k) {
      samples[d][k] += c.samples[d][k];
      if (c.samples[d][k] > 0) ++cases[d][k];
    }
}

size_t Table::uncovered() const { return uncoveredSides().size(); }

std::vector<std::string> Table::uncoveredSides() const {
  std::vector<std::string> out;
  const auto& ds = decisions();
  for (size_t d = 0; d < ds.size(); ++d)
    for (size_t k = 0; k < ds[d].sides.size(); ++k)
      if (samples[d][k] == 0) out.push_back(ds[d].name + "/" + ds[d].sides[k]);
  return out;
}

std::string tableText(const Table& t) {
  std::ostringstream o;
  const auto& ds = decisions();
  char line[256];
  std::snprintf(line, sizeof line, "%-24s %-32s %14s %7s  %s\n", "decision", "side", "samples", "cases", "counted per");
  o << "decision coverage over " << t.case_count << " cases (docs/coverage.md):\n" << line;
  for (size_t d = 0; d < ds.size(); ++d)
    for (size_t k = 0; k < ds[d].sides.size(); ++k) {
      std::snprintf(line, sizeof line, "%-24s %-32s %14llu %7llu  %s%s\n", ds[d].name.c_str(), ds[d].sides[k].c_str(),
                    static_cast<unsigned long long>(t.samples[d][k]), static_cast<unsigned long long>(t.cases[d][k]),
                    ds[d].unit.c_str(), t.samples[d][k] == 0 ? "  UNCOVERED" : "");
      o << line;
    }
  o << t.uncovered() << " uncovered decision sides\n";
  return o.str();
}

std::string tableCsv(const Table& t) {
  std::ostringstream o;
  const auto& ds = decisions();
  o << "decision,side,unit,samples,cases,covered\n";
  for (size_t d = 0; d < ds.size(); ++d)
    for (size_t k = 0; k < ds[d].sides.size(); ++k)
      o << ds[d].name << "," << ds[d].sides[k] << "," << ds[d].unit << "," << t.samples[d][k] << "," << t.cases[d][k]
        << "," << (t.samples[d][k] > 0 ? "yes" : "UNCOVERED") << "\n";
  return o.str();
}

}  // namespace glp::coverage
