// Known deviations (src/judge/deviations.cpp) on synthetic outputs, without GL: a rule
// names a failure only when it explains every failing sample, only on the evaluators it
// is about, and only in the state that triggers it. Also the spot cone edge at 90°:
// the reference takes cos(90°) = 0 exactly and the comparison counts a sample on the
// edge as ambiguous, whichever side an evaluator puts it on.
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <filesystem>
#include <functional>

#include "judge/check.hpp"
#include "judge/compare.hpp"
#include "judge/deviations.hpp"
#include "reference/evaluate_samples.hpp"
#include "reference/lighting.hpp"
#include "core/scene.hpp"
#include "tools/stability/stability.hpp"
#include "judge/tolerance.hpp"

namespace glp {
namespace {

namespace fs = std::filesystem;

Scene corpusScene(const std::string& stem) {
  const std::vector<Scene> s = loadSceneFile((fs::path(GLP_TEST_DIR) / "scenes" / (stem + ".json")).string());
  if (s.size() != 1) throw std::runtime_error(stem + ": expected one case");
  return s[0];
}

/// An evaluator that returns the double reference (rounded to float) with each specular
/// term of the lights `scaled` says multiplied by `factor(n.VP)`, and the Sum recomputed
/// from the terms (clamp(sum), the lit alpha kept): Mesa's behaviour, or a wrong one.
class ModelBackend : public Backend {
 public:
  ModelBackend(std::string id, std::function<bool(const Light&)> scaled, std::function<double(double)> factor)
      : id_(std::move(id)), scaled_(std::move(scaled)), factor_(std::move(factor)) {}
  std::string id() const override { return id_; }
  std::string description() const override { return "model of a deviating implementation"; }
  // The model stands in for the evaluator its id names (ff-*: Mesa's fixed function).
  EvaluatorKind kind() const override { return id_.rfind("ff-", 0) == 0 ? EvaluatorKind::FixedFunction : EvaluatorKind::Glsl; }
  RenderOutput render(const Scene& scene, const SampleSet& samples, const std::vector<Pass>&) override {
    const auto ev = ref::evaluateSamples<double>(scene.state, scene.eyeFromObject, samples, 1);
    std::vector<std::vector<double>> v = ev.values;
    const size_t T = v.size(), n = samples.size();
    for (size_t t = 0; t + 1 < T; ++t) {
      if (ev.terms[t].kind != TermKind::Specular) continue;
      const int light = ev.terms[t].light;
      if (!scaled_(scene.state.lights[size_t(light)])) continue;
      size_t k = 0;
      while (ev.lights[k] != light) ++k;
      for (size_t i = 0; i < n; ++i) {
        const double x = ev.n_dot_vp[k][i];
        if (x > 0)
          for (int c = 0; c < 3; ++c) v[t][4 * i + size_t(c)] *= factor_(x);
      }
    }
    for (size_t i = 0; i < n; ++i)  // no separate specular in these scenes: one clamped sum
      for (int c = 0; c < 3; ++c) {
        double sum = 0;
        for (size_t t = 0; t + 1 < T; ++t) sum += v[t][4 * i + size_t(c)];
        v[T - 1][4 * i + size_t(c)] = std::clamp(sum, 0.0, 1.0);
      }
    RenderOutput o;
    for (const auto& p : v) o.passes.emplace_back(p.begin(), p.end());
    return o;
  }

