// Each exclusion rule of the tolerance model (AmbiguityBits, tolerance.hpp) against a
// planted bug that acts only on the samples the rule looks at: the bug must be caught
// wherever the spec decides the term's value whatever the float rounding, and may go
// uncaught only where the value is truly undecidable in float.
//
// The samples are placed by hand in eye space (identity modelview, lights given in eye
// space), so each one sits exactly on the hazard it is meant to test.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "judge/compare.hpp"
#include "judge/mesh_compare.hpp"
#include "reference/evaluate_samples.hpp"
#include "core/scene.hpp"
#include "judge/tolerance.hpp"

namespace glp {
namespace {

struct Probe {
  glm::dvec3 pos, nrm;
};

/// A scene (lights in eye space) lit at hand-placed samples, with the reference, its
/// tolerances and an exact float copy of the reference as the "evaluator" output.
struct Rig {
  Scene scene;
  SampleSet s;
  ref::SampleEvaluation<double> ev;
  CaseTolerance tol;
  RenderOutput out;

  Rig(const std::string& lights_and_material, const std::vector<Probe>& probes) {
    const std::string json = R"({"mesh": {"type": "sphere", "level": 1}, "image": {"width": 16, "height": 16},
      "light_space": "eye", )" + lights_and_material + "}";
    scene = parseScene(json, "exclusion_rules.json").front();
    scene.eyeFromObject = glm::dmat4(1.0);
    s.width = s.height = 16;
    s.resize(probes.size());
    for (size_t i = 0; i < probes.size(); ++i) {
      s.px[i] = int32_t(i % 16);
      s.py[i] = int32_t(i / 16);
      for (int k = 0; k < 3; ++k) {
        s.pos_obj[k][i] = float(probes[i].pos[k]);
        s.nrm_obj[k][i] = float(probes[i].nrm[k]);
        s.tri_a_obj[k][i] = s.tri_b_obj[k][i] = s.pos_obj[k][i];
      }
      for (int k = 0; k < 4; ++k) s.color[k][i] = 1;
      s.front_facing[i] = 1;
    }
    ev = ref::evaluateSamples<double>(scene.state, scene.eyeFromObject, s);
    tol = deriveTolerances(scene, s, ev);
    for (const auto& v : ev.values) {
      out.passes.emplace_back();
      for (double x : v) out.passes.back().push_back(static_cast<float>(x));
    }
  }
  size_t term(const std::string& label) const {
    for (size_t t = 0; t < ev.terms.size(); ++t)
      if (ev.terms[t].label() == label) return t;
    ADD_FAILURE() << "no term " << label;
    return 0;
  }
  uint8_t bits(const std::string& label, size_t i) const { return tol.ambiguous[term(label)][i]; }
  /// The planted bug: `label` reads `value` (every channel) at samples `where`.
  void plant(const std::string& label, const std::vector<size_t>& where, float value) {
    for (size_t i : where)
      for (int c = 0; c < 3; ++c) out.passes[term(label)][4 * i + size_t(c)] = value;
  }
  TermComparison result(const std::string& label) const {
    for (const TermComparison& r : compareEvaluator(scene, s, ev, tol, out, "planted"))
      if (r.term.label() == label) return r;
    ADD_FAILURE() << "no comparison for " << label;
    return {};
  }
};

const glm::dvec3 kP(0, 0, -3);  // in front of the eye

