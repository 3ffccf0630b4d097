// `glparity explain`: every line of the equation at a sample, checked against values
// worked out here from the scene (independently of reference/lighting_impl.hpp) and
// against the per-term reference of evaluateSamples, for several scenes.
#include <array>
#include <cmath>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/errors.hpp"
#include "reference/evaluate_samples.hpp"
#include "judge/mesh_compare.hpp"
#include "tools/teach/teach_common.hpp"
#include "tools/teach/teach_explain.hpp"
#include "judge/tolerance.hpp"

namespace glp::teach {
namespace {

using glm::dvec3;
using glm::dvec4;

std::string testScene(const std::string& name) { return std::string(GLP_TEST_DIR) + "/scenes/" + name; }

struct Loaded {
  Scene scene;
  SampleSet samples;
  ref::SampleEvaluation<double> ev;
};

Loaded load(const std::string& path, size_t variant = 0) {
  Loaded l;
  l.scene = loadSceneFile(path).at(variant);
  l.samples = rasterizeSamples(l.scene.mesh, l.scene.eyeFromObject, l.scene.clipFromEye, l.scene.width, l.scene.height);
  l.ev = ref::evaluateSamples<double>(l.scene.state, l.scene.eyeFromObject, l.samples);
  return l;
}

void expectNear(const ExplainLine* line, const std::vector<double>& want, const std::string& what) {
  ASSERT_NE(line, nullptr) << what << ": no such line";
  ASSERT_EQ(line->value.size(), want.size()) << what;
  for (size_t k = 0; k < want.size(); ++k)
    EXPECT_NEAR(line->value[k], want[k], 1e-12 * std::max(1.0, std::abs(want[k]))) << what << "[" << k << "]";
  EXPECT_FALSE(line->cite.empty()) << what;
}
std::vector<double> v3(const dvec3& a) { return {a.x, a.y, a.z}; }
std::vector<double> termRgb(const Loaded& l, TermKind kind, int light, size_t i) {
  for (size_t t = 0; t < l.ev.terms.size(); ++t)
    if (l.ev.terms[t].kind == kind && l.ev.terms[t].light == light)
      return {l.ev.values[t][4 * i], l.ev.values[t][4 * i + 1], l.ev.values[t][4 * i + 2]};
  return {0, 0, 0};  // not an active term: zero
}

/// Checks every line of the explanation of sample i against independent arithmetic.
void checkSample(const Loaded& l, size_t i) {
  SCOPED_TRACE(l.scene.name + " sample " + std::to_string(i));
  const Explanation e = explainSample(l.scene, l.samples, i);
  const LightingState& s = l.scene.state;
  EXPECT_EQ(e.x, l.samples.px[i]);
  EXPECT_EQ(e.y, l.samples.py[i]);
  const dvec3 pos(l.samples.pos_obj[0][i], l.samples.pos_obj[1][i], l.samples.pos_obj[2][i]);
  const dvec3 nrm(l.samples.nrm_obj[0][i], l.samples.nrm_obj[1][i], l.samples.nrm_obj[2][i]);
  const dvec4 col(l.samples.color[0][i], l.samples.color[1][i], l.samples.color[2][i], l.samples.color[3][i]);

  // Eye-space position and normal (GL 2.1 §2.11, §2.11.3).
  const dvec4 ve4 = l.scene.eyeFromObject * dvec4(pos, 1);
  const dvec3 V = dvec3(ve4) / ve4.w;
  expectNear(e.line("position_eye"), v3(V), "V_e");
  dvec3 n = glm::transpose(glm::inverse(glm::dmat3(l.scene.eyeFromObject))) * nrm;
  if (s.normalize) n = glm::normalize(n);
  const bool back = s.model.two_side && !l.samples.front_facing[i];
  if (back) n = -n;
  if (!s.rescale_normal) expectNear(e.line("normal_eye"), v3(n), "n");
  else n = dvec3(e.line("normal_eye")->value[0], e.line("normal_eye")->value[1], e.line("normal_eye")->value[2]);
  const dvec3 vpe = s.model.local_viewer ? glm::normalize(-V) : dvec3(0, 0, 1);
  expectNear(e.line("vp_e"), v3(vpe), "VP_e");

  // Material after colour material (§2.14.3).
  const Material& m = back ? s.back : s.front;
  const bool cm = s.color_material.enabled && (back ? faceHasBack(s.color_material.face) : faceHasFront(s.color_material.face));
  const ColorMaterialMode mode = s.color_material.mode;
  auto tracked = [&](ColorMaterialMode p) {
    return cm && (mode == p || (mode == ColorMaterialMode::AmbientAndDiffuse &&
                                (p == ColorMaterialMode::Ambient || p == ColorMaterialMode::Diffuse)));
  };
  const dvec3 a_cm = tracked(ColorMaterialMode::Ambient) ? dvec3(col) : dvec3(m.ambient);
  const dvec3 d_cm = tracked(ColorMaterialMode::Diffuse) ? dvec3(col) : dvec3(m.diffuse);
  const dvec3 s_cm = tracked(ColorMaterialMode::Specular) ? dvec3(col) : dvec3(m.specular);
  expectNear(e.line("material.diffuse"), {d_cm.x, d_cm.y, d_cm.z, tracked(ColorMaterialMode::Diffuse) ? col.w : m.diffuse.w},
             "d_cm");
  expectNear(e.line("material.shininess"), {m.shininess}, "s_rm");

  // e_cm and a_cm a_cs: the lines equal the reference's per-term values.
  expectNear(e.line("emission"), termRgb(l, TermKind::Emission, -1, i), "emission");
  expectNear(e.line("scene_ambient"), termRgb(l, TermKind::SceneAmbient, -1, i), "scene ambient");
  const std::vector<double> sa = termRgb(l, TermKind::SceneAmbient, -1, i);
  if (sa != std::vector<double>{0, 0, 0}) {
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(sa[size_t(c)], a_cm[c] * s.model.ambient[c], 1e-12);
  }

  dvec3 pri = e.line("emission") ? dvec3(e.line("emission")->value[0], e.line("emission")->value[1], e.line("emission")->value[2]) : dvec3(0);
  pri += dvec3(sa[0], sa[1], sa[2]);
  dvec3 sec(0);
  int lights_seen = 0;
  for (int li = 0; li < kMaxLights; ++li) {
    const Light& L = s.lights[size_t(li)];
    const std::string p = "light" + std::to_string(li) + ".";
    if (!L.enabled || !e.line(p + "vp")) continue;
    ++lights_seen;
    SCOPED_TRACE("light " + std::to_string(li));
    const dvec4 P = s.eyeFromLight * L.position;
    expectNear(e.line(p + "position_eye"), {P.x, P.y, P.z, P.w}, "P_i");
    dvec3 vp;
    double d = 0;
    if (P.w == 0) {
      vp = glm::normalize(dvec3(P));
      EXPECT_EQ(e.line(p + "d"), nullptr) << "a directional light has no distance line";
    } else {
      const dvec3 to = dvec3(P) / P.w - V;
      d = glm::length(to);
      vp = to / d;
      expectNear(e.line(p + "d"), {d}, "d");
    }
    expectNear(e.line(p + "vp"), v3(vp), "VP_i");
    const double ndvp = glm::dot(n, vp);
    expectNear(e.line(p + "n_dot_vp"), {ndvp}, "n.VP");
    double x;  // n·ĥ or R·VP_e
    if (s.specular_model == SpecularModel::Phong) {
      const dvec3 R = 2 * ndvp * n - vp;
      expectNear(e.line(p + "r"), v3(R), "R");
      x = glm::dot(R, vpe);
    } else {
      const dvec3 h = glm::normalize(vp + vpe);
      expectNear(e.line(p + "h"), v3(h), "h");
      x = glm::dot(n, h);
    }
    expectNear(e.line(p + "n_dot_h"), {x}, "n.h");
    const double f = ndvp > 0 ? 1 : 0;
    expectNear(e.line(p + "f"), {f}, "f");
    const double att = P.w == 0 ? 1 : 1 / (L.constant_attenuation + L.linear_attenuation * d + L.quadratic_attenuation * d * d);
    expectNear(e.line(p + "attenuation"), {att}, "att");
    double spot = 1;
    if (L.spot_cutoff != 180) {
      const dvec3 sd = glm::normalize(glm::dmat3(s.eyeFromLight) * L.spot_direction);
      const double c = glm::dot(-vp, sd);
      expectNear(e.line(p + "spot_cos"), {c}, "-VP.s");
      spot = c >= std::cos(L.spot_cutoff * M_PI / 180) ? std::pow(std::max(c, 0.0), L.spot_exponent) : 0;
    }
    expectNear(e.line(p + "spot"), {spot}, "spot");
    const double sf = f * std::pow(std::max(x, 0.0), m.shininess);
    expectNear(e.line(p + "spec_factor"), {sf}, "f (n.h)^s");
    // The three terms: the formula from the numbers above, and the reference's term values.
    dvec3 amb = att * spot * a_cm * dvec3(L.ambient), dif = att * spot * std::max(ndvp, 0.0) * d_cm * dvec3(L.diffuse),
          spe = att * spot * sf * s_cm * dvec3(L.specular);
    const std::vector<double> ra = termRgb(l, TermKind::Ambient, li, i), rd = termRgb(l, TermKind::Diffuse, li, i),
                              rs = termRgb(l, TermKind::Specular, li, i);
    // A term the scene does not have (zero colours) is zero in both.
    if (ra == std::vector<double>{0, 0, 0}) amb = dvec3(0);
    if (rd == std::vector<double>{0, 0, 0}) dif = dvec3(0);
    if (rs == std::vector<double>{0, 0, 0}) spe = dvec3(0);
    expectNear(e.line(p + "ambient"), v3(amb), "ambient term (formula)");
    expectNear(e.line(p + "ambient"), ra, "ambient term (reference)");
    expectNear(e.line(p + "diffuse"), v3(dif), "diffuse term (formula)");
    expectNear(e.line(p + "diffuse"), rd, "diffuse term (reference)");
    expectNear(e.line(p + "specular"), v3(spe), "specular term (formula)");
    expectNear(e.line(p + "specular"), rs, "specular term (reference)");
    pri += amb + dif;
    (s.model.separate_specular ? sec : pri) += spe;
  }
  EXPECT_GT(lights_seen, 0);
  const double alpha = tracked(ColorMaterialMode::Diffuse) ? col.w : m.diffuse.w;
  expectNear(e.line("primary"), {pri.x, pri.y, pri.z, alpha}, "c_pri");
  expectNear(e.line("secondary"), v3(sec), "c_sec");
  expectNear(e.line("sum"), {pri.x + sec.x, pri.y + sec.y, pri.z + sec.z, alpha}, "sum");
  const dvec3 clamped = glm::clamp(glm::clamp(pri, 0.0, 1.0) + glm::clamp(sec, 0.0, 1.0), 0.0, 1.0);
  const std::vector<double> want_color = s.clamp_color ? std::vector<double>{clamped.x, clamped.y, clamped.z, std::clamp(alpha, 0.0, 1.0)}
                                                       : std::vector<double>{pri.x + sec.x, pri.y + sec.y, pri.z + sec.z, alpha};
  expectNear(e.line("color"), want_color, "clamped result");
  const std::vector<double>& sum_ref = l.ev.values.back();
  expectNear(e.line("color"), {sum_ref[4 * i], sum_ref[4 * i + 1], sum_ref[4 * i + 2], sum_ref[4 * i + 3]}, "Sum (reference)");

  // Every line of the equation proper cites its part of GL 2.1.
  for (const ExplainLine& line : e.lines) {
    if (line.key.rfind("light", 0) == 0 && line.key.find(".r") == std::string::npos &&
        line.key.find("position_eye") == std::string::npos && s.specular_model == SpecularModel::Blinn) {
      EXPECT_NE(line.cite.find("§2.14.1"), std::string::npos) << line.key << ": " << line.cite;
    }
  }
  // The terms table holds the reference's values.
  ASSERT_EQ(e.terms.size(), l.ev.terms.size());
  for (size_t t = 0; t < e.terms.size(); ++t)
    for (int c = 0; c < 4; ++c) EXPECT_EQ(e.reference[t][size_t(c)], l.ev.values[t][4 * i + size_t(c)]);
}

class ExplainScene : public testing::TestWithParam<const char*> {};

TEST_P(ExplainScene, EveryLineMatchesTheEquation) {
  const Loaded l = load(testScene(GetParam()));
  ASSERT_GT(l.samples.size(), 8u);
  for (size_t k : {size_t(1), l.samples.size() / 3, l.samples.size() / 2, 2 * l.samples.size() / 3, l.samples.size() - 2})
    checkSample(l, k);
}

INSTANTIATE_TEST_SUITE_P(Scenes, ExplainScene,
                         testing::Values("directional.json", "positional.json", "attenuation_quadratic.json",
                                         "spot_cutoff_15.json", "spot_directional.json", "local_viewer.json",
                                         "two_side_hemisphere.json", "color_material_diffuse.json",
                                         "color_material_ambient_and_diffuse.json", "separate_specular.json",
                                         "eight_lights.json", "normals_normalize_long.json", "phong_model.json",
                                         "colors_unclamped.json", "emission.json", "light_modelview.json"),
                         [](const auto& info) {
                           std::string n = info.param;
                           return n.substr(0, n.find('.'));
                         });

TEST(Explain, DefaultSceneEveryVariant) {
  const std::string path = std::string(GLP_SOURCE_DIR) + "/scenes/default.json";
  for (size_t v = 0; v < 3; ++v) {
    const Loaded l = load(path, v);
    checkSample(l, l.samples.size() / 2);
  }
}

TEST(Explain, SpotSampleInsideTheCone) {
  // A sample whose spot factor is strictly between 0 and 1 exercises spot_i's power.
  const Loaded l = load(testScene("spot_cutoff_15.json"));
  size_t inside = l.samples.size();
  for (size_t i = 0; i < l.samples.size() && inside == l.samples.size(); ++i) {
    const Explanation e = explainSample(l.scene, l.samples, i);
    const double sp = e.line("light0.spot")->value[0];
    if (sp > 0 && sp < 1) inside = i;
  }
  ASSERT_LT(inside, l.samples.size());
  checkSample(l, inside);
}

TEST(Explain, TextNamesEveryPartAndTheEvaluators) {
  const Loaded l = load(testScene("spot_cutoff_15.json"));
  const size_t i = l.samples.size() / 2;
  Explanation e = explainSample(l.scene, l.samples, i);
  EvaluatorAtPixel fake;
  fake.id = "fake-evaluator";
  fake.status = "rendered";
  for (const auto& r : e.reference) fake.terms.push_back(r);
  e.evaluators.push_back(fake);
  e.evaluators.push_back({"absent-evaluator", "unavailable", "no context here", {}});
  const std::string text = formatExplanation(e);
  for (const char* needle : {"V_e", "VP_0", "ĥ_0", "n·VP_0", "n·ĥ_0", "f_0", "att_0", "spot_0", "ambient_0", "diffuse_0",
                             "specular_0", "c_pri", "c_sec", "clamp(c)", "§2.14.1", "§2.11.3", "LOWER-left",
                             "fake-evaluator", "within tolerance", "absent-evaluator", "unavailable: no context here"})
    EXPECT_NE(text.find(needle), std::string::npos) << needle << "\n" << text;
  const nlohmann::json j = explanationJson(e);
  EXPECT_EQ(j["x"], l.samples.px[i]);
  EXPECT_EQ(j["terms"].back()["label"], "sum");
  EXPECT_TRUE(j["terms"][0]["evaluators"].contains("fake-evaluator"));
}

TEST(Explain, PixelWithoutSampleIsAnInputError) {
  const Loaded l = load(testScene("two_side_hemisphere.json"));
  // (0,0) is the lower-left corner: the hemisphere does not reach it.
  try {
    findSample(l.samples, 0, 0, l.scene.name);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no sample at that pixel"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("LOWER-left"), std::string::npos) << e.what();
  }
  EXPECT_THROW(findSample(l.samples, l.samples.width, 3, l.scene.name), InputError);
  EXPECT_EQ(findSample(l.samples, l.samples.px[7], l.samples.py[7], l.scene.name), 7u);
  int x = 0, y = 0;
  parsePixel("12,34", &x, &y);
  EXPECT_EQ(x, 12);
  EXPECT_EQ(y, 34);
  for (const char* bad : {"12", "12,", "a,b", "1,2,3", "1.5,2", ""}) EXPECT_THROW(parsePixel(bad, &x, &y), InputError) << bad;
}

TEST(ExplainExclusion, EachRuleSaysItsOwnReason) {
  const uint8_t rules[] = {kNearSpecularStep, kNearSpotCutoff, kHalfVectorShort, kFloatRange, kLightOnVertex, kZeroNormal};
  std::vector<std::string> seen;
  for (uint8_t bit : rules) {
    const std::string why = exclusionReason(bit);
    EXPECT_EQ(why, ambiguityReason(bit));
    EXPECT_FALSE(why.empty()) << int(bit);
    EXPECT_EQ(why.find("step of the equation"), std::string::npos) << why;
    for (const std::string& other : seen) EXPECT_NE(why, other);  // one reason per rule
    seen.push_back(why);
  }
  const std::string edge = exclusionReason(kMeshNearEdge);
  EXPECT_NE(edge.find("triangle edge"), std::string::npos) << edge;
  EXPECT_NE(edge.find("mesh mode"), std::string::npos) << edge;
  EXPECT_EQ(exclusionReason(kNearSpotCutoff | kMeshNearEdge), ambiguityReason(kNearSpotCutoff) + "; " + edge);
  EXPECT_EQ(exclusionReason(0), "");
}

TEST(ExplainExclusion, TextAndJsonNameTheRuleOfEachTerm) {
  const Loaded l = load(testScene("spot_cutoff_15.json"));
  Explanation e = explainSample(l.scene, l.samples, l.samples.size() / 2);
  ASSERT_GE(e.terms.size(), 3u);
  // Each term excluded by a different rule (the bits are what the comparison would hold).
  e.ambiguous.assign(e.terms.size(), 0);
  e.ambiguous[0] = kNearSpotCutoff;
  e.ambiguous[1] = kHalfVectorShort | kFloatRange;
  e.ambiguous.back() = kMeshNearEdge;
  const std::string text = formatExplanation(e);
  EXPECT_EQ(text.find("step of the equation"), std::string::npos) << text;
  for (size_t t : {size_t(0), size_t(1), e.terms.size() - 1})
    EXPECT_NE(text.find("  " + e.terms[t].label() + "  (sample excluded here: " + exclusionReason(e.ambiguous[t]) + ")\n"),
              std::string::npos)
        << e.terms[t].label() << "\n" << text;
  const nlohmann::json j = explanationJson(e);
  EXPECT_EQ(j["terms"][0]["excluded_because"], ambiguityReason(kNearSpotCutoff));
  EXPECT_TRUE(j["terms"][0]["ambiguous"].get<bool>());
  if (e.terms.size() > 3) {
    EXPECT_TRUE(j["terms"][2]["excluded_because"].is_null());
    EXPECT_FALSE(j["terms"][2]["ambiguous"].get<bool>());
  }
}

TEST(ExplainExclusion, ARealExcludedSampleNamesItsRule) {
  // The first corpus scene of these with an excluded sample (a step, a cone's edge, float range).
  Loaded l;
  CaseTolerance tol;
  size_t at = 0, term = 0;
  bool found = false;
  for (const char* name : {"spot_cutoff_15.json", "spot_cutoff_90.json", "shininess_0.json", "two_side_hemisphere.json",
                           "positional.json", "hazards/float_range_zero_light_rescale.json", "hazards/float_range_spot_underflow.json"}) {
    l = load(testScene(name));
    tol = deriveTolerances(l.scene, l.samples, l.ev);
    for (size_t i = 0; i < l.samples.size() && !found; ++i)
      for (size_t t = 0; t < tol.ambiguous.size() && !found; ++t)
        if (tol.ambiguous[t][i]) {
          at = i;
          term = t;
          found = true;
        }
    if (found) break;
  }
  ASSERT_TRUE(found) << "no excluded sample in the scenes tried";
  const Explanation e = explainSample(l.scene, l.samples, at);
  ASSERT_EQ(e.ambiguous[term], tol.ambiguous[term][at]);
  const std::string text = formatExplanation(e);
  EXPECT_NE(text.find("(sample excluded here: " + ambiguityReason(tol.ambiguous[term][at]) + ")"), std::string::npos)
      << text;
}

}  // namespace
}  // namespace glp::teach
