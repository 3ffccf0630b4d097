// Samples where a light's colour-independent factor leaves the float range are
// ambiguous (kFloatRange, tolerance.hpp). The case came from the 10,000-state sweep
// (random.s20261213.01900): one enabled light with all colours zero, GL_RESCALE_NORMAL
// with a non-uniform modelview (|n| > 1), shininess 127. (n·ĥ)^127 overflows float;
// Mesa's fixed function still evaluates the light, so 0·Inf = NaN reaches every pass
// (white after the clamp) where the reference, which leaves the light out, gives 0.2.
#include <cfloat>
#include <cmath>

#include <gtest/gtest.h>

#include "gl/backend_fixed.hpp"
#include "judge/check.hpp"
#include "reference/evaluate_samples.hpp"
#include "gl_skip.hpp"
#include "core/scene.hpp"
#include "judge/tolerance.hpp"

namespace glp {
namespace {

Scene floatRangeScene() {
  return loadSceneFile(std::string(GLP_TEST_DIR) + "/scenes/hazards/float_range_zero_light_rescale.json").front();
}

TEST(FloatRange, OverflowingFactorsOfAZeroColourLightAreAmbiguousInEveryTerm) {
  const Scene scene = floatRangeScene();
  const SampleSet samples =
      rasterizeSamples(scene.mesh, scene.eyeFromObject, scene.clipFromEye, scene.width, scene.height);
  const ref::SampleEvaluation<double> ev = ref::evaluateSamples<double>(scene.state, scene.eyeFromObject, samples);
  const CaseTolerance tol = deriveTolerances(scene, samples, ev);
  ASSERT_EQ(tol.ambiguous.size(), ev.terms.size());
  size_t flagged = 0;
  for (size_t i = 0; i < samples.size(); ++i) {
    const bool f = tol.ambiguous.back()[i] & kFloatRange;
    flagged += f;
    for (size_t t = 0; t < ev.terms.size(); ++t)
      EXPECT_EQ(bool(tol.ambiguous[t][i] & kFloatRange), f) << "every term shares the flag, sample " << i;
  }
  EXPECT_GT(flagged, 100u) << "the scene overflows (n.h)^127 on a good part of the sphere";
  EXPECT_LT(flagged, samples.size()) << "and not everywhere";
  // The reference itself is finite everywhere: the light contributes nothing.
  for (const auto& v : ev.values)
    for (double x : v) ASSERT_TRUE(std::isfinite(x));
}

TEST(FloatRange, NoFlagWhereEveryFactorFits) {
  Scene scene = floatRangeScene();
  scene.state.rescale_normal = false;
  scene.state.normalize = true;  // |n| = 1: (n.h)^127 <= 1
  const SampleSet samples =
      rasterizeSamples(scene.mesh, scene.eyeFromObject, scene.clipFromEye, scene.width, scene.height);
  const ref::SampleEvaluation<double> ev = ref::evaluateSamples<double>(scene.state, scene.eyeFromObject, samples);
  const CaseTolerance tol = deriveTolerances(scene, samples, ev);
  for (const auto& term : tol.ambiguous)
    for (uint8_t a : term) EXPECT_FALSE(a & kFloatRange);
}

TEST(FloatRange, FixedFunctionNaNsLieExactlyOnFlaggedSamples) {
  FixedFunctionBackend ff(FixedFunctionBackend::Platform::Osmesa, "llvmpipe");
  if (auto why = ff.unavailableReason()) GLP_SKIP_WITHOUT_GL(*why);
  const Scene scene = floatRangeScene();
  CheckData data;
  const CaseResult cr = checkScene(scene, {&ff}, CheckOptions{}, &data);
  const CaseTolerance tol = deriveTolerances(scene, data.samples, data.reference);
  ASSERT_EQ(data.outputs.size(), 1u);
  const RenderOutput& out = data.outputs[0].second;
  ASSERT_EQ(out.passes.size(), data.reference.terms.size());
  size_t nan_samples = 0;
  for (size_t t = 0; t < out.passes.size(); ++t)
    for (size_t i = 0; i < data.samples.size(); ++i) {
      bool nan = false;
      for (int c = 0; c < 3; ++c) nan = nan || std::isnan(out.passes[t][4 * i + c]);
      if (!nan) continue;
      ++nan_samples;
      EXPECT_TRUE(tol.ambiguous[t][i] & kFloatRange)
          << data.reference.terms[t].label() << " sample " << i << " is NaN on " << ff.id()
          << " but no light factor overflows there";
    }
  // Mesa lights the zero-colour light (this is what the case is about); if a Mesa
  // update stopped doing so, the explanation above would no longer be exercised.
  EXPECT_GT(nan_samples, 0u) << "fixed function no longer produces NaN here";
  // With the overflowing samples excluded, every term passes.
  for (const TermComparison& r : cr.results)
    EXPECT_EQ(r.status, Outcome::Pass) << r.term.label() << ": " << r.reason;
}

// random.s20261213.01952, reduced: the spot factor (about 1e-39) is below FLT_MIN while
// (n.h)^79 with |n| = 2.65 is about 1e29, so the specular term is a normal float but
// a float implementation that forms the spot factor first gets 0.
TEST(FloatRange, ZerosFromAFlushedPartialProductLieOnFlaggedSamples) {
  FixedFunctionBackend ff(FixedFunctionBackend::Platform::Osmesa, "llvmpipe");
  if (auto why = ff.unavailableReason()) GLP_SKIP_WITHOUT_GL(*why);
  const Scene scene =
      loadSceneFile(std::string(GLP_TEST_DIR) + "/scenes/hazards/float_range_spot_underflow.json").front();
  CheckData data;
  const CaseResult cr = checkScene(scene, {&ff}, CheckOptions{}, &data);
  const CaseTolerance tol = deriveTolerances(scene, data.samples, data.reference);
  const RenderOutput& out = data.outputs.at(0).second;
  size_t t = 0;
  while (t < data.reference.terms.size() && data.reference.terms[t].kind != TermKind::Specular) ++t;
  ASSERT_LT(t, data.reference.terms.size());
  size_t zeros = 0, flagged = 0;
  for (size_t i = 0; i < data.samples.size(); ++i) {
    flagged += (tol.ambiguous[t][i] & kFloatUnderflow) != 0;
    for (int c = 0; c < 3; ++c) {
      const double ref = data.reference.values[t][4 * i + c];
      if (out.passes[t][4 * i + c] != 0.0f || !(ref > tol.terms[t].abs[c])) continue;
      ++zeros;
      EXPECT_TRUE(tol.ambiguous[t][i] & kFloatUnderflow) << "sample " << i << ": 0 where the reference is " << ref;
    }
  }
  EXPECT_GT(zeros, 0u) << "llvmpipe no longer flushes the partial product here";
  EXPECT_LT(flagged, data.samples.size());
  for (const TermComparison& r : cr.results) EXPECT_EQ(r.status, Outcome::Pass) << r.term.label() << ": " << r.reason;
  // The flagged samples are judged against [0, reference], not excluded: a value above
  // the reference there is caught.
  RenderOutput planted = out;
  size_t planted_samples = 0;
  for (size_t i = 0; i < data.samples.size(); ++i)
    if (tol.ambiguous[t][i] == kFloatUnderflow && data.reference.values[t][4 * i] > 0) {
      planted.passes[t][4 * i] = float(2 * data.reference.values[t][4 * i] + 0.01);
      ++planted_samples;
    }
  ASSERT_GT(planted_samples, 0u);
  const auto again = compareEvaluator(scene, data.samples, data.reference, tol, planted, ff.id());
  EXPECT_EQ(again[t].status, Outcome::Fail) << "twice the value is outside [0, value]";
  EXPECT_EQ(again[t].over, planted_samples);
}

}  // namespace
}  // namespace glp