// |h| = |VP + (0,0,1)| = 0: a directional light straight from behind the viewer's line.
// With n·VP < 0 decisively, f_i = 0 and the specular term is exactly 0 (GL 2.1
// §2.14.1), whatever ĥ is: a highlight planted there must be caught. With n·VP > 0,
// f_i = 1 and (n·ĥ)^s depends on an undefined direction: the sample is excluded.
TEST(ExclusionRules, ShortHalfVectorHidesNothingWhereTheLightIsBehind) {
  const std::string lm = R"("lights": [{"ambient": [0,0,0], "diffuse": [1,1,1], "specular": [1,1,1],
      "position": [0, 0, -1, 0]}], "material": {"specular": [1,1,1], "shininess": 10})";
  // 0: n faces the viewer (light behind it): decided 0. 1: n faces the light: undecidable.
  Rig rig(lm, {{kP, {0, 0, 1}}, {kP, {0, 0, -1}}});
  EXPECT_EQ(rig.bits("light0.specular", 0), 0) << "f_i = 0 decides the specular term";
  EXPECT_TRUE(rig.bits("light0.specular", 1) & kHalfVectorShort);
  EXPECT_NE(ambiguityReason(kHalfVectorShort).find("|h|"), std::string::npos);
  rig.plant("light0.specular", {0, 1}, 0.5f);
  const TermComparison r = rig.result("light0.specular");
  EXPECT_EQ(r.status, Outcome::Fail) << "the highlight where the light is behind is caught";
  EXPECT_EQ(r.over, 3u) << "sample 0's three channels, not sample 1's";
  EXPECT_EQ(r.ambiguous + r.undefined, 1u) << "sample 1: excluded (the reference itself has no ĥ at |h| = 0)";
  EXPECT_EQ(r.worst.sample, 0u);
}

// The same light a little off the line (|h| = 0.006, above the rule's threshold of
// 2^-8): caught as before, with no sample excluded.
TEST(ExclusionRules, HalfVectorAboveTheThresholdIsJudged) {
  const double a = 0.006;
  const std::string lm = R"("lights": [{"ambient": [0,0,0], "diffuse": [1,1,1], "specular": [1,1,1],
      "position": [)" + std::to_string(std::sin(a)) + ", 0, " + std::to_string(-std::cos(a)) +
                         R"(, 0]}], "material": {"specular": [1,1,1], "shininess": 10})";
  Rig rig(lm, {{kP, {0, 0, 1}}});
  EXPECT_EQ(rig.bits("light0.specular", 0), 0);
  rig.plant("light0.specular", {0}, 0.5f);
  EXPECT_EQ(rig.result("light0.specular").status, Outcome::Fail);
}

// n·VP = 0 exactly (the specular switch f_i): with n·ĥ decisively < 0 and s > 0 the term
// is 0 on both sides of the switch (decided); with n·ĥ > 0 it is 0 or (n·ĥ)^s
// (undecidable). The diffuse term is continuous there and never excluded.
TEST(ExclusionRules, SpecularStepHidesNothingWhereBothSidesAreZero) {
  const std::string lm = R"("lights": [{"ambient": [0,0,0], "diffuse": [1,1,1], "specular": [1,1,1],
      "position": [1, 0, 0, 0]}], "material": {"specular": [1,1,1], "shininess": 10})";
  // 0: n = (0,0,-1): h ∝ (1,0,1), n·ĥ = −0.71. 1: n = (2^-30, 0, 1): n·ĥ = +0.71 and
  // n·VP = 2^-30, within the dot's float error of 0 (not exactly 0: n_x·VP_x ≠ 0).
  Rig rig(lm, {{kP, {0, 0, -1}}, {kP, {0x1p-30, 0, 1}}});
  EXPECT_EQ(rig.bits("light0.specular", 0), 0);
  EXPECT_TRUE(rig.bits("light0.specular", 1) & kNearSpecularStep);
  EXPECT_EQ(rig.bits("light0.diffuse", 1), 0);
  rig.plant("light0.specular", {0, 1}, 0.25f);
  const TermComparison r = rig.result("light0.specular");
  EXPECT_EQ(r.status, Outcome::Fail);
  EXPECT_EQ(r.over, 3u);
  EXPECT_EQ(r.worst.sample, 0u);
  rig.plant("light0.diffuse", {1}, 0.25f);
  EXPECT_EQ(rig.result("light0.diffuse").status, Outcome::Fail) << "diffuse is judged at n·VP = 0";
}

