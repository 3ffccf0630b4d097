// The vectorized reference kernel is bit-identical to evaluate() per sample;
// the uber-shader variant agrees with the reference like the specialized GLSL; the
// timing mode of the evaluators; `glparity timing` (table, CSV, JSON, plot).
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <thread>
#include <typeinfo>

#include <gtest/gtest.h>

#include "cli_run.hpp"
#include <nlohmann/json.hpp>

#include "gl/backend_fixed.hpp"
#include "gl/backend_glsl.hpp"
#include "judge/check.hpp"
#include "judge/compare.hpp"
#include "core/errors.hpp"
#include "reference/evaluate_samples_detail.hpp"
#include "gl_skip.hpp"
#include "glsl/glsl_generator.hpp"
#include "core/scene.hpp"
#include "tools/timing/timing.hpp"

namespace glp {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> corpusFiles() {
  std::vector<std::string> v = {std::string(GLP_SOURCE_DIR) + "/scenes/default.json"};
  for (auto& e : fs::directory_iterator(fs::path(GLP_TEST_DIR) / "scenes"))
    if (e.path().extension() == ".json" && e.path().filename() != "known_deviations.json") v.push_back(e.path());
  std::sort(v.begin(), v.end());
  return v;
}

/// Same bits (NaN equals NaN: a NaN's payload depends on operand order, which the
/// compiler may swap in commutative operations).
template <class T> bool sameBits(T a, T b) {
  if (std::isnan(a) && std::isnan(b)) return true;
  return std::memcmp(&a, &b, std::is_same_v<T, long double> ? 10 : sizeof(T)) == 0;
}

template <class T>
::testing::AssertionResult identical(const ref::SampleEvaluation<T>& a, const ref::SampleEvaluation<T>& b) {
  if (!(a.terms == b.terms) || a.lights != b.lights || a.values.size() != b.values.size())
    return ::testing::AssertionFailure() << "different terms or lights";
  auto cmp = [&](const std::vector<std::vector<T>>& x, const std::vector<std::vector<T>>& y,
                 const char* what) -> ::testing::AssertionResult {
    if (x.size() != y.size()) return ::testing::AssertionFailure() << what << ": different sizes";
    for (size_t t = 0; t < x.size(); ++t) {
      if (x[t].size() != y[t].size()) return ::testing::AssertionFailure() << what << "[" << t << "]: sizes";
      for (size_t i = 0; i < x[t].size(); ++i)
        if (!sameBits(x[t][i], y[t][i]))
          return ::testing::AssertionFailure() << what << "[" << t << "][" << i << "]: " << double(x[t][i])
                                               << " vs " << double(y[t][i]);
    }
    return ::testing::AssertionSuccess();
  };
  for (auto r : {cmp(a.values, b.values, "values"), cmp(a.n_dot_vp, b.n_dot_vp, "n_dot_vp"),
                 cmp(a.n_dot_h, b.n_dot_h, "n_dot_h"), cmp(a.spot_cos, b.spot_cos, "spot_cos")})
    if (!r) return r;
  return ::testing::AssertionSuccess();
}

template <class T> void expectKernelMatches(const Scene& s, const SampleSet& samples, const std::string& what) {
  const auto slow = ref::evaluateSamplesPerSample<T>(s.state, s.eyeFromObject, samples);
  for (unsigned threads : {1u, 0u})
    EXPECT_TRUE(identical(ref::evaluateSamples<T>(s.state, s.eyeFromObject, samples, threads), slow))
        << what << " (" << typeid(T).name() << ", threads " << threads << ")";
}

TEST(ReferenceKernel, BitIdenticalToEvaluatePerSampleOnTheCorpus) {
  for (const std::string& f : corpusFiles()) {
    for (const Scene& s : loadSceneFile(f)) {
      const SampleSet samples = rasterizeSamples(s.mesh, s.eyeFromObject, s.clipFromEye, s.width, s.height);
      expectKernelMatches<float>(s, samples, s.name);
      expectKernelMatches<double>(s, samples, s.name);
      expectKernelMatches<long double>(s, samples, s.name);
    }
  }
}

/// Random states (every feature) and random samples with special values.
TEST(ReferenceKernel, BitIdenticalOnRandomStatesAndSpecialValues) {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> u(-2, 2);
  std::uniform_real_distribution<double> c01(0, 1);
  auto coin = [&](double p) { return std::bernoulli_distribution(p)(rng); };
  const float specials[] = {0.0f, -0.0f, 1e-30f, -1e-30f, 1e30f, std::numeric_limits<float>::infinity(),
                            std::numeric_limits<float>::quiet_NaN(), 1.0f, -1.0f, 1e-45f};
  for (int trial = 0; trial < 60; ++trial) {
    Scene s;
    s.name = "random-" + std::to_string(trial);
    LightingState& st = s.state;
    st = defaultLightingState();
    st.model.local_viewer = coin(0.5);
    st.model.two_side = coin(0.5);
    st.model.separate_specular = coin(0.5);
    st.normalize = coin(0.5);
    st.rescale_normal = coin(0.5);
    st.clamp_color = coin(0.7);
    st.specular_model = coin(0.5) ? SpecularModel::Phong : SpecularModel::Blinn;
    st.color_material.enabled = coin(0.5);
    st.color_material.face = std::array{Face::Front, Face::Back, Face::FrontAndBack}[rng() % 3];
    st.color_material.mode = ColorMaterialMode(rng() % 5);
    auto color = [&](double zero_p) { return coin(zero_p) ? dvec4(0, 0, 0, 1) : dvec4(c01(rng), c01(rng), c01(rng), c01(rng)); };
    for (Material* m : {&st.front, &st.back}) {
      m->ambient = color(0.2);
      m->diffuse = color(0.2);
      m->specular = color(0.3);
      m->emission = color(0.6);
      m->shininess = coin(0.2) ? 0.0 : std::floor(c01(rng) * 128);
    }
    st.model.ambient = color(0.4);
    for (int i = 0; i < kMaxLights; ++i) {
      Light& L = st.lights[i];
      L.enabled = coin(0.5);
      L.ambient = color(0.4);
      L.diffuse = color(0.2);
      L.specular = color(0.3);
      L.position = dvec4(u(rng), u(rng), u(rng), coin(0.5) ? 0.0 : (coin(0.8) ? 1.0 : 2.5));
      L.spot_direction = dvec3(u(rng), u(rng), u(rng));
      L.spot_cutoff = coin(0.5) ? 180.0 : std::floor(c01(rng) * 90);
      L.spot_exponent = coin(0.3) ? 0.0 : std::floor(c01(rng) * 128);
      L.constant_attenuation = coin(0.5) ? 1.0 : c01(rng);
      L.linear_attenuation = coin(0.5) ? 0.0 : c01(rng);
      L.quadratic_attenuation = coin(0.5) ? 0.0 : c01(rng);
    }
    glm::dmat4 m(1.0);
    for (int cc = 0; cc < 4; ++cc)
      for (int r = 0; r < 3; ++r) m[cc][r] = (cc == r ? 1.0 : 0.0) + 0.3 * u(rng);
    if (coin(0.3)) m[2][3] = 0.1 * u(rng);  // projective modelview: w != 1
    s.eyeFromObject = m;
    st.eyeFromLight = coin(0.5) ? glm::dmat4(1.0) : m;

    SampleSet samples;
    const size_t n = 1 + rng() % 700;  // not a multiple of the block
    samples.resize(n);
    for (size_t i = 0; i < n; ++i) {
      for (int k = 0; k < 3; ++k) {
        samples.pos_obj[k][i] = float(u(rng));
        samples.nrm_obj[k][i] = float(u(rng));
      }
      for (int k = 0; k < 4; ++k) samples.color[k][i] = float(c01(rng));
      if (coin(0.05)) samples.pos_obj[rng() % 3][i] = specials[rng() % 10];
      if (coin(0.05)) samples.nrm_obj[rng() % 3][i] = specials[rng() % 10];
      if (coin(0.02))
        for (int k = 0; k < 3; ++k) samples.nrm_obj[k][i] = 0;
      if (coin(0.05)) samples.color[rng() % 4][i] = specials[rng() % 10];
      samples.front_facing[i] = coin(0.5) ? 1 : 0;
    }
    expectKernelMatches<float>(s, samples, s.name);
    expectKernelMatches<double>(s, samples, s.name);
    expectKernelMatches<long double>(s, samples, s.name);
  }
}

TEST(ReferenceKernel, ConcurrentCallersGetTheSameResults) {
  const Scene s = loadSceneFile(std::string(GLP_SOURCE_DIR) + "/scenes/default.json").back();
  const SampleSet samples = rasterizeSamples(s.mesh, s.eyeFromObject, s.clipFromEye, s.width, s.height);
  const auto expect = ref::evaluateSamplesPerSample<double>(s.state, s.eyeFromObject, samples);
  std::vector<std::thread> th;
  std::array<bool, 4> ok{};
  for (int t = 0; t < 4; ++t)
    th.emplace_back([&, t] {
      bool all = true;
      for (int k = 0; k < 5; ++k)
        all = all && bool(identical(ref::evaluateSamples<double>(s.state, s.eyeFromObject, samples), expect));
      ok[size_t(t)] = all;
    });
  for (auto& x : th) x.join();
  for (bool b : ok) EXPECT_TRUE(b);
}

TEST(Timing, ParetoFront) {
  const std::vector<double> x = {1, 2, 3, 4, 2, NAN};
  const std::vector<double> y = {5, 3, 3, 1, 4, 0};
  // (1,5) fastest, (2,3) dominates (3,3) and (2,4), (4,1) most accurate; NaN never.
  EXPECT_EQ(timing::paretoFront(x, y), (std::vector<size_t>{0, 1, 3}));
  EXPECT_EQ(timing::paretoFront({1, 1}, {2, 2}), (std::vector<size_t>{0, 1}));  // ties both kept
}

/// One uber program for every state of the corpus, and every uniform it declares has a
/// value for every pass. (This once failed with "no value for u_rescale" in one build
/// directory only: its glsl_uniforms.cpp.o had been compiled from the file as it was
/// just before the uber-shader switches were saved, mid-compile, so the object was newer
/// than the source and make never rebuilt it. The source was always right.)
TEST(UberShader, OneProgramForEveryStateWithEveryUniformValued) {
  std::string key;
  for (const std::string& f : corpusFiles()) {
    for (const Scene& s : loadSceneFile(f)) {
      for (GlslOptions::Stage stage : {GlslOptions::Stage::PerVertex, GlslOptions::Stage::PerFragment}) {
        GlslOptions o;
        o.stage = stage;
        o.uber = true;
        const GlslProgramSource p = generateGlsl(s.state, o);
        if (stage == GlslOptions::Stage::PerVertex) {
          if (key.empty()) key = p.key;
          EXPECT_EQ(p.key, key) << s.name;
        }
        for (const Pass& pass : makePasses(s.state))
          EXPECT_NO_THROW(glslUniformValues(p, pass.state, s.eyeFromObject, s.clipFromEye, pass.clamp)) << s.name;
      }
    }
  }
  GlslOptions smooth;
  smooth.uber = true;
  smooth.interpolation = GlslOptions::Interpolation::Smooth;
  EXPECT_THROW(generateGlsl(defaultLightingState(), smooth), std::invalid_argument);
}

/// The uber-shader lights only what a pass needs: its u_L slots hold the enabled
/// lights with some non-zero colour in that pass, in index order, and u_nlights counts
/// them, so a term pass loops once and the emission pass not at all.
TEST(UberShader, APassLoopsOverTheLightsItNeedsOnly) {
  LightingState st = defaultLightingState();
  st.lights[0].enabled = false;
  for (int i : {1, 4, 6}) {
    st.lights[i].enabled = true;
    st.lights[i].diffuse = dvec4(0.5, 0.25, 0.125, 1);
    st.lights[i].position = dvec4(i, 1, 2, 1);
  }
  st.lights[6].ambient = st.lights[6].diffuse = st.lights[6].specular = dvec4(0, 0, 0, 1);  // enabled, dark
  st.front.emission = dvec4(0.1, 0.2, 0.3, 1);
  GlslOptions o;
  o.uber = true;
  const GlslProgramSource p = generateGlsl(st, o);
  const dmat4 eye(1.0), clip(1.0);
  auto value = [](const std::vector<GlslUniformValue>& vs, const std::string& name) {
    for (const GlslUniformValue& v : vs)
      if (v.name == name) return v.value;
    ADD_FAILURE() << "no uniform " << name;
    return std::vector<float>{};
  };
  std::map<std::string, int> nlights;
  for (const Pass& pass : makePasses(st)) {
    const std::vector<GlslUniformValue> vs = glslUniformValues(p, pass.state, eye, clip, pass.clamp);
    nlights[pass.term.label()] = int(value(vs, "u_nlights").at(0));
    if (pass.term.light >= 0) {  // the one slot is this light: its eye-space position
      const std::vector<float> pos = value(vs, "u_L[0].position");
      ASSERT_EQ(pos.size(), 4u);
      EXPECT_EQ(pos[0], float(pass.term.light)) << pass.term.label();
    }
  }
  ASSERT_EQ(nlights.count("emission") + nlights.count("light1.diffuse") + nlights.count("light4.diffuse"), 3u);
  EXPECT_EQ(nlights["emission"], 0);
  EXPECT_EQ(nlights["light1.diffuse"], 1);
  EXPECT_EQ(nlights["light4.diffuse"], 1);
  EXPECT_EQ(nlights["sum"], 2);  // lights 1 and 4; not the dark 6
  EXPECT_EQ(nlights.count("light6.diffuse"), 0u);
  EXPECT_NE(p.vertex.find("for (int i = 0; i < u_nlights; ++i)"), std::string::npos);
}

/// The uber-shader passes the corpus within the derived tolerance wherever the
/// specialized program of the same stage does (same status per term).
TEST(UberShader, AgreesWithTheReferenceLikeTheSpecializedProgram) {
  auto uber = makeUberGlslBackends();
  if (uber.empty()) GTEST_SKIP() << "built without EGL";
  if (auto why = uber[0]->unavailableReason()) GLP_SKIP_WITHOUT_GL(*why);
  GlslBackend spec_v(GlslOptions::Stage::PerVertex, "llvmpipe"), spec_f(GlslOptions::Stage::PerFragment, "llvmpipe");
  std::vector<Backend*> backends = {&spec_v, uber[0].get(), &spec_f, uber[1].get()};
  for (const std::string& f : corpusFiles()) {
    for (const Scene& s : loadSceneFile(f)) {
      const CaseResult cr = checkScene(s, backends, CheckOptions{});
      std::map<std::pair<std::string, std::string>, std::string> status;  // (backend, term) -> status
      for (const TermComparison& t : cr.results) status[{t.backend, t.term.label()}] = outcomeName(t.status);
      for (const TermComparison& t : cr.results) {
        if (t.backend.find("-uber-") == std::string::npos) continue;
        const std::string spec = t.backend.rfind("glsl-vertex", 0) == 0 ? "glsl-vertex-llvmpipe" : "glsl-fragment-llvmpipe";
        const std::string expected = status[std::make_pair(spec, t.term.label())];
        EXPECT_EQ(outcomeName(t.status), expected)
            << s.name << " " << t.backend << " " << t.term.label() << ": max_abs " << t.max_abs << " tolerance "
            << t.tolerance.maxAbs() << " " << t.reason;
      }
    }
  }
}

/// Timing mode: the repeated frames come back, and the results are those of a plain render.
TEST(TimingMode, RepeatedFramesInTheSameContextLeaveTheResultsAlone) {
  const Scene s = loadSceneFile(std::string(GLP_TEST_DIR) + "/scenes/positional.json").front();
  const SampleSet samples = rasterizeSamples(s.mesh, s.eyeFromObject, s.clipFromEye, s.width, s.height);
  const std::vector<Pass> passes = makePasses(s.state);
  std::vector<std::unique_ptr<Backend>> bs;
  for (auto& b : makeFixedFunctionBackends()) bs.push_back(std::move(b));
  for (auto& b : makeGlslBackends()) bs.push_back(std::move(b));
  int ran = 0;
  for (auto& b : bs) {
    if (b->id().find("llvmpipe") == std::string::npos || b->unavailableReason()) continue;
    const RenderOutput plain = b->render(s, samples, passes);
    EXPECT_TRUE(plain.frame_draw_ms.empty());
    b->setTiming(2, 3);
    const RenderOutput timed = b->render(s, samples, passes);
    EXPECT_EQ(timed.frame_draw_ms.size(), 3u) << b->id();
    EXPECT_EQ(timed.frame_readback_ms.size(), 3u) << b->id();
    for (double t : timed.frame_draw_ms) EXPECT_GT(t, 0) << b->id();
    EXPECT_GT(timed.context_ms, 0) << b->id();
    EXPECT_EQ(timed.passes, plain.passes) << b->id();
    if (b->id().rfind("glsl-", 0) == 0) {
      EXPECT_EQ(timed.programs_compiled, 1) << b->id() << ": the passes share one program";
      EXPECT_GT(timed.compile_ms, 0) << b->id();
    }
    const MeshRenderOutput mesh = b->renderMesh(s, passes);
    EXPECT_EQ(mesh.frame_draw_ms.size(), 3u) << b->id();
    ++ran;
  }
  if (ran == 0) GLP_SKIP_WITHOUT_GL("no llvmpipe evaluator can run here");
}

TEST(TimingTool, MeasuresEveryVariantAndWritesEveryOutput) {
  const std::vector<Scene> scenes = loadSceneFile(std::string(GLP_TEST_DIR) + "/scenes/spot_cutoff_15.json");
  timing::TimingOptions o;
  o.repeats = 2;
  o.warmup = 0;
  o.sizes = {24, 40};
  o.levels = {2, 4};
  o.backends = "reference-*,ff-osmesa-llvmpipe,glsl-vertex-llvmpipe,glsl-vertex-uber-llvmpipe";
  o.mesh_backends = "ff-osmesa-llvmpipe";
  std::vector<std::string> lines;
  const timing::TimingReport r = timing::runTiming(scenes, o, [&](const std::string& l) { lines.push_back(l); });
  ASSERT_EQ(r.cases.size(), scenes.size());
  EXPECT_FALSE(lines.empty());
  const timing::CaseTiming& c = r.cases[0];
  EXPECT_TRUE(c.sweeps);
  std::map<std::string, int> sections;
  bool gl_ran = false;
  for (const timing::VariantResult& v : c.variants) {
    ++sections[v.section];
    if (v.status != "ok") continue;
    gl_ran = gl_ran || v.group != "reference";
    ASSERT_NE(v.sum(), nullptr) << v.variant;
    EXPECT_EQ(v.sum()->term, "sum");
    EXPECT_EQ(v.frames, 2) << v.variant;
    EXPECT_GT(v.frame_ms, 0) << v.variant;
    if (v.variant == "reference-double") {
      EXPECT_EQ(v.sum()->max_abs, 0);
    }
    if (v.section == "scene" && v.variant == "reference-float") {
      EXPECT_GT(v.sum()->max_abs, 0);
    }
  }
  EXPECT_EQ(sections["scene"], 7);           // 4 reference + 3 GL
  EXPECT_EQ(sections["size"], 2 * 7);
  EXPECT_EQ(sections["mesh"], 2);
  bool front = false;
  for (const auto& v : c.variants) front = front || v.pareto;
  EXPECT_TRUE(front);

  const std::string csv = timing::timingCsv(r);
  EXPECT_EQ(csv.rfind("scene,section,variant,", 0), 0u);
  const nlohmann::json j = nlohmann::json::parse(timing::timingJson(r).dump());
  EXPECT_EQ(j.at("cases").size(), scenes.size());
  EXPECT_TRUE(j.at("cases")[0].at("headline").contains("ff_llvmpipe_over_reference_double"));
  const std::string text = timing::formatTimingText(r);
  EXPECT_NE(text.find("reference double:"), std::string::npos);
  const std::string script = timing::errorTimePlotScript(c, r.machine, "/tmp/x.png");
  EXPECT_NE(script.find("set logscale xy"), std::string::npos);
  EXPECT_NE(script.find("Pareto front"), std::string::npos);
  if (!gl_ran) GLP_SKIP_WITHOUT_GL("no GL evaluator ran");
}

TEST(TimingTool, UnknownVariantIsBadInput) {
  const std::vector<Scene> scenes = loadSceneFile(std::string(GLP_TEST_DIR) + "/scenes/directional.json");
  timing::TimingOptions o;
  o.backends = "no-such-thing";
  EXPECT_THROW(timing::runTiming(scenes, o), InputError);
  o.backends = "";
  o.sweep_case = "nope";
  EXPECT_THROW(timing::runTiming(scenes, o), InputError);
}

using test::CliRun;
using test::glparity;

TEST(TimingCli, WritesTableCsvJsonAndPlot) {
  const fs::path dir = fs::temp_directory_path() / ("glp-timing-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const std::string args = "timing '" + std::string(GLP_TEST_DIR) + "/scenes/directional.json' --repeats 2 --warmup 0 "
                           "--sizes 16,32 --levels 2 --backends 'reference-*,ff-osmesa-llvmpipe' "
                           "--mesh-backends ff-osmesa-llvmpipe --csv '" + (dir / "t.csv").string() + "' --json '" +
                           (dir / "t.json").string() + "' --plot '" + (dir / "t.png").string() + "'";
  const CliRun r = glparity(args);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("reference-double"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(dir / "t.csv"));
  EXPECT_TRUE(fs::exists(dir / "t.json"));
  if (timing::gnuplotUnavailable()) {
    EXPECT_NE(r.out.find("no plot written"), std::string::npos) << r.out;
  } else {
    for (const char* png : {"t.png", "t-sizes.png"}) {
      std::ifstream f(dir / png, std::ios::binary);
      char sig[8] = {};
      f.read(sig, 8);
      EXPECT_EQ(std::memcmp(sig, "\x89PNG\r\n\x1a\n", 8), 0) << png << "\n" << r.out;
    }
  }
  // Without gnuplot on PATH: said clearly, the rest still written, exit 0.
  fs::remove(dir / "t.csv");
  const CliRun r2 = glparity(args, "PATH=/nonexistent");
  EXPECT_EQ(r2.code, 0) << r2.out;
  EXPECT_NE(r2.out.find("no plot written: gnuplot not found"), std::string::npos) << r2.out;
  EXPECT_TRUE(fs::exists(dir / "t.csv"));
  // Bad input: exit 2, nothing written.
  EXPECT_EQ(glparity("timing --sizes 12x").code, 2);
  EXPECT_EQ(glparity("timing --plot out.svg").code, 2);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace glp
