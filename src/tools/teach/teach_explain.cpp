#include "tools/teach/teach_explain.hpp"

#include <cmath>
#include <sstream>

#include "reference/evaluate_samples.hpp"
#include "reference/lighting.hpp"
#include "judge/evaluate.hpp"
#include "judge/mesh_compare.hpp"
#include "tools/teach/teach_common.hpp"
#include "judge/tolerance.hpp"

namespace glp::teach {

namespace {

using ref::vec3;
using ref::vec4;
using V3 = vec3<double>;
using V4 = vec4<double>;

std::vector<double> v(const V3& a) { return {a.x, a.y, a.z}; }
std::vector<double> v(const V4& a) { return {a.x, a.y, a.z, a.w}; }
std::vector<double> v(double a) { return {a}; }

V3 sampleVec(const std::array<std::vector<float>, 3>& a, size_t i) {
  return V3(double(a[0][i]), double(a[1][i]), double(a[2][i]));
}

std::string L(int i) { return std::to_string(i); }

/// Builds the lines in equation order.
class Lines {
 public:
  std::vector<ExplainLine> out;
  void add(std::string key, std::string symbol, std::string what, std::vector<double> value, std::string cite,
           std::string note = "", int light = -1) {
    out.push_back({std::move(key), std::move(symbol), std::move(what), std::move(value), std::move(cite),
                   std::move(note), light});
  }
};

const char* kModelview = "GL 2.1 §2.11: eye coordinates = modelview M × V; §2.14.1 lights in eye coordinates";

void addMaterial(Lines& ls, const ref::FaceMaterial<double>& m, const V4& color, bool back) {
  const std::string face = back ? "back" : "front";
  const std::string cite = "GL 2.1 §2.14.1 (table 2.10: material parameters, " + face + " face)";
  auto pick = [&](bool tracked, const V4& mat) { return tracked ? color : mat; };
  const char* tracked = "taken from glColor: colour material, §2.14.3";
  ls.add("material.ambient", "a_cm", face + " material ambient", v(pick(m.track_ambient, m.ambient)), cite,
         m.track_ambient ? tracked : "");
  ls.add("material.diffuse", "d_cm", face + " material diffuse (its alpha is the lit alpha)",
         v(pick(m.track_diffuse, m.diffuse)), cite, m.track_diffuse ? tracked : "");
  ls.add("material.specular", "s_cm", face + " material specular", v(pick(m.track_specular, m.specular)), cite,
         m.track_specular ? tracked : "");
  ls.add("material.emission", "e_cm", face + " material emission", v(pick(m.track_emission, m.emission)), cite,
         m.track_emission ? tracked : "");
  ls.add("material.shininess", "s_rm", face + " specular exponent (GL_SHININESS)", v(m.shininess), cite);
}

void addLight(Lines& ls, const ref::Plan<double>& plan, const ref::LightPlan<double>& lp,
              const ref::LightEval<double>& e, double shininess, const V3& position_eye, const V3& n) {
  const int i = lp.index;
  const std::string s = L(i);
  const std::string pre = "light" + s + ".";
  ls.add(pre + "position_eye", "P_" + s, "light position in eye coordinates", v(lp.position_eye),
         "GL 2.1 §2.14.2: GL_POSITION is multiplied by the modelview current at the glLight call",
         lp.positional ? "positional (w != 0)" : "directional (w = 0)", i);
  ls.add(pre + "vp", "VP_" + s, "unit vector from the vertex to the light", v(e.vp),
         lp.positional ? "GL 2.1 §2.14.1: VP_i, from V to P_i, normalized"
                       : "GL 2.1 §2.14.1: VP_i; for w = 0 it is P_i's direction, normalized",
         "", i);
  if (lp.positional)
    ls.add(pre + "d", "d_" + s, "distance from the vertex to the light", v(e.distance),
           "GL 2.1 §2.14.1: ‖VP_i‖ before normalizing, used by att_i", "", i);
  if (plan.phong) {
    // GL's half vector, for comparison: the Phong model does not use it.
    const V3 h = ref::halfVector(e.vp, position_eye, plan.local_viewer);
    ls.add(pre + "h", "ĥ_" + s, "half vector, normalized (what GL would use)", v(h),
           "GL 2.1 §2.14.1: h_i = VP_i + VP_e, ĥ_i = h_i/‖h_i‖; not used by the article's Phong",
           "n·ĥ = " + num(glm::dot(n, h)), i);
    ls.add(pre + "r", "R_" + s, "reflected light vector 2(n·VP)n − VP (the article's Phong)", v(e.h),
           "not GL: the article's Phong model replaces §2.14.1's n·ĥ_i by R·VP_e", "", i);
    ls.add(pre + "n_dot_h", "R_" + s + "·VP_e", "cosine between reflected light and view", v(e.n_dot_h),
           "not GL: the article's Phong (R·V)", "clamped: " + num(std::max(e.n_dot_h, 0.0)), i);
  } else {
    ls.add(pre + "h", "ĥ_" + s, "half vector, normalized",
           v(e.h),
           plan.local_viewer ? "GL 2.1 §2.14.1: h_i = VP_i + VP_e (local viewer), ĥ_i = h_i/‖h_i‖"
                             : "GL 2.1 §2.14.1: h_i = VP_i + (0,0,1) (infinite viewer), ĥ_i = h_i/‖h_i‖",
           "", i);
  }
  ls.add(pre + "n_dot_vp", "n·VP_" + s, "cosine between normal and light", v(e.n_dot_vp),
         "GL 2.1 §2.14.1: n ⊙ VP_i = max(n·VP_i, 0) weighs the diffuse term",
         "clamped: " + num(std::max(e.n_dot_vp, 0.0)), i);
  if (!plan.phong)
    ls.add(pre + "n_dot_h", "n·ĥ_" + s, "cosine between normal and half vector", v(e.n_dot_h),
           "GL 2.1 §2.14.1: n ⊙ ĥ_i = max(n·ĥ_i, 0), raised to s_rm",
           "clamped: " + num(std::max(e.n_dot_h, 0.0)), i);
  ls.add(pre + "f", "f_" + s, "specular switch", v(e.f),
         "GL 2.1 §2.14.1: f_i = 1 if n ⊙ VP_i ≠ 0, else 0 (no highlight when the light is behind)", "", i);
  std::string att_note = lp.positional ? "k0 = " + num(lp.k0) + ", k1 = " + num(lp.k1) + ", k2 = " + num(lp.k2)
                                       : "directional light: 1";
  ls.add(pre + "attenuation", "att_" + s, "distance attenuation", v(e.attenuation),
         "GL 2.1 §2.14.1: att_i = 1/(k0 + k1 d + k2 d²) if P_i's w ≠ 0, else 1", att_note, i);
  if (!lp.cutoff180) {
    const V3 minus_vp = -e.vp;
    ls.add(pre + "spot_cos", "−VP_" + s + "·ŝ_d" + s, "cosine between the spot axis and the light-to-vertex ray",
           v(glm::dot(minus_vp, lp.spot_dir_eye)),
           "GL 2.1 §2.14.1: −VP_i ⊙ ŝ_di, compared with cos(s_cli)",
           "cos(cutoff) = " + num(lp.cos_cutoff) + ", ŝ_d (eye) = " + vecText(&lp.spot_dir_eye.x, 3), i);
  }
  ls.add(pre + "spot", "spot_" + s, "spotlight factor", v(e.spot),
         "GL 2.1 §2.14.1: spot_i = (−VP_i ⊙ ŝ_di)^s_rli inside the cone, 0 outside, 1 for cutoff 180",
         lp.cutoff180 ? "cutoff 180: no cone" : "exponent s_rli = " + num(lp.spot_exponent), i);
  ls.add(pre + "spec_factor", plan.phong ? "f_" + s + "(R_" + s + "⊙VP_e)^s_rm" : "f_" + s + "(n⊙ĥ_" + s + ")^s_rm",
         "specular factor", v(e.spec_factor),
         plan.phong ? "the article's Phong: f_i (R ⊙ VP_e)^s_rm (0^0 = 1, GL 2.1 §2.1.1)"
                    : "GL 2.1 §2.14.1: f_i (n ⊙ ĥ_i)^s_rm (0^0 = 1, §2.1.1)",
         "s_rm = " + num(shininess), i);
  ls.add(pre + "ambient", "ambient_" + s, "light ambient term", v(e.ambient),
         "GL 2.1 §2.14.1: att_i spot_i a_cm a_cli", "a_cli = " + vecText(&lp.ambient.x, 3), i);
  ls.add(pre + "diffuse", "diffuse_" + s, "light diffuse term", v(e.diffuse),
         "GL 2.1 §2.14.1: att_i spot_i (n ⊙ VP_i) d_cm d_cli", "d_cli = " + vecText(&lp.diffuse.x, 3), i);
  ls.add(pre + "specular", "specular_" + s, "light specular term", v(e.specular),
         std::string(plan.phong ? "GL 2.1 §2.14.1 with the article's Phong: att_i spot_i f_i (R_i ⊙ VP_e)^s_rm s_cm s_cli"
                                : "GL 2.1 §2.14.1: att_i spot_i f_i (n ⊙ ĥ_i)^s_rm s_cm s_cli") +
             std::string(plan.separate_specular ? " (goes to c_sec)" : " (part of c_pri)"),
         "s_cli = " + vecText(&lp.specular.x, 3), i);
}

}  // namespace

const ExplainLine* Explanation::line(const std::string& key) const {
  for (const ExplainLine& l : lines)
    if (l.key == key) return &l;
  return nullptr;
}

Explanation explainSample(const Scene& scene, const SampleSet& samples, size_t i) {
  Explanation ex;
  ex.scene_name = scene.name;
  ex.scene_path = scene.source_path;
  ex.model = scene.state.specular_model == SpecularModel::Phong ? "phong" : "blinn";
  ex.x = samples.px[i];
  ex.y = samples.py[i];
  ex.sample = i;
  ex.sample_offset = scene.sample_at_center ? kPixelCentre : kSampleOffset;
  ex.front_facing = samples.front_facing[i] != 0;

  const ref::Plan<double> plan = ref::makePlan<double>(scene.state, scene.eyeFromObject);
  const V3 pos = sampleVec(samples.pos_obj, i), nrm = sampleVec(samples.nrm_obj, i);
  const V4 color(samples.color[0][i], samples.color[1][i], samples.color[2][i], samples.color[3][i]);
  const ref::Lit<double> lit = ref::evaluate(plan, pos, nrm, color, ex.front_facing);

  Lines ls;
  const char* kSample = "glparity samples.hpp: exact ray/triangle hit through window (X+0.75, Y+0.75), float";
  ls.add("object.position", "V", "object-space position (glVertex)", v(pos), kSample);
  ls.add("object.normal", "n_obj", "object-space normal (glNormal)", v(nrm), kSample);
  ls.add("object.color", "c", "vertex colour (glColor)", v(color), kSample);
  ls.add("position_eye", "V_e", "eye-space position", v(lit.position_eye), kModelview);
  const V3 n_unflipped = ref::eyeNormal(plan.eyeFromObjectInv, nrm, plan.rescale, plan.normalize);
  std::string ncite = "GL 2.1 §2.11.3: n = n_obj M⁻¹ (inverse transpose of the modelview)";
  if (plan.normalize) ncite += ", then normalized (GL_NORMALIZE)";
  else if (plan.rescale) ncite += ", then rescaled (GL_RESCALE_NORMAL)";
  if (lit.back) ncite += "; back face with two-sided lighting: −n (§2.14.1)";
  ls.add("normal_eye", "n", "eye-space normal", v(lit.normal_eye), ncite,
         "|n| = " + num(std::sqrt(glm::dot(n_unflipped, n_unflipped))) +
             (plan.normalize || plan.rescale ? "" : " (used as is: GL_NORMALIZE is off)") +
             (plan.two_side ? (lit.back ? "; back face" : "; front face") : ""));
  const V3 vp_e = plan.local_viewer ? ref::normalizeVec(-lit.position_eye) : V3(0, 0, 1);
  ls.add("vp_e", "VP_e", "unit vector towards the eye", v(vp_e),
         plan.local_viewer ? "GL 2.1 §2.14.1: VP_e from V to the eye at (0,0,0) (GL_LIGHT_MODEL_LOCAL_VIEWER)"
                           : "GL 2.1 §2.14.1: infinite viewer, VP_e replaced by (0,0,1)");
  const ref::FaceMaterial<double>& m = lit.back ? plan.back : plan.front;
  addMaterial(ls, m, color, lit.back);
  ls.add("emission", "emission", "emission term", v(lit.emission), "GL 2.1 §2.14.1: c_pri's first term e_cm");
  ls.add("scene_ambient", "a_cm·a_cs", "scene ambient term", v(lit.scene_ambient),
         "GL 2.1 §2.14.1: a_cm a_cs (a_cs = GL_LIGHT_MODEL_AMBIENT)", "a_cs = " + vecText(&plan.scene_ambient.x, 3));
  for (const ref::LightPlan<double>& lp : plan.lights) addLight(ls, plan, lp, lit.light[lp.index], m.shininess, lit.position_eye, lit.normal_eye);

  ls.add("primary", "c_pri", "primary colour, before clamping (A = d_cm's alpha)", v(lit.primary),
         plan.separate_specular ? "GL 2.1 §2.14.1: c_pri = e_cm + a_cm a_cs + Σ att spot (ambient + diffuse)"
                                : "GL 2.1 §2.14.1: c_pri = e_cm + a_cm a_cs + Σ att spot (ambient + diffuse + specular)");
  ls.add("secondary", "c_sec", "secondary colour, before clamping", v(lit.secondary),
         plan.separate_specular ? "GL 2.1 §2.14.1: c_sec = Σ att spot f (n⊙ĥ)^s s_cm s_cli (GL_SEPARATE_SPECULAR_COLOR)"
                                : "GL 2.1 §2.14.1: c_sec = (0,0,0) with GL_SINGLE_COLOR");
  const V4 sum(V3(lit.primary) + lit.secondary, lit.primary.w);
  ls.add("sum", "c_pri + c_sec", "the sum of every term, before clamping", v(sum),
         "GL 2.1 §2.14.1 (the sum) and §3.9 (primary + secondary colour, after texturing)");
  ls.add("color", "clamp(c)", "what reaches the framebuffer", v(lit.color),
         plan.clamp ? "GL 2.1 §2.14.6: lit colours clamped to [0,1]; §3.9: clamp(c_pri) + clamp(c_sec), clamped"
                    : "GL_CLAMP_VERTEX_COLOR is FALSE: the unclamped sum (GL 3.0 glClampColor)");
  ex.lines = std::move(ls.out);

  // Term values, tolerances and ambiguity as the comparison sees them (whole case).
  const ref::SampleEvaluation<double> ev = ref::evaluateSamples<double>(scene.state, scene.eyeFromObject, samples);
  const CaseTolerance tol = deriveTolerances(scene, samples, ev);
  ex.terms = ev.terms;
  for (size_t t = 0; t < ev.terms.size(); ++t) {
    std::array<double, 4> r{}, tl{};
    for (int c = 0; c < 4; ++c) {
      r[size_t(c)] = ev.values[t][4 * i + size_t(c)];
      tl[size_t(c)] = c < tol.terms[t].channel_count ? tol.terms[t].abs[size_t(c)] : 0.0;
    }
    ex.reference.push_back(r);
    ex.tolerance.push_back(tl);
    ex.ambiguous.push_back(tol.ambiguous[t][i]);
  }
  return ex;
}

void addEvaluators(Explanation& e, const Scene& scene, const SampleSet& samples, size_t i,
                   const std::vector<Backend*>& backends) {
  const SampleSet one = samples.cutOut(i);
  const std::vector<Pass> passes = makePasses(scene.state);
  for (Backend* b : backends) {
    EvaluatorAtPixel ep;
    ep.id = b->id();
    Attempt<RenderOutput> at = attemptRender<RenderOutput>(*b, scene, [&] { return b->render(scene, one, passes); });
    if (at.rendered() && at.output->passes.size() != e.terms.size()) {
      at.outcome = Outcome::Fail;
      at.reason = ep.id + ": returned " + std::to_string(at.output->passes.size()) + " passes for " +
                  std::to_string(e.terms.size()) + " terms";
      at.output.reset();
    }
    if (at.rendered()) {
      for (const auto& p : at.output->passes) {
        std::array<double, 4> val{};
        for (int c = 0; c < 4; ++c) val[size_t(c)] = p.size() >= 4 ? double(p[size_t(c)]) : NAN;
        ep.terms.push_back(val);
      }
      ep.status = "rendered";
    } else {
      ep.status = at.outcome == Outcome::NotApplicable ? "n/a" : at.outcome == Outcome::Skip ? "unavailable" : "failed";
      ep.reason = at.reason;
    }
    e.evaluators.push_back(std::move(ep));
  }
}

std::string exclusionReason(uint8_t bits) {
  std::string s = ambiguityReason(uint8_t(bits & ~kMeshNearEdge));
  if (bits & kMeshNearEdge)
    s += std::string(s.empty() ? "" : "; ") +
         "near a triangle edge (mesh mode): a slightly moved sample point may land on another triangle, "
         "which GL may legally show there";
  const uint8_t known = kNearSpecularStep | kNearSpotCutoff | kIllConditioned | kFloatRange | kMeshNearEdge;
  if (bits & ~known) s += std::string(s.empty() ? "" : "; ") + "unnamed exclusion bits " + std::to_string(bits & ~known);
  return s;
}

std::string formatExplanation(const Explanation& e) {
  std::ostringstream o;
  o << "glparity explain: " << e.scene_name << " (" << e.scene_path << "), model " << e.model << "\n";
  o << "pixel (" << e.x << "," << e.y << "): " << kPixelConvention << "\n";
  o << samplePositionText(e) << "\n";
  o << "sample " << e.sample << ", " << (e.front_facing ? "front" : "back")
    << "-facing; all values from the double reference of GL 2.1 §2.14.1\n";
  auto pad = [](std::string s, size_t w) {
    // UTF-8 aware enough: count code points, not bytes.
    size_t cps = 0;
    for (unsigned char ch : s) cps += (ch & 0xC0) != 0x80;
    if (cps < w) s += std::string(w - cps, ' ');
    return s + " ";
  };
  int last_light = -2;
  for (const ExplainLine& l : e.lines) {
    if (l.light != last_light && l.light >= 0) o << "\nlight " << l.light << ":\n";
    if (l.light < 0 && last_light >= 0) o << "\n";
    last_light = l.light;
    o << "  " << pad(l.symbol, 16) << pad(vecText(l.value.data(), int(l.value.size()), 9), 46) << l.cite;
    if (!l.note.empty()) o << "  [" << l.note << "]";
    o << "\n";
  }
  o << "\nterms at this pixel (R, G, B, A), reference and evaluators; |Δ| = max over RGB, tolerance = the case's\n";
  for (size_t t = 0; t < e.terms.size(); ++t) {
    const bool sum = e.terms[t].kind == TermKind::Sum;
    const int nc = sum ? 4 : 3;
    o << "  " << e.terms[t].label();
    if (e.ambiguous[t]) o << "  (sample excluded here: " << exclusionReason(e.ambiguous[t]) << ")";
    o << "\n";
    o << "    " << pad("reference", 24) << vecText(e.reference[t].data(), nc, 9) << "  tolerance "
      << num(std::max({e.tolerance[t][0], e.tolerance[t][1], e.tolerance[t][2]}), 3) << "\n";
    for (const EvaluatorAtPixel& ep : e.evaluators) {
      o << "    " << pad(ep.id, 24);
      if (ep.status != "rendered") {
        o << ep.status << ": " << ep.reason << "\n";
        continue;
      }
      const auto& val = ep.terms[t];
      double d = 0, over = 0;
      for (int c = 0; c < 3; ++c) {
        const double dc = std::abs(val[size_t(c)] - e.reference[t][size_t(c)]);
        d = std::isnan(dc) ? NAN : std::max(d, dc);
        if (e.tolerance[t][size_t(c)] > 0) over = std::max(over, dc / e.tolerance[t][size_t(c)]);
        else if (dc > 0) over = INFINITY;
      }
      o << vecText(val.data(), nc, 9) << "  |Δ| " << num(d, 3)
        << (std::isnan(d) ? "  NaN" : over <= 1 ? "  within tolerance" : "  OVER tolerance") << "\n";
    }
  }
  return o.str();
}

nlohmann::json explanationJson(const Explanation& e) {
  using nlohmann::json;
  auto arr = [](const auto& a, size_t n) {
    json j = json::array();
    for (size_t k = 0; k < n; ++k) j.push_back(std::isfinite(double(a[k])) ? json(double(a[k])) : json(nullptr));
    return j;
  };
  json j;
  j["scene"] = e.scene_name;
  j["scene_path"] = e.scene_path;
  j["model"] = e.model;
  j["x"] = e.x;
  j["y"] = e.y;
  j["pixel_convention"] = kPixelConvention;
  j["sample"] = e.sample;
  j["front_facing"] = e.front_facing;
  j["lines"] = json::array();
  for (const ExplainLine& l : e.lines)
    j["lines"].push_back({{"key", l.key}, {"symbol", l.symbol}, {"what", l.what}, {"value", arr(l.value, l.value.size())},
                          {"cite", l.cite}, {"note", l.note}, {"light", l.light >= 0 ? json(l.light) : json(nullptr)}});
  j["terms"] = json::array();
  for (size_t t = 0; t < e.terms.size(); ++t) {
    json jt{{"label", e.terms[t].label()}, {"reference", arr(e.reference[t], 4)},
            {"tolerance", arr(e.tolerance[t], 4)}, {"ambiguous", e.ambiguous[t] != 0},
            {"excluded_because", e.ambiguous[t] ? json(exclusionReason(e.ambiguous[t])) : json(nullptr)}};
    jt["evaluators"] = json::object();
    for (const EvaluatorAtPixel& ep : e.evaluators)
      if (ep.status == "rendered") jt["evaluators"][ep.id] = arr(ep.terms[t], 4);
    j["terms"].push_back(jt);
  }
  j["evaluators"] = json::array();
  for (const EvaluatorAtPixel& ep : e.evaluators)
    j["evaluators"].push_back({{"id", ep.id}, {"status", ep.status}, {"reason", ep.reason}});
  return j;
}

}  // namespace glp::teach