// n·VP = 0 exactly in every float implementation (docs/tolerance.md, "Exactly decided
// samples"): VP = (1, 0, 0) under the identity modelview and a normal with n_x = 0; each
// product n_j·VP_j has a factor that is exactly 0, so the dot's error bound
// ∝ Σ|n_j·VP_j| is 0 and f_i = 0 for everyone. The specular term and the Sum are judged
// there, and a shader that takes f_i = 1 fails. A normal with n_x = 2^-30 is only near
// the step (n_x·VP_x ≠ 0) and stays excluded.
TEST(ExclusionRules, AnExactlyZeroNDotVPIsJudged) {
  const std::string lm = R"("lights": [{"ambient": [0,0,0], "diffuse": [1,1,1], "specular": [1,1,1],
      "position": [1, 0, 0, 0]}], "material": {"specular": [1,1,1], "shininess": 10})";
  Rig rig(lm, {{kP, {0, 0, 1}}, {kP, {0, 0.6, 0.8}}, {kP, {0x1p-30, 0, 1}}});
  for (size_t i : {0u, 1u}) {
    EXPECT_EQ(rig.ev.n_dot_vp[0][i], 0.0) << i;
    EXPECT_EQ(rig.bits("light0.specular", i), 0) << i;
    EXPECT_EQ(rig.bits("sum", i), 0) << i;
  }
  EXPECT_TRUE(rig.bits("light0.specular", 2) & kNearSpecularStep);
  // Sample 0: ĥ = (1, 0, 1)/√2, n·ĥ = 1/√2, so f_i = 1 would give (1/√2)^10 = 1/32.
  rig.plant("light0.specular", {0}, 1.0f / 32);
  rig.plant("light0.specular", {2}, 0.25f);
  const TermComparison r = rig.result("light0.specular");
  EXPECT_EQ(r.status, Outcome::Fail);
  EXPECT_EQ(r.over, 3u) << "sample 0's three channels; sample 2 is excluded";
  EXPECT_EQ(r.worst.sample, 0u);
}

// Orthogonal in exact arithmetic is not enough: the normal and the light both turned by
// 30° about y (n = (sin, 0, cos), VP = (cos, 0, −sin)) give n·VP = 0 exactly, but every
// product is non-zero and rounds in float, so the sample stays near the step. The rule
// asks for the zeros themselves, under an axis-permuting modelview: an axis permutation
// with signs (x → y, y → −z, z → x) keeps them.
TEST(ExclusionRules, ExactZeroIsClaimedOnlyWhereEveryProductHasAZeroFactor) {
  const std::string lm = R"("lights": [{"ambient": [0,0,0], "diffuse": [1,1,1], "specular": [1,1,1],
      "position": [1, 0, 0, 0]}], "material": {"specular": [1,1,1], "shininess": 10})";
  Rig rig(lm, {{kP, {0, 0, 1}}, {kP, {0, 1, 0}}});
  const double c = std::cos(glm::radians(30.0)), s = std::sin(glm::radians(30.0));
  const glm::dmat4 turn(glm::dvec4(c, 0, -s, 0), glm::dvec4(0, 1, 0, 0), glm::dvec4(s, 0, c, 0), glm::dvec4(0, 0, 0, 1));
  auto relight = [&](const glm::dmat4& m) {
    rig.scene.eyeFromObject = m;
    rig.scene.state.eyeFromLight = m;
    rig.ev = ref::evaluateSamples<double>(rig.scene.state, rig.scene.eyeFromObject, rig.s);
    rig.tol = deriveTolerances(rig.scene, rig.s, rig.ev);
  };
  relight(turn);
  EXPECT_LT(std::abs(rig.ev.n_dot_vp[0][0]), 1e-15);
  EXPECT_TRUE(rig.bits("light0.specular", 0) & kNearSpecularStep);
  // x → y, y → −z, z → x (orthogonal: the normals go by the same permutation): VP =
  // (0, 1, 0), n_eye = (1, 0, 0) for sample 0 and (0, 0, −1) for sample 1.
  relight(glm::dmat4(glm::dvec4(0, 1, 0, 0), glm::dvec4(0, 0, -1, 0), glm::dvec4(1, 0, 0, 0), glm::dvec4(0, 0, 0, 1)));
  for (size_t i : {0u, 1u}) {
    EXPECT_EQ(rig.ev.n_dot_vp[0][i], 0.0) << i;
    EXPECT_EQ(rig.bits("light0.specular", i), 0) << i;
  }
}

