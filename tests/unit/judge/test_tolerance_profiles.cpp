// The tolerance profiles' numbers worked by hand, the quantization rule of a fixed-point
// read-back (boundary samples ambiguous), and the spec model against the strict one.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/errors.hpp"
#include "core/scene.hpp"
#include "judge/compare.hpp"
#include "judge/tolerance_profile.hpp"
#include "reference/evaluate_samples.hpp"
#include "reference/samples.hpp"

namespace glp {
namespace {

TEST(ToleranceProfiles, ConformEpsilonIsOneStepPlusTwoToTheMinus13) {
  // b = 8: 1/255 + 1/8192 = 0.0039215686 + 0.0001220703.
  EXPECT_DOUBLE_EQ(conformEpsilon(8), 1.0 / 255 + 1.0 / 8192);
  EXPECT_NEAR(conformEpsilon(8), 0.0040436389, 1e-10);
  // b = 5 (RGB565's red and blue): 1/31 + 1/8192.
  EXPECT_NEAR(conformEpsilon(5), 0.03238013, 1e-8);  // 0.03225806 + 0.00012207
  // b = 6 (RGB565's green): 1/63 + 1/8192.
  EXPECT_NEAR(conformEpsilon(6), 0.01599509, 1e-8);  // 0.01587302 + 0.00012207
  EXPECT_DOUBLE_EQ(fixedPointStep(8), 1.0 / 255);
}

TEST(ToleranceProfiles, PiglitToleranceIsOneHundredthOrThreeOverTwoToTheB) {
  EXPECT_DOUBLE_EQ(piglitTolerance(0), 0.01);        // float read-back: the default probe tolerance
  EXPECT_DOUBLE_EQ(piglitTolerance(8), 3.0 / 256);   // 0.01171875 > 0.01
  EXPECT_DOUBLE_EQ(piglitTolerance(5), 3.0 / 32);    // 0.09375
  EXPECT_DOUBLE_EQ(piglitTolerance(10), 0.01);       // 3/1024 = 0.0029 < 0.01: the default stays
  EXPECT_DOUBLE_EQ(piglitTolerance(1), 1.0);         // one bit: piglit does not judge the channel
}

TEST(ToleranceProfiles, QuantizeRoundsToNearestOfTheClampedValue) {
  EXPECT_EQ(quantize(0.0, 8), 0);
  EXPECT_EQ(quantize(1.0, 8), 255);
  EXPECT_EQ(quantize(1.7, 8), 255);     // clamped first
  EXPECT_EQ(quantize(-0.3, 8), 0);
  EXPECT_EQ(quantize(100.49 / 255, 8), 100);
  EXPECT_EQ(quantize(100.51 / 255, 8), 101);
  EXPECT_EQ(quantize(float(37) / 255.0f, 8), 37);  // a read-back byte comes back exactly
}

TEST(ToleranceProfiles, ParsingNamesTheProfilesAndTheNearest) {
  EXPECT_EQ(parseToleranceProfile("strict"), ToleranceProfile::Strict);
  EXPECT_EQ(parseToleranceProfile("spec"), ToleranceProfile::Spec);
  EXPECT_EQ(parseToleranceProfile("conform"), ToleranceProfile::Conform);
  EXPECT_EQ(parseToleranceProfile("piglit"), ToleranceProfile::Piglit);
  for (const std::string& name : toleranceProfileNames()) EXPECT_EQ(profileName(parseToleranceProfile(name)), name);
  try {
    parseToleranceProfile("conformm");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file, "--tolerance");
    EXPECT_EQ(e.where, "conformm");
    EXPECT_NE(e.reason.find("did you mean 'conform'?"), std::string::npos) << e.reason;
    EXPECT_NE(e.reason.find("strict, spec, conform, piglit"), std::string::npos) << e.reason;
  }
}

/// A base tolerance as deriveTolerances leaves it: abs = float_bound = `b` for every
/// channel of two terms (diffuse, sum).
CaseTolerance baseTolerance(double b, size_t samples) {
  CaseTolerance t;
  t.terms.resize(2);
  for (ToleranceInfo& i : t.terms) {
    i.abs = i.float_bound = {b, b, b, b};
    i.derivation = "base";
  }
  t.terms[1].channel_count = 4;
  t.ambiguous.assign(2, std::vector<uint8_t>(samples, 0));
  return t;
}

TEST(ToleranceProfiles, JudgedToleranceOfEachProfileAndReadBack) {
  const double b = 1e-4;
  const CaseTolerance base = baseTolerance(b, 3);
  // Strict and spec on a float read-back: the float bound itself.
  for (ToleranceProfile p : {ToleranceProfile::Strict, ToleranceProfile::Spec}) {
    const CaseTolerance t = judgedTolerance(base, p, 0);
    EXPECT_EQ(t.terms[0].abs, base.terms[0].abs);
    EXPECT_EQ(t.terms[0].rule, ToleranceInfo::Rule::Float);
    EXPECT_EQ(t.terms[0].derivation, "base");
  }
  // Strict on 8 bits: b pushed through the rounding, b + 0.5/255.
  const CaseTolerance s8 = judgedTolerance(base, ToleranceProfile::Strict, 8);
  EXPECT_DOUBLE_EQ(s8.terms[0].abs[0], b + 0.5 / 255);
  EXPECT_EQ(s8.terms[0].rule, ToleranceInfo::Rule::Quantized);
  EXPECT_EQ(s8.terms[0].readback_bits, 8);
  EXPECT_EQ(s8.terms[0].float_bound[0], b);
  EXPECT_EQ(s8.terms[1].abs[3], b + 0.5 / 255);  // the Sum's alpha too
  // Conform: ε at 8 bits on either read-back (a float one judged as 8-bit).
  const CaseTolerance cf = judgedTolerance(base, ToleranceProfile::Conform, 0);
  EXPECT_DOUBLE_EQ(cf.terms[0].abs[0], 1.0 / 255 + 1.0 / 8192);
  EXPECT_EQ(cf.terms[0].rule, ToleranceInfo::Rule::Float);
  EXPECT_EQ(cf.terms[0].profile, "conform");
  const CaseTolerance c8 = judgedTolerance(base, ToleranceProfile::Conform, 8);
  EXPECT_DOUBLE_EQ(c8.terms[0].abs[0], 1.0 / 255 + 1.0 / 8192);
  EXPECT_EQ(c8.terms[0].rule, ToleranceInfo::Rule::ReadbackEpsilon);
  // Piglit: 0.01 on float, 3/256 on 8 bits.
  EXPECT_DOUBLE_EQ(judgedTolerance(base, ToleranceProfile::Piglit, 0).terms[0].abs[0], 0.01);
  EXPECT_DOUBLE_EQ(judgedTolerance(base, ToleranceProfile::Piglit, 8).terms[0].abs[0], 3.0 / 256);
  // Never below the strict bound: a float bound of 0.05 (a large unclamped term) wins.
  const CaseTolerance big = baseTolerance(0.05, 3);
  EXPECT_DOUBLE_EQ(judgedTolerance(big, ToleranceProfile::Conform, 0).terms[0].abs[0], 0.05);
  EXPECT_DOUBLE_EQ(judgedTolerance(big, ToleranceProfile::Piglit, 8).terms[0].abs[0], 0.05 + 0.5 / 255);
  // Each derivation says what it was built from, then the float bound's own.
  EXPECT_NE(c8.terms[0].derivation.find("1/(2^8 \u2212 1) + 2^-13"), std::string::npos) << c8.terms[0].derivation;
  EXPECT_NE(c8.terms[0].derivation.find("float bound: base"), std::string::npos) << c8.terms[0].derivation;
  EXPECT_NE(s8.terms[0].derivation.find("rounding boundary"), std::string::npos) << s8.terms[0].derivation;
}

/// Four samples of one term (diffuse) and the Sum, as in test_compare.cpp.
struct ReadBackCase {
  Scene scene;
  SampleSet samples;
  ref::SampleEvaluation<double> ev;
  explicit ReadBackCase(const std::vector<double>& red) {
    samples.width = samples.height = 4;
    samples.px = {0, 1, 2, 3};
    samples.py = {0, 1, 2, 3};
    ev.terms = {TermId{TermKind::Diffuse, 0}, TermId{TermKind::Sum, -1}};
    ev.values.assign(2, {});
    for (double r : red)
      for (auto& v : ev.values) v.insert(v.end(), {r, 0, 0, 1});
    ev.lights = {0};
    ev.n_dot_vp = {{0.5, 0.5, 0.5, 0.5}};
    ev.n_dot_h = {{0.5, 0.5, 0.5, 0.5}};
    ev.spot_cos = {{-1, -1, -1, -1}};
  }
  /// Both passes read back as these bytes in red (green, blue 0, alpha 255).
  RenderOutput bytes(const std::vector<int>& red) const {
    RenderOutput out;
    out.passes.assign(2, {});
    for (int k : red)
      for (auto& p : out.passes) p.insert(p.end(), {float(k) / 255.0f, 0.0f, 0.0f, 1.0f});
    return out;
  }
};

TEST(ToleranceProfiles, StrictOnEightBitsJudgesTheBytesTheBoundRoundsToAndBoundariesAreAmbiguous) {
  const double b = 1e-4;
  // 0: 100.2/255, 0.3/255 = 1.2e-3 > b from the boundary 100.5/255: only byte 100 is right.
  // 1: 50.5/255 + b/2: within b of the boundary between 50 and 51: ambiguous.
  // 2: 1.3 (an unclamped term): the buffer holds 255.  3: -0.2: 0.
  const ReadBackCase k({100.2 / 255, 50.5 / 255 + b / 2, 1.3, -0.2});
  const CaseTolerance tol = judgedTolerance(baseTolerance(b, 4), ToleranceProfile::Strict, 8);
  for (int boundary_byte : {50, 51}) {
    const auto r = compareEvaluator(k.scene, k.samples, k.ev, tol, k.bytes({100, boundary_byte, 255, 0}), "e");
    ASSERT_EQ(r.size(), 2u);
    EXPECT_EQ(r[0].status, Outcome::Pass) << r[0].reason;
    EXPECT_EQ(r[0].channels[0].ambiguous, 1u);   // sample 1's red
    EXPECT_EQ(r[0].channels[0].counted, 3u);
    EXPECT_EQ(r[0].channels[1].ambiguous, 0u);   // green 0 is far from any boundary
    EXPECT_TRUE(r[0].ambiguous_bits & kNearRoundingBoundary);
    // |100/255 − 100.2/255|, the byte handed on as the float 100/255.
    EXPECT_DOUBLE_EQ(r[0].channels[0].max_abs, 100.2 / 255 - double(100.0f / 255.0f));
  }
  // One step off where only one byte is right: a failure, however small the step.
  const auto bad = compareEvaluator(k.scene, k.samples, k.ev, tol, k.bytes({101, 50, 255, 0}), "e");
  EXPECT_EQ(bad[0].status, Outcome::Fail);
  EXPECT_EQ(bad[0].channels[0].over, 1u);
  // 254 where the clamped reference is 1: a failure too.
  const auto clamp = compareEvaluator(k.scene, k.samples, k.ev, tol, k.bytes({100, 50, 254, 0}), "e");
  EXPECT_EQ(clamp[0].channels[0].over, 1u);
}

TEST(ToleranceProfiles, ConformOnEightBitsAllowsItsEpsilonAroundTheClampedReference) {
  const ReadBackCase k({100.2 / 255, 50.5 / 255, 1.3, -0.2});
  const CaseTolerance tol = judgedTolerance(baseTolerance(1e-4, 4), ToleranceProfile::Conform, 8);
  // 101 is 0.8/255 = 0.0031 from 100.2/255, within ε = 0.00404; no sample is ambiguous.
  const auto ok = compareEvaluator(k.scene, k.samples, k.ev, tol, k.bytes({101, 51, 255, 0}), "e");
  EXPECT_EQ(ok[0].status, Outcome::Pass) << ok[0].reason;
  EXPECT_EQ(ok[0].ambiguous, 0u);
  EXPECT_EQ(ok[0].channels[0].counted, 4u);
  // 102 is 1.8/255 = 0.0071 away: over.
  const auto bad = compareEvaluator(k.scene, k.samples, k.ev, tol, k.bytes({102, 51, 255, 0}), "e");
  EXPECT_EQ(bad[0].status, Outcome::Fail);
  EXPECT_EQ(bad[0].channels[0].over, 1u);
}

Scene sphereScene() {
  const std::vector<Scene> s = parseScene(R"({
    "mesh": {"type": "sphere", "level": 5},
    "image": {"width": 32, "height": 32},
    "lights": [{"diffuse": [1, 1, 1], "specular": [1, 1, 1], "position": [1, 1, 2, 1],
                "linear_attenuation": 0.2, "spot_direction": [-1, -1, -2], "spot_cutoff": 40,
                "spot_exponent": 8}],
    "material": {"diffuse": [0.6, 0.5, 0.4], "specular": [0.8, 0.8, 0.8], "shininess": 30}
  })", "profiles.json");
  return s.front();
}

