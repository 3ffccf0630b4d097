// Shader compilations are cached by state key in a kept context (a repeated
// state compiles nothing), and persistent workers serve several calling threads at once.
#include <thread>

#include <gtest/gtest.h>

#include "gl/backend_fixed.hpp"
#include "gl/backend_glsl.hpp"
#include "gl/common_worker.hpp"
#include "gl_skip.hpp"
#include "core/scene.hpp"

namespace glp {
namespace {

struct Case {
  Scene scene;
  SampleSet samples;
  std::vector<Pass> passes;
};

Case loadCase(const std::string& file) {
  Case c;
  c.scene = loadSceneFile(std::string(GLP_TEST_DIR) + "/scenes/" + file + ".json").front();
  c.samples = rasterizeSamples(c.scene.mesh, c.scene.eyeFromObject, c.scene.clipFromEye, c.scene.width,
                               c.scene.height);
  c.passes = makePasses(c.scene.state);
  return c;
}

struct WorkersOn : ::testing::Test {
  void SetUp() override { gl::setPersistentWorkers(true); }
  void TearDown() override {
    gl::stopWorkers();
    gl::setPersistentWorkers(false);
  }
};

/// Programs compiled by one render of `c` (the evaluator's compile counter).
int compiles(Backend& b, const Case& c, RenderOutput* out = nullptr) {
  RenderOutput r = b.render(c.scene, c.samples, c.passes);
  const int n = r.programs_compiled;
  if (out) *out = std::move(r);
  return n;
}

TEST_F(WorkersOn, ARepeatedStateCompilesNoProgram) {
  GlslBackend b(GlslOptions::Stage::PerVertex, "llvmpipe");
  if (auto why = b.unavailableReason()) GLP_SKIP_WITHOUT_GL(*why);
  // Three structures at the same image size (one kept context): a spot light, two-sided
  // lighting, and the spot scene with only values changed (same program key).
  const Case spot = loadCase("spot_cutoff_15"), two_side = loadCase("two_side_hemisphere");
  Case spot_values = spot;
  spot_values.scene.state.lights[0].diffuse = dvec4(0.25, 0.5, 0.75, 1);
  spot_values.scene.state.front.shininess = spot_values.scene.state.back.shininess = 77;
  spot_values.passes = makePasses(spot_values.scene.state);
  ASSERT_EQ(spot.scene.width, two_side.scene.width);
  ASSERT_EQ(spot.scene.height, two_side.scene.height);

  const size_t workers_before = gl::workerStats().started;
  RenderOutput first, again, values;
  EXPECT_EQ(compiles(b, spot, &first), 1) << "the passes of one case share one program";
  EXPECT_GT(first.compile_ms, 0);
  EXPECT_EQ(compiles(b, spot, &again), 0) << "the same state again: no compile";
  EXPECT_EQ(again.compile_ms, 0);
  EXPECT_EQ(again.passes, first.passes);
  EXPECT_EQ(compiles(b, two_side), 1) << "a new structure compiles its program";
  EXPECT_EQ(compiles(b, spot_values, &values), 0) << "other values, same structure: no compile";
  EXPECT_NE(values.passes, first.passes) << "the new values were used";
  EXPECT_EQ(compiles(b, two_side), 0);
  EXPECT_EQ(gl::workerStats().started - workers_before, 1u) << "one worker served every job";

  // Without workers each render is a fresh process: it compiles again (the contrast).
  gl::setPersistentWorkers(false);
  EXPECT_EQ(compiles(b, spot), 1);
}

TEST_F(WorkersOn, TheUberShaderCompilesOnceForEveryState) {
  auto uber = makeUberGlslBackends();
  if (uber.empty()) GTEST_SKIP() << "built without EGL";
  if (auto why = uber[0]->unavailableReason()) GLP_SKIP_WITHOUT_GL(*why);
  int total = 0;
  for (const char* f : {"spot_cutoff_15", "two_side_hemisphere", "eight_lights", "separate_specular"})
    total += compiles(*uber[0], loadCase(f));
  EXPECT_EQ(total, 1) << "one program for four different structures at one size";
}

TEST_F(WorkersOn, TwoThreadsRenderingAtOnceGetWhatOneThreadGets) {
  if (gl::kForkUnsafeAllocator)
    GTEST_SKIP() << "this sanitized build's allocator is not fork-safe (a worker forked while the other thread "
                    "allocates may hang; common_isolate.hpp); the normal build runs it";
  std::vector<std::unique_ptr<Backend>> bs;
  for (auto& b : makeGlslBackends()) bs.push_back(std::move(b));
  for (auto& b : makeFixedFunctionBackends()) bs.push_back(std::move(b));
  std::vector<Backend*> use;
  for (auto& b : bs)
    if (b->id().find("llvmpipe") != std::string::npos && !b->unavailableReason()) use.push_back(b.get());
  if (use.empty()) GLP_SKIP_WITHOUT_GL("no llvmpipe evaluator can run here");
  const std::vector<Case> cases = {loadCase("spot_cutoff_15"), loadCase("two_side_hemisphere"),
                                   loadCase("eight_lights")};
  for (Backend* b : use) {
    gl::setPersistentWorkers(false);
    std::vector<RenderOutput> fresh;
    for (const Case& c : cases) fresh.push_back(b->render(c.scene, c.samples, c.passes));
    gl::setPersistentWorkers(true);
    // Both threads on the same evaluator object, each case several times.
    std::vector<std::string> errors[2];
    std::vector<RenderOutput> got[2];
    auto run = [&](int t) {
      for (int r = 0; r < 3; ++r)
        for (size_t k = 0; k < cases.size(); ++k) {
          const Case& c = cases[(k + size_t(t)) % cases.size()];
          try {
            got[t].push_back(b->render(c.scene, c.samples, c.passes));
          } catch (const std::exception& e) {
            errors[t].push_back(e.what());
            got[t].emplace_back();
          }
        }
    };
    std::thread x(run, 0), y(run, 1);
    x.join();
    y.join();
    for (int t = 0; t < 2; ++t) {
      EXPECT_TRUE(errors[t].empty()) << b->id() << " thread " << t << ": " << errors[t].front();
      for (size_t j = 0; j < got[t].size(); ++j)
        EXPECT_EQ(got[t][j].passes, fresh[(j + size_t(t)) % cases.size()].passes)
            << b->id() << " thread " << t << " job " << j;
    }
    gl::stopWorkers();
  }
}

}  // namespace
}  // namespace glp