// The spot cone's edge (−VP·ŝ = cos cutoff): every term of the light is 0 outside and
// its value inside. Where the light is decisively behind the surface, diffuse and
// specular are 0 on both sides (decided); the ambient term is not (excluded).
TEST(ExclusionRules, ConeEdgeHidesNothingWhereTheTermIsZeroOnBothSides) {
  // Light at the origin, spot axis along −z rotated by 30° about y, cutoff 30°: the
  // sample at (0,0,−3) lies on the edge.
  const std::string lm = R"("lights": [{"ambient": [0.5,0.5,0.5], "diffuse": [1,1,1], "specular": [1,1,1],
      "position": [0, 0, 0, 1], "spot_direction": [0.5, 0, -0.8660254037844386], "spot_cutoff": 30}],
      "material": {"ambient": [1,1,1], "specular": [1,1,1], "shininess": 10})";
  // 0: n = (0,0,−1), away from the light (n·VP = −1): decided for diffuse and specular.
  // 1: n = (0,0,1), towards it: undecidable.
  Rig rig(lm, {{kP, {0, 0, -1}}, {kP, {0, 0, 1}}});
  for (const char* t : {"light0.diffuse", "light0.specular"}) {
    EXPECT_EQ(rig.bits(t, 0), 0) << t;
    EXPECT_TRUE(rig.bits(t, 1) & kNearSpotCutoff) << t;
    rig.plant(t, {0, 1}, 0.25f);
    const TermComparison r = rig.result(t);
    EXPECT_EQ(r.status, Outcome::Fail) << t;
    EXPECT_EQ(r.over, 3u) << t;
    EXPECT_EQ(r.ambiguous, 1u) << t;
  }
  EXPECT_TRUE(rig.bits("light0.ambient", 0) & kNearSpotCutoff) << "ambient is 0 or a·spot: undecidable";
  EXPECT_TRUE(rig.bits("light0.ambient", 1) & kNearSpotCutoff);
}

// A positional light on the vertex (d = 1e-4 against coordinates of 3: P − V cancels
// 60,000-fold): VP's direction is ill-defined in float, so n·VP, n·ĥ and the spot cosine
// are; the ambient term of a light without cone and attenuation needs none of them
// (decided), diffuse and specular do (excluded).
TEST(ExclusionRules, LightOnTheVertexHidesNothingFromTheAmbientTerm) {
  const std::string lm = R"("lights": [{"ambient": [0.5,0.5,0.5], "diffuse": [1,1,1], "specular": [1,1,1],
      "position": [0, 0.0001, -3, 1]}], "material": {"ambient": [1,1,1], "specular": [1,1,1], "shininess": 10})";
  Rig rig(lm, {{kP, {0, 0, 1}}});
  EXPECT_EQ(rig.bits("light0.ambient", 0), 0);
  EXPECT_TRUE(rig.bits("light0.diffuse", 0) & kLightOnVertex);
  EXPECT_NE(ambiguityReason(kLightOnVertex).find("|VP|"), std::string::npos);
  rig.plant("light0.ambient", {0}, 0.25f);
  EXPECT_EQ(rig.result("light0.ambient").status, Outcome::Fail);
  rig.plant("light0.diffuse", {0}, 0.25f);
  const TermComparison d = rig.result("light0.diffuse");
  EXPECT_EQ(d.status, Outcome::Pass) << "undefined direction: either value is legal";
  EXPECT_EQ(d.ambiguous, 1u);
}

