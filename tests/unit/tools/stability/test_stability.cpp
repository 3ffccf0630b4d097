// `glparity stability`: the catalogue, the reference's self-agreement, the verdict
// logic on synthetic outputs, the scene files, and (where Mesa runs) the verdicts
// whose behaviour is known and the robust variant's repairs.
#include <gtest/gtest.h>

#include "cli_run.hpp"

#include <cfloat>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "gl/backend_fixed.hpp"
#include "gl/backend_glsl.hpp"
#include "gl/backend_reference.hpp"
#include "gl_skip.hpp"
#include "glsl/glsl_generator.hpp"
#include "core/scene.hpp"
#include "tools/stability/stability.hpp"

namespace glp::stability {
namespace {

namespace fs = std::filesystem;

const std::vector<Case>& cat() {
  static const std::vector<Case> c = catalogue();
  return c;
}

const Case& byName(const std::string& name) {
  for (const Case& c : cat())
    if (c.name == name) return c;
  throw std::runtime_error("no case " + name);
}

const CaseAnalysis& analysisOf(const std::string& name) {
  static std::map<std::string, std::shared_ptr<CaseAnalysis>> cache;
  auto& p = cache[name];
  if (!p) p = analyze(byName(name));
  return *p;
}

size_t termIndex(const ref::SampleEvaluation<double>& ev, TermKind k, int light) {
  for (size_t t = 0; t < ev.terms.size(); ++t)
    if (ev.terms[t].kind == k && (k == TermKind::Sum || ev.terms[t].light == light)) return t;
  throw std::runtime_error("no such term");
}

/// The double reference rounded to float, in makePasses order: a perfect float evaluator.
RenderOutput perfect(const Case& c) {
  const auto ev = ref::evaluateSamples<double>(c.scene.state, c.scene.eyeFromObject, c.samples, 1);
  RenderOutput o;
  for (const auto& v : ev.values) {
    std::vector<float> f(v.size());
    for (size_t i = 0; i < v.size(); ++i) f[i] = float(v[i]);
    o.passes.push_back(f);
  }
  return o;
}

size_t sampleWithLabel(const Case& c, const std::string& label) {
  for (size_t i = 0; i < c.notes.size(); ++i)
    if (c.notes[i].label == label) return i;
  throw std::runtime_error("no sample " + label + " in " + c.name);
}

// ---- the catalogue ---------------------------------------------------------------------

TEST(StabilityCatalogue, HasAtLeastThirtyWellFormedCases) {
  ASSERT_GE(cat().size(), 30u);
  std::set<std::string> names, groups;
  for (const Case& c : cat()) {
    EXPECT_TRUE(names.insert(c.name).second) << "duplicate " << c.name;
    groups.insert(c.group);
    ASSERT_GT(c.samples.size(), 0u) << c.name;
    ASSERT_EQ(c.notes.size(), c.samples.size()) << c.name;
    EXPECT_FALSE(c.axis.empty()) << c.name;
    std::set<std::pair<int, int>> px;
    for (size_t i = 0; i < c.samples.size(); ++i) {
      EXPECT_TRUE(px.insert({c.samples.px[i], c.samples.py[i]}).second) << c.name << " pixel reused";
      EXPECT_GE(c.samples.px[i], 0);
      EXPECT_LT(c.samples.px[i], c.scene.width);
      EXPECT_LT(c.samples.py[i], c.scene.height);
    }
    EXPECT_EQ(c.replayable, !c.scene_file.empty()) << c.name;
    if (!c.replayable) {
      EXPECT_FALSE(c.not_replayable_reason.empty()) << c.name;
    }
  }
  for (const char* g : {"exponents", "steps", "degenerate", "magnitudes", "attenuation", "transforms", "colours", "non-finite"})
    EXPECT_TRUE(groups.count(g)) << g;
}

// The tiny triangles land on their pixels: the projection maps each sample point to
// (px + 0.75, py + 0.75) and keeps clip z inside [-1, 1].
TEST(StabilityCatalogue, SamplesProjectOntoTheirPixels) {
  for (const Case& c : cat()) {
    const glm::mat4 mvp = glm::mat4(c.scene.clipFromEye) * glm::mat4(c.scene.eyeFromObject);  // float, as GL
    for (size_t i = 0; i < c.samples.size(); ++i) {
      const glm::vec4 p(c.samples.pos_obj[0][i], c.samples.pos_obj[1][i], c.samples.pos_obj[2][i], 1);
      if (!std::isfinite(p.z)) continue;
      const glm::vec4 clip = mvp * p;
      const double wx = (clip.x / clip.w + 1) * 0.5 * c.scene.width, wy = (clip.y / clip.w + 1) * 0.5 * c.scene.height;
      EXPECT_NEAR(wx, c.samples.px[i] + 0.75, 0.05) << c.name << " sample " << i;
      EXPECT_NEAR(wy, c.samples.py[i] + 0.75, 0.05) << c.name << " sample " << i;
      EXPECT_LE(std::abs(clip.z / clip.w), 1.0f) << c.name << " sample " << i;
    }
  }
}

// Samples are ON the hazards, exactly, where the spec's result is decided there.
TEST(StabilityCatalogue, SamplesSitExactlyOnTheHazards) {
  {
    const Case& c = byName("shininess-0");
    const auto& a = analysisOf(c.name);
    bool found = false;
    // Long double (scalar code): the double kernels may fuse a·c − a·c into an FMA and
    // leave its rounding error (~1e-17) where the exact value is 0.
    for (size_t i = 0; i < c.samples.size(); ++i)
      if (a.ld.n_dot_h[0][i] == 0 && a.ld.n_dot_vp[0][i] > 0) found = true;
    EXPECT_TRUE(found) << "no sample with n.h = 0 exactly and n.VP > 0 (0^0)";
  }
  {
    const Case& c = byName("step-n-dot-vp");
    const auto& a = analysisOf(c.name);
    bool zero = false;
    std::set<int> decades;
    for (size_t i = 0; i < c.samples.size(); ++i) {
      const double x = a.d.n_dot_vp[0][i];
      if (x == 0) zero = true;
      else decades.insert(int(std::lround(std::log10(std::abs(x)))) * (x > 0 ? 1 : -1));
    }
    EXPECT_TRUE(zero);
    for (int d = 2; d <= 8; ++d) {
      EXPECT_TRUE(decades.count(-d)) << "n.VP = +1e-" << d;
      EXPECT_TRUE(decades.count(d) || decades.count(-d));
    }
  }
  {
    const Case& c = byName("spot-cutoff-0");
    EXPECT_EQ(analysisOf(c.name).d.spot_cos[0][sampleWithLabel(c, "on axis")], 1.0);
  }
  {
    const Case& c = byName("spot-cutoff-90");
    EXPECT_EQ(analysisOf(c.name).d.spot_cos[0][sampleWithLabel(c, "d=0")], 0.0);
  }
  {
    // Graded distances to the 10-degree cone edge, down to 1e-8 (to within float placement).
    const Case& c = byName("spot-exponent-128-cone-edge");
    for (double d : {1e-2, 1e-4, 1e-6, 1e-8}) {
      bool in = false, out = false;
      for (const SampleNote& n : c.notes) {
        if (std::abs(n.axis - d) < 0.3 * d) in = true;
        if (std::abs(n.axis + d) < 0.3 * d) out = true;
      }
      EXPECT_TRUE(in && out) << "no samples at +-" << d;
    }
  }
  // Degenerate vectors exactly zero: the reference's intermediate is NaN (0/0), and
  // the analysis marks the terms built on it unspecified.
  for (const char* name : {"half-vector-zero-infinite", "half-vector-zero-local"}) {
    const Case& c = byName(name);
    const auto& a = analysisOf(name);
    const size_t i = 0;
    EXPECT_TRUE(std::isnan(a.d.n_dot_h[0][i])) << name;
    EXPECT_TRUE(a.undefined[termIndex(a.d, TermKind::Specular, 0)][i]) << name;
    EXPECT_FALSE(a.undefined[termIndex(a.d, TermKind::Diffuse, 0)][i]) << name << ": the diffuse term is defined";
    EXPECT_NE(c.notes[i].label.find("h=0"), std::string::npos);
  }
  {
    const auto& a = analysisOf("vertex-at-light");
    EXPECT_TRUE(a.undefined[termIndex(a.d, TermKind::Diffuse, 0)][0]);
    EXPECT_FALSE(a.undefined[termIndex(a.d, TermKind::Ambient, 0)][0]) << "the ambient term is 1/k0 there: defined";
  }
  {
    // |V| = 1e20 (float |V|^2 overflows) and 1e-20 (flushes) are both there.
    const Case& c = byName("magnitude-position");
    bool big = false, small = false;
    for (const SampleNote& n : c.notes) {
      big = big || std::abs(n.axis / 1e20 - 1) < 1e-6;
      small = small || std::abs(n.axis / 1e-20 - 1) < 1e-6;
    }
    EXPECT_TRUE(big && small);
  }
}

// ---- the reference's own stability -----------------------------------------------------------

TEST(StabilityReference, DoubleAgreesWithLongDoubleWhereDefined) {
  for (const Case& c : cat()) {
    const auto& a = analysisOf(c.name);
    const ReferenceCheck rc = referenceCheck(a);
    EXPECT_LE(rc.max_rel_diff, constants::kReferenceAgreement) << c.name << " at " << rc.worst;
    // Double and long double agree on which side of every step each sample lies, also
    // at the vertex exactly on the 90-degree cone edge: both take cos(90 deg) = 0 exactly
    // (ref::cosDegrees), where cos(x * pi/180) gives 6.1e-17 in double (outside) and
    // -5e-20 in long double (inside).
    EXPECT_EQ(rc.step_flips, 0u) << c.name << ": double and long double fall on different sides of a step";
    // Also where the double's own formula is known to lose digits (reference-limited
    // samples), its error stays far below what a float evaluator is allowed.
    EXPECT_LE(rc.max_diff_over_bound, 1e-3) << c.name;
    if (c.name != "spot-direction-zero" && c.name != "attenuation-zero") {
      EXPECT_GT(rc.compared, 0u) << c.name;
    }
  }
}

TEST(StabilityReference, FullyUnspecifiedCasesHaveNoDefinedValues) {
  for (const char* name : {"spot-direction-zero", "attenuation-zero"}) {
    const auto& a = analysisOf(name);
    for (const auto& term : a.undefined)
      for (uint8_t u : term) EXPECT_TRUE(u) << name;
  }
}

// ---- the verdict logic on synthetic outputs -------------------------------------------------

TEST(StabilityJudge, ThePerfectFloatEvaluatorIsNeverUnstable) {
  for (const Case& c : cat()) {
    const EvaluatorResult r = judge(c, analysisOf(c.name), perfect(c), "perfect", EvaluatorKind::Glsl);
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
  const EvaluatorResult r = judge(c, analysisOf(c.name), o, "nan", EvaluatorKind::Glsl);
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
  const EvaluatorResult r = judge(c, a, o, "pow00", EvaluatorKind::Glsl);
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
  const EvaluatorResult r = judge(c, a, o, "overflow", EvaluatorKind::Glsl);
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
  const EvaluatorResult r = judge(c, analysisOf(c.name), o, "clamp-first", EvaluatorKind::Glsl);
  EXPECT_EQ(r.verdict, Verdict::Deviation);
  ASSERT_FALSE(r.deviations.empty());
  EXPECT_NE(r.deviations[0].find("clamped"), std::string::npos);
}

TEST(StabilityJudge, UnspecifiedValuesAreReportedNotJudged) {
  const Case& c = byName("attenuation-zero");
  RenderOutput o = perfect(c);
  for (auto& p : o.passes)
    for (float& v : p) v = 12345.0f;  // anything goes
  const EvaluatorResult r = judge(c, analysisOf(c.name), o, "anything", EvaluatorKind::Glsl);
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
    const EvaluatorResult r = judge(c, analysisOf(name), o, rf->id(), rf->kind());
    EXPECT_EQ(r.verdict, Verdict::Ok) << name << " err/B " << r.max_error_over_bound;
  }
}

// ---- the robust GLSL variant, as text -----------------------------------------------------------

TEST(StabilityRobustGlsl, UsesScaledNormsAndGuardedPow) {
  const Case& c = byName("magnitude-position");
  GlslOptions plain, robust;
  robust.robust = true;
  const GlslProgramSource p = generateGlsl(c.scene.state, plain), r = generateGlsl(c.scene.state, robust);
  EXPECT_NE(p.key, r.key);
  EXPECT_EQ(p.vertex.find("maxAbs3"), std::string::npos);
  EXPECT_NE(r.vertex.find("float maxAbs3(vec3 v)"), std::string::npos);
  EXPECT_NE(r.vertex.find("vec3 s = v / m;"), std::string::npos);
  EXPECT_LT(r.vertex.find("float maxAbs3"), r.vertex.find("vec3 normalizeVec"));  // helpers first
  // One definition of each twin.
  size_t count = 0;
  for (size_t at = r.vertex.find("vec3 normalizeVec("); at != std::string::npos; at = r.vertex.find("vec3 normalizeVec(", at + 1))
    ++count;
  EXPECT_EQ(count, 1u);
  const GlslProgramSource s0 = generateGlsl(byName("shininess-0").scene.state, robust);
  EXPECT_NE(s0.vertex.find("if (!(n_dot_x_clamped > 0.0)) return 0.0;"), std::string::npos);
  GlslOptions bug;
  bug.bug = GlslBug::UnguardedPow;
  const GlslProgramSource b0 = generateGlsl(byName("shininess-0").scene.state, bug);
  EXPECT_NE(b0.vertex.find("specularFactorUnguarded("), std::string::npos);
  EXPECT_EQ(b0.vertex.find("float specularFactor("), std::string::npos);
}

// ---- scene files ------------------------------------------------------------------------------

fs::path tempDir(const std::string& tag) {
  const fs::path d = fs::temp_directory_path() / ("glp-stability-" + tag + "-" + std::to_string(::getpid()));
  fs::create_directories(d / "meshes");
  return d;
}

void write(const fs::path& p, const std::string& s) {
  std::ofstream f(p, std::ios::binary);
  f << s;
}

TEST(StabilityScenes, ReplayableCasesRoundTripThroughTheSceneFormat) {
  const fs::path dir = tempDir("scenes");
  size_t replayable = 0;
  for (const Case& c : cat()) {
    if (!c.replayable) {
      EXPECT_THROW(sceneFiles(c, "x.json"), std::invalid_argument);
      continue;
    }
    ++replayable;
    const auto [scene, mesh] = sceneFiles(c, "meshes/" + c.name + ".json");
    write(dir / (c.name + ".json"), scene);
    write(dir / "meshes" / (c.name + ".json"), mesh);
    std::vector<Scene> loaded;
    ASSERT_NO_THROW(loaded = loadSceneFile((dir / (c.name + ".json")).string())) << c.name;
    ASSERT_EQ(loaded.size(), 1u);
    const Scene& s = loaded[0];
    EXPECT_EQ(s.width, c.scene.width);
    EXPECT_EQ(s.height, c.scene.height);
    EXPECT_EQ(s.eyeFromObject, c.scene.eyeFromObject) << c.name;
    EXPECT_EQ(s.clipFromEye, c.scene.clipFromEye) << c.name;
    EXPECT_EQ(s.state.eyeFromLight, c.scene.state.eyeFromLight) << c.name;
    for (int i = 0; i < kMaxLights; ++i) {
      const Light &a = s.state.lights[size_t(i)], &b = c.scene.state.lights[size_t(i)];
      ASSERT_EQ(a.enabled, b.enabled) << c.name;
      if (!a.enabled) continue;
      EXPECT_EQ(a.position, b.position) << c.name;
      EXPECT_EQ(a.diffuse, b.diffuse) << c.name;
      EXPECT_EQ(a.spot_cutoff, b.spot_cutoff) << c.name;
      EXPECT_EQ(a.quadratic_attenuation, b.quadratic_attenuation) << c.name;
    }
    EXPECT_EQ(s.state.front.shininess, c.scene.state.front.shininess);
    EXPECT_EQ(s.state.front.diffuse, c.scene.state.front.diffuse);
    EXPECT_EQ(s.state.normalize, c.scene.state.normalize);
    EXPECT_EQ(s.state.model.local_viewer, c.scene.state.model.local_viewer);
    // `run` rasterizes the same samples back: same pixels, depth, normal and colour
    // exactly, x and y to within a float ULP or two.
    const SampleSet r = rasterizeSamples(s.mesh, s.eyeFromObject, s.clipFromEye, s.width, s.height);
    ASSERT_EQ(r.size(), c.samples.size()) << c.name;
    std::map<std::pair<int, int>, size_t> at;
    for (size_t i = 0; i < r.size(); ++i) at[{r.px[i], r.py[i]}] = i;
    for (size_t i = 0; i < c.samples.size(); ++i) {
      auto it = at.find({c.samples.px[i], c.samples.py[i]});
      ASSERT_NE(it, at.end()) << c.name << " sample " << i;
      const size_t j = it->second;
      for (int k = 0; k < 3; ++k) EXPECT_EQ(r.nrm_obj[k][j], c.samples.nrm_obj[k][i]) << c.name << " sample " << i;
      // Eye positions: x and y within a thousandth of a pixel, depth to float precision.
      const dvec3 vr(s.eyeFromObject * dvec4(r.pos_obj[0][j], r.pos_obj[1][j], r.pos_obj[2][j], 1.0));
      const dvec3 vc(s.eyeFromObject * dvec4(c.samples.pos_obj[0][i], c.samples.pos_obj[1][i], c.samples.pos_obj[2][i], 1.0));
      const double px_x = 2.0 / (s.width * s.clipFromEye[0][0]), px_y = 2.0 / (s.height * s.clipFromEye[1][1]);
      EXPECT_LE(std::abs(vr.x - vc.x), 1e-3 * px_x) << c.name << " sample " << i;
      EXPECT_LE(std::abs(vr.y - vc.y), 1e-3 * px_y) << c.name << " sample " << i;
      EXPECT_LE(std::abs(vr.z - vc.z), 4 * FLT_EPSILON * std::abs(vc.z) + 1e3 * FLT_EPSILON * (px_x + px_y) + FLT_MIN)
          << c.name << " sample " << i;
      for (int k = 0; k < 4; ++k) EXPECT_EQ(r.color[k][j], c.samples.color[k][i]) << c.name;
      EXPECT_EQ(r.front_facing[j], c.samples.front_facing[i]) << c.name;
    }
  }
  EXPECT_GE(replayable, 25u);
  fs::remove_all(dir);
}

// The checked-in scenes/stability files are what the catalogue writes.
TEST(StabilityScenes, CheckedInFilesAreCurrent) {
  const fs::path dir = fs::path(GLP_SOURCE_DIR) / "scenes" / "stability";
  for (const Case& c : cat()) {
    if (!c.replayable) continue;
    const auto [scene, mesh] = sceneFiles(c, "meshes/" + c.name + ".json");
    std::ifstream fs_(dir / (c.name + ".json")), fm(dir / "meshes" / (c.name + ".json"));
    ASSERT_TRUE(fs_ && fm) << (dir / (c.name + ".json")) << " is missing: run `glparity stability --write-scenes "
                           << dir.string() << "`";
    std::stringstream a, b;
    a << fs_.rdbuf();
    b << fm.rdbuf();
    EXPECT_EQ(a.str(), scene) << c.name << " is stale: run `glparity stability --write-scenes " << dir.string() << "`";
    EXPECT_EQ(b.str(), mesh) << c.name;
  }
}

// ---- Mesa: the verdicts whose behaviour is known, and the robust repairs -----------------------

class StabilityGl : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    for (auto& b : makeFixedFunctionBackends())
      if (b->id() == "ff-osmesa-llvmpipe" || (b->id() == "ff-egl-llvmpipe" && !ff_)) ff_ = std::move(b);
    GlslOptions o;
    o.stage = GlslOptions::Stage::PerVertex;
    plain_ = std::make_unique<GlslBackend>(o, "llvmpipe");
    o.robust = true;
    robust_ = std::make_unique<GlslBackend>(o, "llvmpipe");
    o.robust = false;
    o.bug = GlslBug::UnguardedPow;
    unguarded_ = std::make_unique<GlslBackend>(o, "llvmpipe");
    o.robust = true;
    robust_unguarded_ = std::make_unique<GlslBackend>(o, "llvmpipe");
    if (auto why = plain_->unavailableReason()) {
      skip_ = "glsl on llvmpipe unavailable: " + *why;
      return;
    }
    std::vector<Case> cases;
    for (const char* n : {"shininess-0", "shininess-0-attenuated", "magnitude-position", "vertex-at-light",
                          "magnitude-light-position", "attenuation-k2d2-overflow", "shininess-128"})
      cases.push_back(byName(n));
    std::vector<Backend*> bs{plain_.get(), robust_.get(), unguarded_.get(), robust_unguarded_.get()};
    if (ff_ && !ff_->unavailableReason()) bs.push_back(ff_.get());
    Options opt;
    results_ = runCatalogue(cases, bs, opt);
  }
  static void TearDownTestSuite() {
    ff_.reset();
    plain_.reset();
    robust_.reset();
    unguarded_.reset();
    robust_unguarded_.reset();
    results_.clear();
  }
  void SetUp() override {
    if (!skip_.empty()) GLP_SKIP_WITHOUT_GL(skip_);
  }
  static const EvaluatorResult* result(const std::string& c, const std::string& id) {
    for (const CaseResult& r : results_)
      if (r.name == c)
        for (const EvaluatorResult& e : r.evaluators)
          if (e.id == id) return &e;
    return nullptr;
  }
  static inline std::unique_ptr<Backend> ff_, plain_, robust_, unguarded_, robust_unguarded_;
  static inline std::vector<CaseResult> results_;
  static inline std::string skip_;
};