 private:
  std::string id_;
  std::function<bool(const Light&)> scaled_;
  std::function<double(double)> factor_;
};

bool attenuatedOrSpot(const Light& L) {
  return L.spot_cutoff != 180 ||
         (L.position.w != 0 && !(L.constant_attenuation == 1 && L.linear_attenuation == 0 && L.quadratic_attenuation == 0));
}
double xToTheX(double x) { return std::pow(x, x); }

/// The failing results of `id`, each with its deviation name ("" when none).
std::vector<TermComparison> failures(const Scene& scene, Backend& b) {
  const CaseResult cr = checkScene(scene, {&b}, CheckOptions{});
  std::vector<TermComparison> f;
  for (const TermComparison& r : cr.results)
    if (r.status == Outcome::Fail) f.push_back(r);
  return f;
}

/// An evaluator that returns the reference (rounded to float) with `garbage` in every
/// term at the samples `where` picks: uninitialized data, as llvmpipe shows it for
/// mesa-color-material-back-only (NaN at times, 1e26 at others).
class GarbageBackend : public Backend {
 public:
  GarbageBackend(std::string id, std::function<bool(const SampleSet&, size_t)> where, float garbage)
      : id_(std::move(id)), where_(std::move(where)), garbage_(garbage) {}
  std::string id() const override { return id_; }
  std::string description() const override { return "model of an implementation reading garbage"; }
  EvaluatorKind kind() const override { return id_.rfind("ff-", 0) == 0 ? EvaluatorKind::FixedFunction : EvaluatorKind::Glsl; }
  RenderOutput render(const Scene& scene, const SampleSet& samples, const std::vector<Pass>&) override {
    const auto ev = ref::evaluateSamples<double>(scene.state, scene.eyeFromObject, samples, 1);
    RenderOutput o;
    for (const auto& p : ev.values) {
      o.passes.emplace_back(p.begin(), p.end());
      for (size_t i = 0; i < samples.size(); ++i)
        if (where_(samples, i))
          for (int c = 0; c < 3; ++c) o.passes.back()[4 * i + size_t(c)] = garbage_;
    }
    return o;
  }