// A zero normal: without GL_NORMALIZE the dot products are exactly 0 and the ambient
// term does not use n, so both are decided; with it the direction is undefined.
TEST(ExclusionRules, ZeroNormalHidesNothingFromTermsThatDoNotNeedItsDirection) {
  const std::string lights = R"("lights": [{"ambient": [0.5,0.5,0.5], "diffuse": [1,1,1], "specular": [1,1,1],
      "position": [0, 1, 0, 0]}], "material": {"ambient": [1,1,1], "specular": [1,1,1], "shininess": 10})";
  {
    Rig rig(lights, {{kP, {0, 0, 0}}});
    EXPECT_EQ(rig.bits("light0.ambient", 0), 0);
    EXPECT_EQ(rig.bits("light0.diffuse", 0), 0);
    rig.plant("light0.ambient", {0}, 0.1f);
    rig.plant("light0.diffuse", {0}, 0.1f);
    EXPECT_EQ(rig.result("light0.ambient").status, Outcome::Fail);
    EXPECT_EQ(rig.result("light0.diffuse").status, Outcome::Fail);
  }
  {
    // With GL_NORMALIZE a tiny normal (|n|² underflows in float) has no float direction;
    // the ambient pass still evaluates diffuse and specular with zeroed colours, and
    // 0·NaN is unspecified there, so every term of the light is excluded.
    Rig rig(lights + R"(, "normalize": true)", {{kP, {0, 0, 1e-35}}});
    EXPECT_TRUE(rig.bits("light0.diffuse", 0) & kZeroNormal);
    EXPECT_TRUE(rig.bits("light0.ambient", 0) & kZeroNormal);
    rig.plant("light0.diffuse", {0}, 0.1f);
    EXPECT_EQ(rig.result("light0.diffuse").status, Outcome::Pass);
  }
}

// A cutoff-180 light has no cone edge: a spot direction pointing away changes nothing.
TEST(ExclusionRules, NoConeNoEdge) {
  const std::string lm = R"("lights": [{"ambient": [0.5,0.5,0.5], "diffuse": [1,1,1], "specular": [1,1,1],
      "position": [0, 0, 0, 1], "spot_direction": [0.5, 0, -0.8660254037844386]}],
      "material": {"ambient": [1,1,1], "specular": [1,1,1], "shininess": 10})";
  Rig rig(lm, {{kP, {0, 0, 1}}});
  for (const char* t : {"light0.ambient", "light0.diffuse", "light0.specular", "sum"}) {
    EXPECT_EQ(rig.bits(t, 0), 0) << t;
    rig.plant(t, {0}, 0.01f);
    EXPECT_EQ(rig.result(t).status, Outcome::Fail) << t;
  }
}

// The Sum is excluded only where one of its terms is: a decided specular term leaves the
// Sum judged.
TEST(ExclusionRules, SumIsExcludedOnlyWhereATermIs) {
  const std::string lm = R"("lights": [{"ambient": [0,0,0], "diffuse": [1,1,1], "specular": [1,1,1],
      "position": [0, 0, -1, 0]}], "material": {"specular": [1,1,1], "shininess": 10})";
  Rig rig(lm, {{kP, {0, 0, 1}}, {kP, {0, 0, -1}}});
  EXPECT_EQ(rig.bits("sum", 0), 0);
  EXPECT_NE(rig.bits("sum", 1), 0);
  rig.plant("sum", {0, 1}, 0.9f);
  const TermComparison r = rig.result("sum");
  EXPECT_EQ(r.status, Outcome::Fail);
  EXPECT_EQ(r.worst.sample, 0u);
}