TEST(ToleranceProfiles, StrictIsTheDefaultModelAndSpecIsLooserOnEveryTerm) {
  const Scene scene = sphereScene();
  const SampleSet s = rasterizeSamples(scene.mesh, scene.eyeFromObject, scene.clipFromEye, scene.width, scene.height);
  ASSERT_GT(s.size(), 100u);
  const auto ev = ref::evaluateSamples<double>(scene.state, scene.eyeFromObject, s);
  const CaseTolerance dflt = deriveTolerances(scene, s, ev);
  const CaseTolerance strict = deriveTolerances(scene, s, ev, toleranceModelFor(ToleranceProfile::Strict));
  const CaseTolerance spec = deriveTolerances(scene, s, ev, toleranceModelFor(ToleranceProfile::Spec));
  ASSERT_EQ(dflt.terms.size(), spec.terms.size());
  for (size_t t = 0; t < dflt.terms.size(); ++t) {
    SCOPED_TRACE(ev.terms[t].label());
    EXPECT_EQ(strict.terms[t].abs, dflt.terms[t].abs);  // bit for bit
    EXPECT_EQ(strict.terms[t].derivation, dflt.terms[t].derivation);
    EXPECT_EQ(strict.ambiguous[t], dflt.ambiguous[t]);
    EXPECT_EQ(dflt.terms[t].profile, "strict");
    EXPECT_EQ(spec.terms[t].profile, "spec");
    EXPECT_EQ(spec.terms[t].derivation.rfind("spec (u = 1e-5", 0), 0u) << spec.terms[t].derivation;
    // Spec's operations are ~168 times less accurate than float's; llvmpipe's 2^-18
    // is gone from pow, which the larger u outweighs for every term.
    for (int c = 0; c < 3; ++c) EXPECT_GE(spec.terms[t].abs[c], dflt.terms[t].abs[c]) << c;
    // The wider error bands exclude at least what strict excludes.
    for (size_t i = 0; i < s.size(); ++i)
      if (dflt.ambiguous[t][i]) {
        EXPECT_TRUE(spec.ambiguous[t][i]) << i;
      }
  }
  // The diffuse bound grows with u: 5u relative alone is 5e-5 of the peak under spec.
  size_t diffuse = 0;
  while (diffuse < ev.terms.size() && ev.terms[diffuse].kind != TermKind::Diffuse) ++diffuse;
  ASSERT_LT(diffuse, ev.terms.size());
  EXPECT_GT(spec.terms[diffuse].abs[0], 5e-5 * spec.terms[diffuse].peak[0]);
}

}  // namespace
}  // namespace glp
