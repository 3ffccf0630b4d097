// Throughput: `glparity sweep --fast-compile` runs the GL children with
// GALLIVM_PERF=nopt, which turns off LLVM's IR optimization passes in Mesa's gallivm,
// and a sweep with several case threads runs them with LP_NUM_THREADS=0 (llvmpipe
// rasterizes in the calling thread). That is only worth having if it changes nothing
// but the time, so these tests pin it: the driver environment reaches every kind of GL
// child, and on random states every evaluator's renders are bit-identical with and
// without both settings. Should a Mesa update make them differ,
// FastCompile.RendersAreBitIdentical fails and names the state, the evaluator, the pass
// and the first sample that differs.
#include <cstdlib>
#include <cstring>

#include <gtest/gtest.h>

#include "gl/backend_fixed.hpp"
#include "gl/backend_glsl.hpp"
#include "tools/sweep/cases.hpp"
#include "gl/common_isolate.hpp"
#include "gl/common_worker.hpp"
#include "core/errors.hpp"
#include "gl_skip.hpp"
#include "core/scene.hpp"
#include "gl/selection.hpp"
#include "tools/sweep/sweep.hpp"
#include "test_sweep_util.hpp"

namespace glp {
namespace {

struct ClearDriverEnvironment {
  ~ClearDriverEnvironment() { gl::setDriverEnvironment({}); }
};

TEST(DriverEnvironment, ReachesPerRenderChildren) {
  ClearDriverEnvironment clear;
  gl::setDriverEnvironment({{"GLP_TEST_DRIVER_ENV", "seen"}, {"GLP_TEST_DRIVER_UNSET", ""}});
  setenv("GLP_TEST_DRIVER_UNSET", "parent", 1);
  gl::IsolateOptions o;
  o.backend = "test";
  o.timeout_s = 30;
  o.env = {{"GLP_TEST_DRIVER_ENV", "evaluator"}};  // the driver environment comes after
  const gl::IsolatedResult r = gl::runIsolated(o, 0, [](gl::ChildOutput& out) {
    const char* v = std::getenv("GLP_TEST_DRIVER_ENV");
    out.renderer = std::string(v ? v : "(unset)") + "/" + (std::getenv("GLP_TEST_DRIVER_UNSET") ? "set" : "unset");
  });
  EXPECT_EQ(r.renderer, "seen/unset");
  const std::string text = gl::runIsolatedText(o, [] {
    const char* v = std::getenv("GLP_TEST_DRIVER_ENV");
    return std::string(v ? v : "(unset)");
  });
  EXPECT_EQ(text, "seen");
  unsetenv("GLP_TEST_DRIVER_UNSET");
  EXPECT_EQ(std::getenv("GLP_TEST_DRIVER_ENV"), nullptr) << "the parent's own environment is left alone";
}

TEST(DriverEnvironment, ReachesPersistentWorkers) {
  ClearDriverEnvironment clear;
  gl::setDriverEnvironment({{"GLP_TEST_DRIVER_ENV", "worker"}});
  gl::setPersistentWorkers(true);
  gl::IsolateOptions o;
  o.backend = "test-driver-env-worker";
  o.timeout_s = 30;
  const Scene scene;
  const SampleSet samples;
  const std::vector<Pass> passes;
  const gl::Replay replay = [](const Scene&, const SampleSet&, const std::vector<Pass>&) {
    RenderOutput out;
    const char* v = std::getenv("GLP_TEST_DRIVER_ENV");
    out.renderer = v ? v : "(unset)";
    return out;
  };
  const gl::IsolatedResult r = gl::runEvaluatorBody(
      o, 0, [](gl::ChildOutput&) {}, scene, samples, passes, replay);
  gl::stopWorkers();
  gl::setPersistentWorkers(false);
  EXPECT_EQ(r.renderer, "worker");
}

std::string firstDifference(const std::vector<float>& a, const std::vector<float>& b) {
  if (a.size() != b.size()) return "sizes " + std::to_string(a.size()) + " and " + std::to_string(b.size());
  for (size_t i = 0; i < a.size(); ++i)
    if (std::memcmp(&a[i], &b[i], sizeof(float)) != 0)
      return "sample " + std::to_string(i / 4) + " channel " + std::to_string(i % 4) + ": " + std::to_string(a[i]) +
             " (default) against " + std::to_string(b[i]) + " (nopt, no rasterizer threads)";
  return "";
}

TEST(FastCompile, RendersAreBitIdentical) {
  ClearDriverEnvironment clear;
  std::vector<std::unique_ptr<Backend>> evaluators;
  evaluators.push_back(std::make_unique<FixedFunctionBackend>(FixedFunctionBackend::Platform::Osmesa, "llvmpipe"));
  evaluators.push_back(std::make_unique<FixedFunctionBackend>(FixedFunctionBackend::Platform::Osmesa, "softpipe"));
  evaluators.push_back(std::make_unique<GlslBackend>(GlslOptions::Stage::PerVertex, "llvmpipe"));
  for (auto& b : evaluators)
    if (auto why = b->unavailableReason()) GLP_SKIP_WITHOUT_GL(b->id() << ": " << *why);

  // Random states over the whole valid state space (the sweep's own generator), 64x64.
  const std::vector<cases::Case> states = cases::randomCases(20261212, 12, 64);
  size_t compared_passes = 0, compared_values = 0;
  for (const cases::Case& c : states) {
    const Scene scene = cases::materialize(c);
    const SampleSet samples =
        rasterizeSamples(scene.mesh, scene.eyeFromObject, scene.clipFromEye, scene.width, scene.height);
    const std::vector<Pass> passes = makePasses(scene.state);
    for (auto& b : evaluators) {
      if (b->notApplicable(scene)) continue;
      gl::setDriverEnvironment({{"GALLIVM_PERF", ""}, {"LP_NUM_THREADS", ""}});  // Mesa's defaults (unset)
      const RenderOutput plain = b->render(scene, samples, passes);
      gl::setDriverEnvironment({{"GALLIVM_PERF", "nopt"}, {"LP_NUM_THREADS", "0"}});  // the fast sweep's
      const RenderOutput nopt = b->render(scene, samples, passes);
      ASSERT_EQ(plain.passes.size(), passes.size());
      ASSERT_EQ(nopt.passes.size(), passes.size());
      for (size_t p = 0; p < passes.size(); ++p) {
        EXPECT_EQ(firstDifference(plain.passes[p], nopt.passes[p]), "")
            << c.name << " on " << b->id() << ", pass " << passes[p].term.label();
        ++compared_passes;
        compared_values += plain.passes[p].size();
      }
    }
  }
  // Every state must have been compared on at least one evaluator, most on all three.
  EXPECT_GE(compared_passes, states.size() * 2);
  EXPECT_GT(compared_values, size_t(100000));
  RecordProperty("compared_passes", int(compared_passes));
}

// The uber-shader and robust GLSL variants are opt-in: taken by exact id, never by a glob.
TEST(OptInEvaluators, AreTakenByExactIdOnly) {
  BackendSelection uber = selectBackends("glsl-vertex-uber-llvmpipe");
  ASSERT_EQ(uber.backends.size(), 1u);
  EXPECT_EQ(uber.backends[0]->id(), "glsl-vertex-uber-llvmpipe");
  BackendSelection robust = selectBackends("ff-osmesa-llvmpipe,glsl-fragment-robust-softpipe");
  ASSERT_EQ(robust.backends.size(), 2u);
  EXPECT_EQ(robust.backends[1]->id(), "glsl-fragment-robust-softpipe");
  for (auto& b : selectBackends("glsl-*").backends) {
    EXPECT_EQ(b->id().find("uber"), std::string::npos) << b->id();
    EXPECT_EQ(b->id().find("robust"), std::string::npos) << b->id();
  }
  try {
    selectBackends("glsl-vertex-uber");
    FAIL() << "a prefix is not an id";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("opt-in, by exact id: glsl-vertex-uber-llvmpipe"), std::string::npos) << e.what();
  }
}

// `sweep --fast-compile` says what it changed, and the renders it checks still pass.
// The sweep's allocator setting (sweep::keepFreedMemory) is taken by glibc's malloc;
// a sanitizer's allocator refuses it, and says so.
TEST(SweepAllocator, GlibcTakesTheSetting) {
#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
  EXPECT_TRUE(sweep::keepFreedMemory());
#else
  EXPECT_FALSE(sweep::keepFreedMemory());
#endif
}

TEST(FastCompile, TheSweepNamesTheSettingAndItsStatesPass) {
  const sweep_test::CliRun r = sweep_test::glparity(
      "sweep --no-corpus --no-families --random 6 --seed 5 --backends glsl-vertex-llvmpipe --fast-compile "
      "--reduce none --images 0 --out " + ::testing::TempDir() + "/fast-compile-sweep");
  if (r.out.find("unavailable") != std::string::npos) GLP_SKIP_WITHOUT_GL(r.out);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("Mesa gallivm: GALLIVM_PERF=nopt (--fast-compile"), std::string::npos) << r.out;
  const sweep_test::CliRun plain = sweep_test::glparity(
      "sweep --no-corpus --no-families --random 1 --seed 5 --backends reference-float --reduce none --images 0 --out " +
      ::testing::TempDir() + "/plain-sweep", "env -u GALLIVM_PERF -u LP_NUM_THREADS");
  EXPECT_EQ(plain.out.find("GALLIVM_PERF"), std::string::npos) << plain.out;
  // Several case threads: llvmpipe's rasterizer threads off, and said; one case thread,
  // or an LP_NUM_THREADS of the user's own: left alone.
  // (Sanitized builds run one case thread: common_isolate.hpp, kForkUnsafeAllocator.)
  if (!gl::kForkUnsafeAllocator) {
    EXPECT_NE(plain.out.find("llvmpipe: LP_NUM_THREADS=0"), std::string::npos) << plain.out;
  }
  for (const char* run : {"--jobs 1", "--jobs 2"}) {
    const sweep_test::CliRun kept = sweep_test::glparity(
        std::string("sweep --no-corpus --no-families --random 1 --seed 5 --backends reference-float --reduce none "
                    "--images 0 ") + run + " --out " + ::testing::TempDir() + "/threads-sweep",
        std::string(run) == "--jobs 1" ? "env -u LP_NUM_THREADS" : "env LP_NUM_THREADS=2");
    EXPECT_EQ(kept.code, 0) << kept.out;
    EXPECT_EQ(kept.out.find("LP_NUM_THREADS"), std::string::npos) << run << ": " << kept.out;
  }
}

}  // namespace
}  // namespace glp