 private:
  std::string id_;
  std::function<bool(const SampleSet&, size_t)> where_;
  float garbage_;
};

// mesa-color-material-back-only explains any value on a back face, NaN and Inf included
// (the one rule marked non_finite); a NaN on a front face, or on an evaluator the rule
// is not about, stays a failure.
TEST(KnownDeviations, ColorMaterialBackOnlyExplainsNonFiniteGarbageOnBackFacesOnly) {
  // Both faces in view, two-sided, colour material on GL_BACK alone: the rule's state.
  Scene s = corpusScene("two_side_hemisphere");
  ASSERT_TRUE(s.state.model.two_side);
  s.state.color_material.enabled = true;
  s.state.color_material.face = Face::Back;
  s.state.color_material.mode = ColorMaterialMode::AmbientAndDiffuse;
  const auto back = [](const SampleSet& ss, size_t i) { return ss.front_facing[i] == 0; };
  size_t first_front = 0;
  {
    const SampleSet ss = rasterizeSamples(s.mesh, s.eyeFromObject, s.clipFromEye, s.width, s.height);
    while (first_front < ss.size() && ss.front_facing[first_front] == 0) ++first_front;
    ASSERT_LT(first_front, ss.size());
    size_t backs = 0;
    for (size_t i = 0; i < ss.size(); ++i) backs += ss.front_facing[i] == 0;
    ASSERT_GT(backs, 10u) << "the scene must show back faces";
  }
  for (float garbage : {std::nanf(""), INFINITY, 2.3e26f}) {
    GarbageBackend ff("ff-osmesa-llvmpipe", back, garbage);
    const std::vector<TermComparison> f = failures(s, ff);
    ASSERT_FALSE(f.empty()) << garbage;
    for (const TermComparison& r : f) EXPECT_EQ(r.deviation, "mesa-color-material-back-only") << r.term.label() << " " << garbage;
    GarbageBackend glsl("glsl-vertex-llvmpipe", back, garbage);
    for (const TermComparison& r : failures(s, glsl)) EXPECT_EQ(r.deviation, "") << r.term.label() << " " << garbage;
  }
  // Back faces garbage and one front-facing sample NaN: not explained.
  GarbageBackend front_too(
      "ff-osmesa-llvmpipe", [&](const SampleSet& ss, size_t i) { return ss.front_facing[i] == 0 || i == first_front; },
      std::nanf(""));
  const std::vector<TermComparison> f = failures(s, front_too);
  ASSERT_FALSE(f.empty());
  for (const TermComparison& r : f) EXPECT_EQ(r.deviation, "") << r.term.label();
}

TEST(KnownDeviations, MesaLitExponentIsListed) {
  bool found = false;
  for (const KnownDeviation& d : knownDeviations())
    if (d.name == "mesa-ff-shininess0-lit-exponent") found = !d.description.empty();
  EXPECT_TRUE(found);
  EXPECT_NE(deviationDescription("mesa-ff-shininess0-lit-exponent").find("(n.VP)^(n.VP)"), std::string::npos);
}

// Several deviations together are named "a+b"; each part keeps its description.
TEST(KnownDeviations, ACombinedNameDescribesEachPart) {
  const std::string a = "mesa-color-material-back-only", b = "mesa-ff-shininess0-lit-exponent";
  const std::string both = deviationDescription(a + "+" + b);
  EXPECT_NE(both.find(deviationDescription(a)), std::string::npos);
  EXPECT_NE(both.find(deviationDescription(b)), std::string::npos);
  EXPECT_EQ(deviationDescription(a + "+no-such-deviation"), "");
  EXPECT_EQ(deviationDescription("no-such-deviation"), "");
}

// Mesa's (n.VP)^(n.VP) on the corpus scene's attenuated and spot lights: every failing
// term (each light's specular and the Sum) is named, and nothing else fails.
TEST(KnownDeviations, MesaLitExponentNamesEveryFailingTermOnFixedFunction) {
  const Scene scene = corpusScene("shininess_0_attenuated_spot");
  ModelBackend mesa("ff-model-llvmpipe", attenuatedOrSpot, xToTheX);
  const std::vector<TermComparison> f = failures(scene, mesa);
  ASSERT_EQ(f.size(), 3u) << "light0.specular, light1.specular and the sum";
  for (const TermComparison& r : f) {
    EXPECT_TRUE(r.term.kind == TermKind::Specular || r.term.kind == TermKind::Sum) << r.term.label();
    EXPECT_EQ(r.deviation, "mesa-ff-shininess0-lit-exponent") << r.term.label() << ": " << r.reason;
    EXPECT_GT(r.over, 100u) << "the deviation is large where n.VP is far from 0 and 1";
  }
}

// The same values from an evaluator the rule is not about stay unexplained failures.
TEST(KnownDeviations, MesaLitExponentIsNotNamedOnGlsl) {
  const Scene scene = corpusScene("shininess_0_attenuated_spot");
  ModelBackend glsl("glsl-vertex-model", attenuatedOrSpot, xToTheX);
  const std::vector<TermComparison> f = failures(scene, glsl);
  ASSERT_FALSE(f.empty());
  for (const TermComparison& r : f) EXPECT_EQ(r.deviation, "") << r.term.label();
}

// A different error of the same terms on fixed function is not explained by the rule:
// the value must agree with (n.VP)^(n.VP), not merely be low.
TEST(KnownDeviations, MesaLitExponentDoesNotExplainOtherErrors) {
  const Scene scene = corpusScene("shininess_0_attenuated_spot");
  ModelBackend wrong("ff-model-llvmpipe", attenuatedOrSpot, [](double) { return 0.9; });
  const std::vector<TermComparison> f = failures(scene, wrong);
  ASSERT_FALSE(f.empty());
  for (const TermComparison& r : f) EXPECT_EQ(r.deviation, "") << r.term.label();
  // Mesa-like where n.VP <= 0.5 and wrong above: the rule explains some failing samples
  // of each term but not all, so no term is named.
  ModelBackend mixed("ff-model-llvmpipe", attenuatedOrSpot, [](double x) { return x > 0.5 ? 0.9 : xToTheX(x); });
  for (const TermComparison& r : failures(scene, mixed)) EXPECT_EQ(r.deviation, "") << r.term.label();
}

// A directional light without a cone takes Mesa's special-cased path (the factor is 1):
// the rule does not apply, so an evaluator producing (n.VP)^(n.VP) there is a plain failure.
TEST(KnownDeviations, MesaLitExponentNeedsAnAttenuatedOrSpotLight) {
  const Scene scene = corpusScene("shininess_0");
  ASSERT_FALSE(attenuatedOrSpot(scene.state.lights[0]));
  ModelBackend all("ff-model-llvmpipe", [](const Light&) { return true; }, xToTheX);
  const std::vector<TermComparison> f = failures(scene, all);
  ASSERT_FALSE(f.empty());
  for (const TermComparison& r : f) EXPECT_EQ(r.deviation, "") << r.term.label();
}

// ---- llvmpipe-gl-fixed-array-scale ----------------------------------------------------------

/// An 8-bit evaluator that lights each sample with its position, normal and colour read
/// from GL_FIXED arrays through `fetch` (the GLfixed k = v * 65536 to a float), clamps and
/// rounds each value to a byte: llvmpipe's k / 65535 or another scale.
class FixedFetchBackend : public Backend {
 public:
  /// `driver` and `fixed_point`: the traits of the evaluator it stands in for.
  FixedFetchBackend(std::string id, GalliumDriver driver, bool fixed_point, double scale)
      : id_(std::move(id)), traits_{EvaluatorKind::FixedFunction, driver, ClientApi::Gles1, fixed_point}, scale_(scale) {}
  std::string id() const override { return id_; }
  EvaluatorTraits traits() const override { return traits_; }
  std::string description() const override { return "model of a GL_FIXED vertex fetch"; }
  EvaluatorKind kind() const override { return EvaluatorKind::FixedFunction; }
  int colorBits() const override { return 8; }
  /// The samples as the fixed-point evaluators send them: multiples of 2^-16.
  bool convertsInputs() const override { return true; }
  void convertInputs(Scene& scene, SampleSet& samples) const override {
    (void)scene;
    auto round16 = [](std::vector<float>& v) {
      for (float& x : v) x = float(std::nearbyint(double(x) * 65536.0) / 65536.0);
    };
    for (int k = 0; k < 3; ++k) round16(samples.pos_obj[k]), round16(samples.nrm_obj[k]), round16(samples.tri_a_obj[k]),
        round16(samples.tri_b_obj[k]);
    for (int k = 0; k < 4; ++k) round16(samples.color[k]);
  }
  RenderOutput render(const Scene& scene, const SampleSet& samples, const std::vector<Pass>&) override {
    SampleSet fetched = samples;
    auto fetch = [&](std::vector<float>& v) {
      for (float& x : v) x = float(double(float(std::nearbyint(double(x) * 65536.0))) * double(float(scale_)));
    };
    for (int k = 0; k < 3; ++k) fetch(fetched.pos_obj[k]), fetch(fetched.nrm_obj[k]), fetch(fetched.tri_a_obj[k]),
        fetch(fetched.tri_b_obj[k]);
    for (int k = 0; k < 4; ++k) fetch(fetched.color[k]);
    const auto ev = ref::evaluateSamples<double>(scene.state, scene.eyeFromObject, fetched, 1);
    RenderOutput o;
    for (const auto& p : ev.values) {
      o.passes.emplace_back();
      for (double v : p) o.passes.back().push_back(float(std::nearbyint(std::clamp(v, 0.0, 1.0) * 255.0) / 255.0));
    }
    return o;
  }