TEST_F(StabilityGl, LlvmpipePowZeroZeroIsADeviationAndTheGuardRepairsIt) {
  const EvaluatorResult* u = result("shininess-0", "glsl-vertex-llvmpipe+bug-unguarded-pow");
  ASSERT_TRUE(u);
  EXPECT_EQ(u->verdict, Verdict::Deviation) << verdictName(u->verdict);
  ASSERT_FALSE(u->deviations.empty());
  EXPECT_NE(u->deviations[0].find("0^0 = 1"), std::string::npos);
  // Named as the core check names it.
  EXPECT_EQ(u->deviation_names, std::vector<std::string>{"llvmpipe-pow-0-0"});
  // The robust variant's guard: pow(0, 0) never reaches llvmpipe.
  const EvaluatorResult* r = result("shininess-0", "glsl-vertex-robust-llvmpipe");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->verdict, Verdict::Ok) << verdictName(r->verdict);
  const EvaluatorResult* p = result("shininess-0", "glsl-vertex-llvmpipe");
  ASSERT_TRUE(p);
  EXPECT_EQ(p->verdict, Verdict::Ok) << "the project's plain GLSL already guards x^0";
}

TEST_F(StabilityGl, MesaFixedFunctionShininessZeroWithAttenuationIsADeviation) {
  if (!ff_ || ff_->unavailableReason()) GLP_SKIP_WITHOUT_GL("no fixed-function llvmpipe evaluator");
  // ffvertex issues LIT with n.VP in the exponent slot: (n.VP)^(n.VP) instead of 1.
  const EvaluatorResult* f = result("shininess-0-attenuated", ff_->id());
  ASSERT_TRUE(f);
  EXPECT_EQ(f->verdict, Verdict::Deviation) << verdictName(f->verdict);
  EXPECT_EQ(f->deviation_names, std::vector<std::string>{"mesa-ff-shininess0-lit-exponent"});
  const EvaluatorResult* d = result("shininess-0", ff_->id());
  ASSERT_TRUE(d);
  EXPECT_EQ(d->verdict, Verdict::Ok) << "a directional light takes the special-cased path";
}

