// One GL_POINT per sample gives, bit for bit, what one tiny triangle per sample gives
// wherever the face does not matter (one-sided lighting), on every kind of GL evaluator;
// and two-sided scenes still draw triangles (gl/common_draw.hpp).
#include <cstring>

#include <gtest/gtest.h>

#include "core/scene.hpp"
#include "gl/common_draw.hpp"
#include "gl/selection.hpp"
#include "gl_skip.hpp"

namespace glp {
namespace {

std::vector<Scene> oneSidedScenes() {
  std::vector<Scene> v;
  for (const char* f : {"spot_cutoff_15", "eight_lights", "color_material_diffuse", "separate_specular",
                        "one_side_plane_back"})
    for (Scene& s : loadSceneFile(std::string(GLP_TEST_DIR) + "/scenes/" + f + ".json")) v.push_back(std::move(s));
  return v;
}

class SampleShapeGl : public ::testing::TestWithParam<std::string> {
 protected:
  void TearDown() override { gl::forceSampleShape(std::nullopt); }
};

TEST_P(SampleShapeGl, PointsAndTrianglesGiveTheSameValuesOnOneSidedScenes) {
  auto sel = selectBackends(GetParam());
  Backend& b = *sel.backends.at(0);
  if (auto why = b.unavailableReason()) GLP_SKIP_WITHOUT_GL(*why);
  size_t compared = 0;
  for (const Scene& s : oneSidedScenes()) {
    ASSERT_FALSE(s.state.model.two_side) << s.name;
    EXPECT_EQ(gl::sampleShapeFor(s), gl::SampleShape::Points) << s.name;
    const SampleSet samples = rasterizeSamples(s.mesh, s.eyeFromObject, s.clipFromEye, s.width, s.height);
    const std::vector<Pass> passes = makePasses(s.state);
    gl::forceSampleShape(gl::SampleShape::Triangles);
    const RenderOutput tri = b.render(s, samples, passes);
    gl::forceSampleShape(gl::SampleShape::Points);
    const RenderOutput pts = b.render(s, samples, passes);
    ASSERT_EQ(tri.passes.size(), pts.passes.size()) << s.name;
    for (size_t p = 0; p < tri.passes.size(); ++p) {
      ASSERT_EQ(tri.passes[p].size(), pts.passes[p].size());
      size_t differ = 0;
      for (size_t i = 0; i < tri.passes[p].size(); ++i) {
        const float x = tri.passes[p][i], y = pts.passes[p][i];
        differ += std::memcmp(&x, &y, sizeof x) != 0;
      }
      EXPECT_EQ(differ, 0u) << s.name << " pass " << p << ": values that differ between triangles and points";
      ++compared;
    }
  }
  EXPECT_GT(compared, 10u);
}

INSTANTIATE_TEST_SUITE_P(Evaluators, SampleShapeGl,
                         ::testing::Values("ff-osmesa-llvmpipe", "ff-osmesa-softpipe", "ff-egl-llvmpipe",
                                           "ff-egl-softpipe", "glsl-vertex-llvmpipe", "glsl-fragment-softpipe",
                                           "glsl-vertex-uber-llvmpipe", "glsl-fragment-uber-llvmpipe"),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (char& c : n)
                             if (c == '-') c = '_';
                           return n;
                         });

TEST(SampleShape, TwoSidedScenesDrawTriangles) {
  for (Scene& s : loadSceneFile(std::string(GLP_TEST_DIR) + "/scenes/two_side_hemisphere.json")) {
    ASSERT_TRUE(s.state.model.two_side);
    EXPECT_EQ(gl::sampleShapeFor(s), gl::SampleShape::Triangles) << s.name;
  }
  const gl::SampleShape shapes[] = {gl::SampleShape::Triangles, gl::SampleShape::Points};
  Scene s = loadSceneFile(std::string(GLP_TEST_DIR) + "/scenes/spot_cutoff_15.json").at(0);
  const SampleSet samples = rasterizeSamples(s.mesh, s.eyeFromObject, s.clipFromEye, s.width, s.height);
  for (gl::SampleShape shape : shapes) {
    const auto t = gl::buildSampleTriangles(samples, false, shape);
    EXPECT_EQ(t.vertexCount(), samples.size() * (shape == gl::SampleShape::Points ? 1 : 3));
  }
}

}  // namespace
}  // namespace glp