 private:
  std::string id_;
  EvaluatorTraits traits_;
  double scale_;
};

/// The default scene's Blinn case (its samples converted by the backend above).
Scene fixedPointDefaultScene() {
  for (Scene s : loadSceneFile(std::string(GLP_SOURCE_DIR) + "/scenes/default.json"))
    if (s.name.find("blinn-23") != std::string::npos) return s;
  throw std::runtime_error("default.json: no blinn-23 case");
}

TEST(KnownDeviations, LlvmpipeFixedArrayScaleIsListed) {
  EXPECT_NE(deviationDescription("llvmpipe-gl-fixed-array-scale").find("k / 65535"), std::string::npos);
}

// Lighting the GL_FIXED arrays as k / 65535 moves values by a few 1e-6: under strict the
// bytes next to a rounding boundary go one step up, and every such failing term of the
// fixed-point llvmpipe evaluator is named; from another evaluator, or with another scale,
// the same kind of failure stays a plain one.
TEST(KnownDeviations, LlvmpipeFixedArrayScaleNamesTheBytesItMoves) {
  const Scene scene = fixedPointDefaultScene();
  FixedFetchBackend right("ff-gles1-fixed-llvmpipe", GalliumDriver::Llvmpipe, true, 1.0 / 65536.0);
  EXPECT_TRUE(failures(scene, right).empty()) << "k / 65536, rounded to bytes, passes strict";
  FixedFetchBackend llvmpipe("ff-gles1-fixed-llvmpipe", GalliumDriver::Llvmpipe, true, 1.0 / 65535.0);
  const std::vector<TermComparison> f = failures(scene, llvmpipe);
  ASSERT_FALSE(f.empty()) << "some byte of the default scene lies next to a rounding boundary";
  for (const TermComparison& r : f) EXPECT_EQ(r.deviation, "llvmpipe-gl-fixed-array-scale") << r.term.label() << ": " << r.reason;
  FixedFetchBackend softpipe("ff-gles1-fixed-softpipe", GalliumDriver::Softpipe, true, 1.0 / 65535.0);
  for (const TermComparison& r : failures(scene, softpipe)) EXPECT_EQ(r.deviation, "") << r.term.label();
  FixedFetchBackend floats("ff-gles1-llvmpipe", GalliumDriver::Llvmpipe, false, 1.0 / 65535.0);
  for (const TermComparison& r : failures(scene, floats)) EXPECT_EQ(r.deviation, "") << r.term.label();
  // Ten times the error (k / 65526.2): bytes move that the rule's scale does not move.
  FixedFetchBackend worse("ff-gles1-fixed-llvmpipe", GalliumDriver::Llvmpipe, true, (1.0 + 10.0 / 65535.0) / 65536.0);
  const std::vector<TermComparison> w = failures(scene, worse);
  ASSERT_FALSE(w.empty());
  for (const TermComparison& r : w) EXPECT_EQ(r.deviation, "") << r.term.label();
}

// ---- the spot cone edge at 90° -------------------------------------------------------------

TEST(SpotCutoffEdge, CosineOfTheCutoffIsExactWhereItIsRational) {
  EXPECT_EQ(ref::cosDegrees<float>(90), 0.0f);
  EXPECT_EQ(ref::cosDegrees<double>(90), 0.0);
  EXPECT_EQ(ref::cosDegrees<long double>(90), 0.0L);
  EXPECT_EQ(ref::cosDegrees<double>(60), 0.5);
  EXPECT_EQ(ref::cosDegrees<double>(0), 1.0);
  EXPECT_EQ(ref::cosDegrees<double>(180), -1.0);
  // What the naive formula gives, and why it is not used.
  EXPECT_GT(std::cos(90.0 * M_PI / 180), 6e-17);
  EXPECT_LT(std::cos(90.0f * float(M_PI) / 180.0f), -4e-8f);
}

TEST(SpotCutoffEdge, CosineOfTheCutoffIsAccurateEverywhere) {
  // Every float cutoff on a 1/8 degree grid and just below 90: within 2 ULPs of the
  // long double value (relative, so also near 90 where the value is small).
  std::vector<double> cutoffs;
  for (int k = 0; k <= 720; ++k) cutoffs.push_back(k / 8.0);
  float below = 90.0f;
  for (int k = 0; k < 8; ++k) cutoffs.push_back(below = std::nextafter(below, 0.0f));
  for (double c : cutoffs) {
    const long double truth = c == 90 ? 0.0L : std::sin((90.0L - (long double)c) * 3.14159265358979323846264338327950288L / 180.0L);
    const double d = ref::cosDegrees<double>(c);
    EXPECT_LE(std::abs((long double)d - truth), 2 * DBL_EPSILON * std::abs(truth)) << "cutoff " << c;
    EXPECT_GE(d, 0.0) << c;
  }
}

// The catalogue's spot-cutoff-90 case has a vertex with -VP.s = 0 exactly (label "d=0").
struct EdgeCase {
  stability::Case c;
  size_t edge = 0;
  ref::SampleEvaluation<double> ev;
  size_t diffuse = 0;
};

const EdgeCase& edgeCase() {
  static const EdgeCase e = [] {
    EdgeCase r;
    for (stability::Case& c : stability::catalogue())
      if (c.name == "spot-cutoff-90") r.c = std::move(c);
    for (size_t i = 0; i < r.c.notes.size(); ++i)
      if (r.c.notes[i].label == "d=0") r.edge = i;
    r.ev = ref::evaluateSamples<double>(r.c.scene.state, r.c.scene.eyeFromObject, r.c.samples, 1);
    for (size_t t = 0; t < r.ev.terms.size(); ++t)
      if (r.ev.terms[t].kind == TermKind::Diffuse) r.diffuse = t;
    return r;
  }();
  return e;
}

TEST(SpotCutoffEdge, TheReferencePutsAVertexOnThe90DegreeEdgeInside) {
  const EdgeCase& e = edgeCase();
  ASSERT_EQ(e.c.name, "spot-cutoff-90");
  ASSERT_EQ(e.ev.spot_cos[0][e.edge], 0.0) << "the vertex lies exactly on the edge";
  // GL 2.1: inside when -VP.s >= cos(90) = 0, and then (0)^0 = 1: the light reaches it.
  const double d = e.ev.values[e.diffuse][4 * e.edge];
  EXPECT_GT(d, 0.0);
  const auto ld = ref::evaluateSamples<long double>(e.c.scene.state, e.c.scene.eyeFromObject, e.c.samples, 1);
  const auto f = ref::evaluateSamples<float>(e.c.scene.state, e.c.scene.eyeFromObject, e.c.samples, 1);
  EXPECT_NEAR(double(ld.values[e.diffuse][4 * e.edge]), d, 1e-12 * d) << "long double agrees";
  EXPECT_NEAR(double(f.values[e.diffuse][4 * e.edge]), d, 1e-5 * d) << "float agrees";
  EXPECT_EQ(ref::spotFactor(0.0, ref::cosDegrees<double>(90), 0.0, false), 1.0);
}

TEST(SpotCutoffEdge, EitherSideOfThe90DegreeEdgeIsAccepted) {
  const EdgeCase& e = edgeCase();
  const Scene& scene = e.c.scene;
  const CaseTolerance tol = deriveTolerances(scene, e.c.samples, e.ev);
  ASSERT_TRUE(tol.ambiguous[e.diffuse][e.edge] & kNearSpotCutoff) << "the edge sample is ambiguous";
  // Only samples within the float error of the edge are: those 1e-4 and more away in
  // cosine are judged.
  for (size_t i = 0; i < e.c.samples.size(); ++i)
    if (std::abs(e.ev.spot_cos[0][i]) >= 1e-4) {
      EXPECT_FALSE(tol.ambiguous[e.diffuse][i]) << e.c.notes[i].label;
    }
  // Inside (as the reference and a float cos(90) = -4.4e-8 say) and outside (as Mesa's
  // strict test and a double cos(90) = 6.1e-17 say): both pass, the edge counted apart.
  for (bool inside : {true, false}) {
    RenderOutput o;
    for (const auto& p : e.ev.values) o.passes.emplace_back(p.begin(), p.end());
    if (!inside) {  // outside the cone: the light's terms vanish, the Sum keeps the rest
      const size_t T = o.passes.size();
      for (int c = 0; c < 3; ++c) {
        double rest = 0;
        for (size_t t = 0; t + 1 < T; ++t) {
          if (e.ev.terms[t].light >= 0) o.passes[t][4 * e.edge + size_t(c)] = 0;
          rest += o.passes[t][4 * e.edge + size_t(c)];
        }
        o.passes[T - 1][4 * e.edge + size_t(c)] = float(std::clamp(rest, 0.0, 1.0));
      }
    }
    const std::vector<TermComparison> r = compareEvaluator(scene, e.c.samples, e.ev, tol, o, "edge");
    for (const TermComparison& t : r) {
      if (t.term.kind == TermKind::Emission || t.term.kind == TermKind::SceneAmbient) continue;
      EXPECT_EQ(t.status, Outcome::Pass) << t.term.label() << (inside ? " inside" : " outside") << ": " << t.reason;
      EXPECT_GE(t.ambiguous, 1u) << t.term.label();
    }
  }
}

}  // namespace
}  // namespace glp