TEST_F(StabilityGl, FloatOverflowOfTheSquaredLengthIsCaughtAndRepaired) {
  const CaseResult* c = nullptr;
  for (const CaseResult& r : results_)
    if (r.name == "magnitude-position") c = &r;
  ASSERT_TRUE(c);
  size_t big = c->samples;
  for (size_t i = 0; i < c->samples; ++i)
    if (std::abs(c->notes[i].axis / 1e20 - 1) < 1e-6) big = i;
  ASSERT_LT(big, c->samples);
  const EvaluatorResult* p = result("magnitude-position", "glsl-vertex-llvmpipe");
  const EvaluatorResult* r = result("magnitude-position", "glsl-vertex-robust-llvmpipe");
  ASSERT_TRUE(p && r);
  const Verdict pv = p->sample_verdict[big];
  EXPECT_TRUE(pv == Verdict::Unstable || pv == Verdict::NonFinite) << verdictName(pv);
  EXPECT_TRUE(p->verdict == Verdict::Unstable || p->verdict == Verdict::NonFinite);
  EXPECT_EQ(r->sample_verdict[big], Verdict::Ok) << verdictName(r->sample_verdict[big]);
  EXPECT_EQ(r->verdict, Verdict::Ok) << verdictName(r->verdict);
}

TEST_F(StabilityGl, TheRobustVariantRepairsTheMagnitudeCases) {
  const std::vector<RobustPair> pairs = compareRobust(results_);
  const RobustPair* pr = nullptr;
  for (const RobustPair& p : pairs)
    if (p.plain == "glsl-vertex-llvmpipe") pr = &p;
  ASSERT_TRUE(pr);
  for (const char* n : {"magnitude-position", "vertex-at-light", "magnitude-light-position", "attenuation-k2d2-overflow"})
    EXPECT_NE(std::find(pr->repaired.begin(), pr->repaired.end(), n), pr->repaired.end()) << n;
  EXPECT_TRUE(pr->regressed.empty());
  const EvaluatorResult* r = result("shininess-128", "glsl-vertex-robust-llvmpipe");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->verdict, Verdict::Ok) << "robustness costs no accuracy on an ordinary case";
  // The guard also repairs the planted unguarded pow.
  const EvaluatorResult* ru = result("shininess-0", "glsl-vertex-robust-llvmpipe+bug-unguarded-pow");
  ASSERT_TRUE(ru);
  EXPECT_EQ(ru->verdict, Verdict::Deviation) << "the planted bug bypasses the guarded twin: it stays a deviation";
}

