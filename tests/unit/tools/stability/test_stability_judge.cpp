// Judging an evaluator (stability_judge.cpp): the verdict logic on synthetic outputs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include "gl/backend_reference.hpp"

#include "tools/stability/stability.hpp"
#include "tools/stability/stability_test_util.hpp"

namespace glp::stability {
namespace {

using namespace test_util;

TEST(StabilityJudge, ThePerfectFloatEvaluatorIsNeverUnstable) {
  for (const Case& c : cat()) {
    const EvaluatorResult r = judge(c, analysisOf(c.name), perfect(c), "perfect", EvaluatorTraits{EvaluatorKind::Glsl});
    EXPECT_EQ(r.counts[size_t(Verdict::Unstable)], 0u) << c.name;
    EXPECT_EQ(r.counts[size_t(Verdict::Deviation)], 0u) << c.name;
    EXPECT_EQ(r.counts[size_t(Verdict::IllConditioned)], 0u) << c.name;
    // float(ref) overflows only where the truth exceeds FLT_MAX: Inf is then expected.
    EXPECT_EQ(r.counts[size_t(Verdict::NonFinite)], 0u) << c.name;
  }
}

TEST(StabilityJudge, NaNWhereTheReferenceIsFiniteIsNonFinite) {
  const Case& c = byName("shininess-64");
  RenderOutput o = perfect(c);
  o.passes[0][0] = NAN;
  const EvaluatorResult r = judge(c, analysisOf(c.name), o, "nan", EvaluatorTraits{EvaluatorKind::Glsl});
  EXPECT_EQ(r.verdict, Verdict::NonFinite);
  EXPECT_EQ(r.nan, 1u);
}

TEST(StabilityJudge, PowZeroZeroIsADeviation) {
  // llvmpipe's pow(0, 0) = 0: the specular term vanishes where n.h <= 0.
  const Case& c = byName("shininess-0");
  const auto& a = analysisOf(c.name);
  RenderOutput o = perfect(c);
  const size_t ts = termIndex(a.d, TermKind::Specular, 0), tsum = termIndex(a.d, TermKind::Sum, -1);
  const size_t td = termIndex(a.d, TermKind::Diffuse, 0), ta = termIndex(a.d, TermKind::Ambient, 0);
  for (size_t i = 0; i < c.samples.size(); ++i)
    if (a.d.n_dot_h[0][i] <= 0)
      for (int k = 0; k < 3; ++k) {
        o.passes[ts][4 * i + k] = 0;
        o.passes[tsum][4 * i + k] =
            std::min(1.0f, float(a.d.values[ta][4 * i + k] + a.d.values[td][4 * i + k]));
      }
  const EvaluatorResult r = judge(c, a, o, "pow00", EvaluatorTraits{EvaluatorKind::Glsl});
  EXPECT_EQ(r.verdict, Verdict::Deviation);
  ASSERT_EQ(r.deviations.size(), 1u);
  EXPECT_NE(r.deviations[0].find("0^0 = 1"), std::string::npos);
}

TEST(StabilityJudge, NormalizationOverflowIsUnstable) {
  // The plain float formula at |V| >= 1.8e19: VP = v / sqrt(inf) = 0, so no diffuse.
  const Case& c = byName("magnitude-position");
  const auto& a = analysisOf(c.name);
  RenderOutput o = perfect(c);
  const size_t td = termIndex(a.d, TermKind::Diffuse, 0);
  size_t big = c.samples.size();
  for (size_t i = 0; i < c.samples.size(); ++i)
    if (c.notes[i].axis > 1.9e19) {
      for (int k = 0; k < 3; ++k) o.passes[td][4 * i + k] = 0;
      if (std::abs(c.notes[i].axis / 1e20 - 1) < 1e-6) big = i;
    }
  ASSERT_LT(big, c.samples.size());
  const EvaluatorResult r = judge(c, a, o, "overflow", EvaluatorTraits{EvaluatorKind::Glsl});
  EXPECT_EQ(r.verdict, Verdict::Unstable);
  EXPECT_EQ(r.sample_verdict[big], Verdict::Unstable);
}

TEST(StabilityJudge, ColoursClampedBeforeLightingIsADeviation) {
  const Case& c = byName("colors-negative");
  ASSERT_TRUE(c.color_rule);
  LightingState s = c.scene.state;
  auto cl = [](dvec4 v) { return glm::clamp(v, dvec4(0.0), dvec4(1.0)); };
  for (Light& L : s.lights) {
    L.ambient = cl(L.ambient);
    L.diffuse = cl(L.diffuse);
    L.specular = cl(L.specular);
  }
  for (Material* m : {&s.front, &s.back}) {
    m->ambient = cl(m->ambient);
    m->diffuse = cl(m->diffuse);
    m->specular = cl(m->specular);
    m->emission = cl(m->emission);
  }
  const auto alt = ref::evaluateSamples<double>(s, c.scene.eyeFromObject, c.samples, 1);
  RenderOutput o;
  for (const auto& v : alt.values) {
    std::vector<float> f(v.begin(), v.end());
    o.passes.push_back(f);
  }
  const EvaluatorResult r = judge(c, analysisOf(c.name), o, "clamp-first", EvaluatorTraits{EvaluatorKind::Glsl});
  EXPECT_EQ(r.verdict, Verdict::Deviation);
  ASSERT_FALSE(r.deviations.empty());
  EXPECT_NE(r.deviations[0].find("clamped"), std::string::npos);
}

TEST(StabilityJudge, UnspecifiedValuesAreReportedNotJudged) {
  const Case& c = byName("attenuation-zero");
  RenderOutput o = perfect(c);
  for (auto& p : o.passes)
    for (float& v : p) v = 12345.0f;  // anything goes
  const EvaluatorResult r = judge(c, analysisOf(c.name), o, "anything", EvaluatorTraits{EvaluatorKind::Glsl});
  EXPECT_EQ(r.verdict, Verdict::Undefined);
  EXPECT_GT(r.undefined_finite, 0u);
  EXPECT_EQ(r.counts[size_t(Verdict::Unstable)], 0u);
}

TEST(StabilityJudge, TheFloatReferenceIsOkOnWellConditionedCases) {
  auto backends = makeReferenceBackends();
  Backend* rf = backends.front().get();
  ASSERT_EQ(rf->id(), "reference-float");
  for (const char* name : {"shininess-1", "shininess-64", "shininess-128", "step-n-dot-vp", "transform-nonuniform-scale",
                           "colors-negative", "colors-above-one", "attenuation-tiny", "normal-zero"}) {
    const Case& c = byName(name);
    const RenderOutput o = rf->render(c.scene, c.samples, analysisOf(name).passes);
    const EvaluatorResult r = judge(c, analysisOf(name), o, rf->id(), rf->traits());
    EXPECT_EQ(r.verdict, Verdict::Ok) << name << " err/B " << r.max_error_over_bound;
  }
}

}  // namespace
}  // namespace glp::stability