// kFloatRange: where a colour-independent factor of an enabled light exceeds FLT_MAX the
// float result is unspecified (GL 2.1 §2.1.1), NaN included, in every pass (an
// implementation may evaluate the zero-colour light: 0·Inf); elsewhere a NaN fails.
std::string rangeLights(const char* k0) {
  return std::string(R"("lights": [
      {"ambient": [0,0,0], "diffuse": [0,0,0], "specular": [0,0,0], "position": [0, 0, 0, 1],
       "constant_attenuation": )") + k0 + R"(},
      {"ambient": [0,0,0], "diffuse": [1,1,1], "specular": [0,0,0], "position": [0, 1, 0, 0]}],
      "material": {"specular": [1,1,1], "shininess": 10})";
}

TEST(ExclusionRules, FloatRangeAllowsNonNumbersOnlyWhereAFactorOverflows) {
  Rig over(rangeLights("1e-40"), {{kP, {0, 0, 1}}});  // attenuation 1e40 > FLT_MAX
  EXPECT_TRUE(over.bits("light1.diffuse", 0) & kFloatRange);
  over.plant("light1.diffuse", {0}, NAN);
  EXPECT_EQ(over.result("light1.diffuse").status, Outcome::Pass);
  Rig in(rangeLights("1e-30"), {{kP, {0, 0, 1}}});  // 1e30 is a float
  EXPECT_EQ(in.bits("light1.diffuse", 0), 0);
  in.plant("light1.diffuse", {0}, NAN);
  const TermComparison r = in.result("light1.diffuse");
  EXPECT_EQ(r.status, Outcome::Fail);
  EXPECT_EQ(r.nan_count, 3u);
}

}  // namespace
}  // namespace glp

namespace glp {
namespace {

/// A mesh-mode output equal to the per-pixel reference, covering what it covers.
MeshRenderOutput exactMeshOutput(const MeshReference& ref) {
  MeshRenderOutput out;
  out.width = ref.width;
  out.height = ref.height;
  out.per_fragment = true;
  const size_t npx = size_t(ref.width) * size_t(ref.height);
  out.coverage.assign(npx, 0);
  for (size_t p = 0; p < npx; ++p) out.coverage[p] = ref.sample_of_pixel[p] >= 0;
  for (size_t t = 0; t < ref.terms.size(); ++t) {
    out.passes.emplace_back(4 * npx, 0.0f);
    for (size_t i = 0; i < ref.pixels.size(); ++i) {
      const size_t p = size_t(ref.pixels.py[i]) * size_t(ref.width) + size_t(ref.pixels.px[i]);
      for (int c = 0; c < 4; ++c) out.passes[t][4 * p + size_t(c)] = float(ref.per_pixel.values[t][4 * i + size_t(c)]);
    }
  }
  return out;
}

size_t termIndex(const MeshReference& ref, const std::string& label) {
  for (size_t t = 0; t < ref.terms.size(); ++t)
    if (ref.terms[t].label() == label) return t;
  ADD_FAILURE() << "no term " << label;
  return 0;
}

Scene meshScene() {
  return parseScene(R"({"mesh": {"type": "sphere", "level": 4}, "image": {"width": 384, "height": 384},
    "lights": [{"ambient": [0.2,0.2,0.2], "diffuse": [1,1,1], "specular": [0,0,0], "position": [1, 1, 2, 0]}],
    "material": {"emission": [0.1, 0.2, 0.3, 1], "diffuse": [0.6, 0.5, 0.4, 1], "specular": [0,0,0,1]}})",
                    "mesh_rules.json")
      .front();
}