// ---- the command --------------------------------------------------------------------------------

std::string runCli(const std::string& args, int* status) {
  const test::CliRun r = test::glparity(args);
  *status = r.code;
  return r.out;
}

TEST(StabilityCli, WritesJsonPlotsAndTables) {
  const fs::path dir = tempDir("cli");
  int st = -1;
  const std::string out = runCli("stability --backends reference-float --cases 'shininess-*,magnitude-position' --out '" +
                                     dir.string() + "' --json '" + (dir / "s.json").string() + "'",
                                 &st);
  EXPECT_EQ(st, 0) << out;
  EXPECT_NE(out.find("shininess-0"), std::string::npos) << out;
  std::ifstream f(dir / "s.json");
  ASSERT_TRUE(f);
  const nlohmann::json j = nlohmann::json::parse(f);
  EXPECT_EQ(j["command"], "stability");
  EXPECT_EQ(j["cases"].size(), 7u);
  EXPECT_EQ(j["verdicts"]["shininess-1"]["reference-float"], "ok");
  EXPECT_TRUE(fs::exists(dir / "stability" / "plots" / "error_vs_shininess.dat"));
  EXPECT_TRUE(fs::exists(dir / "stability" / "plots" / "error_vs_position_magnitude.gp"));
  EXPECT_TRUE(fs::exists(dir / "stability" / "magnitude-position.tsv"));
  EXPECT_NE(out.find("plot"), std::string::npos) << "a line about the plots (PNG or why not)";
  fs::remove_all(dir);
}

