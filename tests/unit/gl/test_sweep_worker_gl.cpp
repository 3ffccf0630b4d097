// A persistent GL worker gives bit for bit what a fresh child per render gives, case
// after case in one context (no state leaks from one case into the next).
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

#include "gl/backend_user_glsl.hpp"
#include "gl/common_worker.hpp"
#include "gl_skip.hpp"
#include "core/scene.hpp"
#include "gl/selection.hpp"

namespace glp {
namespace {

std::vector<Scene> someScenes() {
  std::vector<Scene> v;
  // Different structures one after another, then the first again.
  for (const char* f : {"spot_cutoff_15", "two_side_hemisphere", "eight_lights", "color_material_diffuse",
                        "separate_specular", "colors_unclamped", "spot_cutoff_15"})
    for (Scene& s : loadSceneFile(std::string(GLP_TEST_DIR) + "/scenes/" + f + ".json")) v.push_back(std::move(s));
  return v;
}

std::vector<RenderOutput> renderAll(Backend& b, const std::vector<Scene>& scenes) {
  std::vector<RenderOutput> out;
  for (const Scene& s : scenes) {
    const SampleSet samples = rasterizeSamples(s.mesh, s.eyeFromObject, s.clipFromEye, s.width, s.height);
    out.push_back(b.render(s, samples, makePasses(s.state)));
  }
  return out;
}

class WorkersGl : public ::testing::TestWithParam<std::string> {
 protected:
  void TearDown() override {
    gl::stopWorkers();
    gl::setPersistentWorkers(false);
  }
};

TEST_P(WorkersGl, GiveTheSameValuesAsAFreshChildPerRender) {
  std::unique_ptr<Backend> b;
  if (GetParam() == "user-glsl:correct")
    b = std::make_unique<UserGlslBackend>("correct", "correct.vert", [] {
      std::ifstream f(std::string(GLP_TEST_DIR) + "/user_glsl/correct.vert");
      return std::string(std::istreambuf_iterator<char>(f), {});
    }());
  else
    b = std::move(selectBackends(GetParam()).backends.at(0));
  if (auto why = b->unavailableReason()) GLP_SKIP_WITHOUT_GL(*why);
  const std::vector<Scene> scenes = someScenes();
  gl::setPersistentWorkers(false);
  const std::vector<RenderOutput> fresh = renderAll(*b, scenes);
  gl::setPersistentWorkers(true);
  const gl::WorkerStats before = gl::workerStats();
  const std::vector<RenderOutput> kept = renderAll(*b, scenes);
  EXPECT_EQ(gl::workerStats().started - before.started, 1u) << "one worker served every case";
  ASSERT_EQ(fresh.size(), kept.size());
  for (size_t k = 0; k < fresh.size(); ++k) {
    ASSERT_EQ(fresh[k].passes.size(), kept[k].passes.size()) << scenes[k].name;
    for (size_t p = 0; p < fresh[k].passes.size(); ++p)
      EXPECT_EQ(fresh[k].passes[p], kept[k].passes[p]) << scenes[k].name << " pass " << p;
    EXPECT_EQ(fresh[k].renderer, kept[k].renderer);
  }
}

INSTANTIATE_TEST_SUITE_P(Evaluators, WorkersGl,
                         ::testing::Values("ff-osmesa-llvmpipe", "ff-osmesa-softpipe", "ff-egl-llvmpipe",
                                           "glsl-vertex-llvmpipe", "glsl-fragment-softpipe", "user-glsl:correct"),
                         [](const ::testing::TestParamInfo<std::string>& i) {
                           std::string n = i.param;
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

}  // namespace
}  // namespace glp