// Near an edge GL may show another triangle; a term with one value over the mesh
// (emission, here) is the same on every triangle, so a bug there is caught; a term that
// varies (diffuse) is legitimately undecidable there.
TEST(ExclusionRulesMesh, NearEdgeHidesNothingFromATermConstantOverTheMesh) {
  const MeshReference ref = buildMeshReference(meshScene());
  std::vector<size_t> edge;
  for (size_t i = 0; i < ref.pixels.size(); ++i)
    if (ref.near_edge[i]) edge.push_back(i);
  ASSERT_GT(edge.size(), 0u) << "some silhouette pixels have their centre within 1/256 px of an edge";
  const size_t te = termIndex(ref, "emission"), td = termIndex(ref, "light0.diffuse");
  for (size_t i : edge) {
    EXPECT_FALSE(ref.amb_per_pixel[te][i] & kMeshNearEdge) << "emission is one value everywhere";
    EXPECT_TRUE(ref.amb_per_pixel[td][i] & kMeshNearEdge);
  }
  MeshRenderOutput out = exactMeshOutput(ref);
  for (size_t i : edge) {
    const size_t p = size_t(ref.pixels.py[i]) * size_t(ref.width) + size_t(ref.pixels.px[i]);
    out.passes[te][4 * p] += 0.25f;
    out.passes[td][4 * p] += 0.25f;
  }
  const MeshComparison mc = compareMesh(ref, out, "planted");
  ASSERT_EQ(mc.terms.size(), ref.terms.size());
  EXPECT_EQ(mc.terms[te].status, Outcome::Fail) << "a wrong emission on the silhouette is caught";
  EXPECT_EQ(mc.terms[te].judged_error.over, edge.size());
  EXPECT_EQ(mc.terms[td].status, Outcome::Pass) << "diffuse near an edge: another triangle is legal";
  EXPECT_GE(mc.terms[td].ambiguous_edge, edge.size());
}

// A NaN on an excluded pixel is caught: either triangle, or either side of a step, is a number.
TEST(ExclusionRulesMesh, NonNumbersOnExcludedPixelsFail) {
  const MeshReference ref = buildMeshReference(meshScene());
  const size_t td = termIndex(ref, "light0.diffuse");
  MeshRenderOutput out = exactMeshOutput(ref);
  size_t planted = 0;
  for (size_t i = 0; i < ref.pixels.size() && planted < 3; ++i)
    if (ref.amb_per_pixel[td][i]) {
      const size_t p = size_t(ref.pixels.py[i]) * size_t(ref.width) + size_t(ref.pixels.px[i]);
      out.passes[td][4 * p + 1] = NAN;
      ++planted;
    }
  ASSERT_EQ(planted, 3u);
  const MeshComparison mc = compareMesh(ref, out, "planted");
  EXPECT_EQ(mc.terms[td].status, Outcome::Fail);
  EXPECT_EQ(mc.terms[td].judged_error.nan_count, 3u);
}

// Coverage: a missing pixel whose coverage changes under a 1/256-px move of the sample
// point is undecidable (fill rules, snapped vertices; test_mesh_mode.cpp); one whose
// coverage does not change is a bug.
TEST(ExclusionRulesMesh, CoverageDifferencesFailAwayFromEdges) {
  const MeshReference ref = buildMeshReference(meshScene());
  size_t interior_px = SIZE_MAX;
  for (size_t p = 0; p < ref.sample_of_pixel.size(); ++p) {
    if (ref.sample_of_pixel[p] < 0) continue;
    if (!ref.coverage_ambiguous[p] && !ref.near_edge[size_t(ref.sample_of_pixel[p])] && interior_px == SIZE_MAX)
      interior_px = p;
  }
  ASSERT_NE(interior_px, SIZE_MAX);
  MeshRenderOutput out = exactMeshOutput(ref);
  out.coverage[interior_px] = 0;
  const MeshComparison mc = compareMesh(ref, out, "planted");
  EXPECT_EQ(mc.coverage_status, Outcome::Fail);
  EXPECT_EQ(mc.unexplained, 1u);
}

}  // namespace
}  // namespace glp