// The whole catalogue with the default evaluators, as CI runs it: the reference agrees
// with itself (exit 0) and the verdicts whose behaviour is known come out.
TEST(StabilityCli, WholeCatalogueWithTheDefaultEvaluators) {
  {
    GlslOptions o;
    GlslBackend probe(o, "llvmpipe");
    if (auto why = probe.unavailableReason()) GLP_SKIP_WITHOUT_GL("glsl on llvmpipe unavailable: " << *why);
  }
  const fs::path dir = tempDir("whole");
  int st = -1;
  const std::string out =
      runCli("stability --no-cost --out '" + dir.string() + "' --json '" + (dir / "s.json").string() + "'", &st);
  EXPECT_EQ(st, 0) << out;
  std::ifstream f(dir / "s.json");
  ASSERT_TRUE(f) << out;
  const nlohmann::json j = nlohmann::json::parse(f);
  ASSERT_GE(j["cases"].size(), 30u);
  for (const auto& c : j["cases"]) {
    const auto& r = c["reference"]["max_rel_diff_double_vs_long_double"];
    ASSERT_TRUE(r.is_number()) << c["name"];
    EXPECT_LE(r.get<double>(), constants::kReferenceAgreement) << c["name"];
  }
  const auto& v = j["verdicts"];
  const std::string ff = v["shininess-0"].contains("ff-osmesa-llvmpipe") ? "ff-osmesa-llvmpipe" : "ff-egl-llvmpipe";
  if (v["shininess-0"].contains(ff) && v["shininess-0"][ff] != "skip") {
    EXPECT_EQ(v["shininess-0"][ff], "ok");
    EXPECT_EQ(v["shininess-0-attenuated"][ff], "deviation");
    for (const auto& c : j["cases"])
      if (c["name"] == "shininess-0-attenuated")
        for (const auto& e : c["evaluators"])
          if (e["id"] == ff) {
            EXPECT_EQ(e["deviation_names"], nlohmann::json::array({"mesa-ff-shininess0-lit-exponent"}));
          }
  }
  for (const char* c : {"magnitude-position", "magnitude-light-position", "magnitude-light-direction", "vertex-at-light"}) {
    const std::string plain = v[c]["glsl-vertex-llvmpipe"], robust = v[c]["glsl-vertex-robust-llvmpipe"];
    EXPECT_TRUE(plain == "unstable" || plain == "non-finite") << c << ": " << plain;
    EXPECT_EQ(robust, "ok") << c;
  }
  EXPECT_EQ(v["shininess-128"]["reference-float"], "ok");
  EXPECT_EQ(v["spot-direction-zero"]["glsl-vertex-llvmpipe"], "undefined");
  ASSERT_FALSE(j["robust"].empty());
  const auto& rp = j["robust"][0];
  EXPECT_EQ(rp["plain"], "glsl-vertex-llvmpipe");
  EXPECT_TRUE(rp["regressed"].empty()) << rp.dump();
  EXPECT_GE(rp["repaired"].size(), 4u) << rp.dump();
  fs::remove_all(dir);
}

// The planted unguarded pow is selectable like every planted bug (`glparity backends`
// lists it), and `stability` reports it as the named llvmpipe deviation while the
// shipped GLSL is ok on the same case.
TEST(StabilityCli, PlantedUnguardedPowIsTheNamedLlvmpipeDeviation) {
  {
    GlslOptions o;
    GlslBackend probe(o, "llvmpipe");
    if (auto why = probe.unavailableReason()) GLP_SKIP_WITHOUT_GL("glsl on llvmpipe unavailable: " << *why);
  }
  int st = -1;
  const std::string listing = runCli("backends", &st);
  EXPECT_NE(listing.find("unguarded-pow"), std::string::npos) << listing;
  const fs::path dir = tempDir("unguarded");
  const std::string out = runCli("stability --backends glsl-vertex-llvmpipe+bug-unguarded-pow,glsl-vertex-llvmpipe "
                                 "--cases shininess-0 --no-images --no-cost --json '" + (dir / "s.json").string() + "'",
                                 &st);
  EXPECT_EQ(st, 0) << out;
  std::ifstream f(dir / "s.json");
  ASSERT_TRUE(f) << out;
  const nlohmann::json j = nlohmann::json::parse(f);
  EXPECT_EQ(j["verdicts"]["shininess-0"]["glsl-vertex-llvmpipe+bug-unguarded-pow"], "deviation") << out;
  EXPECT_EQ(j["verdicts"]["shininess-0"]["glsl-vertex-llvmpipe"], "ok") << out;
  bool named = false;
  for (const auto& c : j["cases"])
    for (const auto& e : c["evaluators"])
      if (e["id"] == "glsl-vertex-llvmpipe+bug-unguarded-pow")
        for (const auto& n : e["deviation_names"]) named = named || n == "llvmpipe-pow-0-0";
  EXPECT_TRUE(named) << out;
  EXPECT_NE(out.find("known deviation: llvmpipe-pow-0-0"), std::string::npos) << out;
  fs::remove_all(dir);
}

TEST(StabilityCli, BadCaseGlobIsBadInput) {
  int st = -1;
  runCli("stability --backends reference-float --cases no-such-case --no-images", &st);
  EXPECT_EQ(st, 2);
}

}  // namespace
}  // namespace glp::stability
