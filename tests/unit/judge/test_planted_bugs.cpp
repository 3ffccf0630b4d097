// The checker catches each planted bug class of the GLSL evaluator (GlslBug): a scene
// that exercises it makes the expected term FAIL with the bug, while the same backend
// without the bug passes every term of the same scene.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "gl/backend_glsl.hpp"
#include "judge/check.hpp"
#include "core/scene.hpp"

namespace glp {
namespace {

struct PlantedCase {
  GlslBug bug;
  const char* expected_failing_term;  // TermId::label()
  const char* scene_json;
};

// Each scene is small (a 32×32 image) and exercises exactly the bug's condition.
const PlantedCase kCases[] = {
    {GlslBug::SpecularWithoutFacingTest, "light0.specular",
     // Light from the right and behind: the facing half of the sphere has n·VP < 0
     // but n·ĥ > 0, where GL's f_i switches the specular off.
     R"({
       "mesh": {"type": "sphere", "level": 6},
       "image": {"width": 32, "height": 32},
       "lights": [{"ambient": [0, 0, 0], "diffuse": [1, 1, 1], "specular": [1, 1, 1],
                   "position": [1, 0, -0.5, 0]}],
       "material": {"ambient": [0.2, 0.2, 0.2], "diffuse": [0.6, 0.5, 0.4],
                    "specular": [1, 1, 1], "shininess": 5}
     })"},
    {GlslBug::AttenuationOffAmbient, "light0.ambient",
     // An attenuated positional light with an ambient colour.
     R"({
       "mesh": {"type": "sphere", "level": 6},
       "image": {"width": 32, "height": 32},
       "lights": [{"ambient": [0.5, 0.5, 0.5], "diffuse": [1, 1, 1], "specular": [1, 1, 1],
                   "position": [1, 1, 3, 1], "constant_attenuation": 0.5,
                   "linear_attenuation": 0.5}],
       "material": {"ambient": [0.5, 0.5, 0.5], "diffuse": [0.6, 0.5, 0.4],
                    "specular": [0.8, 0.8, 0.8], "shininess": 20}
     })"},
    {GlslBug::SpotIgnoredOnDirectional, "light0.diffuse",
     // A directional light with spot parameters: GL applies (cos 20°)^4 ≈ 0.78.
     R"({
       "mesh": {"type": "sphere", "level": 6},
       "image": {"width": 32, "height": 32},
       "lights": [{"ambient": [0.1, 0.1, 0.1], "diffuse": [1, 1, 1], "specular": [1, 1, 1],
                   "position": [0, 0, 1, 0], "spot_direction": [0, -0.36397, -1],
                   "spot_exponent": 4, "spot_cutoff": 30}],
       "material": {"ambient": [0.2, 0.2, 0.2], "diffuse": [0.6, 0.5, 0.4],
                    "specular": [0.8, 0.8, 0.8], "shininess": 20}
     })"},
    {GlslBug::BackFaceFrontNormal, "light0.diffuse",
     // A plane seen from behind with two-sided lighting, lit from the camera's side:
     // with +n kept, the back faces turn away from the light.
     R"({
       "mesh": {"type": "plane", "level": 3},
       "image": {"width": 32, "height": 32},
       "lights": [{"ambient": [0.1, 0.1, 0.1], "diffuse": [1, 1, 1], "specular": [1, 1, 1],
                   "position": [0.5, 0.5, -3, 1]}],
       "camera": {"eye": [0, 0, -4], "target": [0, 0, 0]},
       "light_model": {"two_side": true},
       "front_material": {"diffuse": [0, 1, 0]},
       "back_material": {"ambient": [0.1, 0.1, 0.3], "diffuse": [0.2, 0.3, 0.9],
                         "specular": [1, 1, 1], "shininess": 8}
     })"},
    {GlslBug::RescaleAsNormalize, "light0.diffuse",
     // Uniform scale 2, normals 2.5 long, GL_RESCALE_NORMAL: GL keeps the 2.5 length
     // (only the scale is undone); normalizing makes them unit.
     R"({
       "mesh": {"type": "sphere", "level": 6, "normal_length": 2.5},
       "image": {"width": 32, "height": 32},
       "lights": [{"ambient": [0.1, 0.1, 0.1], "diffuse": [1, 1, 1], "specular": [1, 1, 1],
                   "position": [1, 1, 2, 0]}],
       "material": {"ambient": [0.2, 0.2, 0.2], "diffuse": [0.6, 0.5, 0.4],
                    "specular": [0.8, 0.8, 0.8], "shininess": 20},
       "transform": {"scale": 2},
       "rescale_normal": true
     })"},
    {GlslBug::HalfVectorWrongViewer, "light0.specular",
     // A local viewer: ĥ uses the direction to the eye per vertex, not (0,0,1).
     R"({
       "mesh": {"type": "sphere", "level": 6},
       "image": {"width": 32, "height": 32},
       "lights": [{"ambient": [0.1, 0.1, 0.1], "diffuse": [1, 1, 1], "specular": [1, 1, 1],
                   "position": [-1, 1, 1, 0]}],
       "material": {"ambient": [0.2, 0.2, 0.2], "diffuse": [0.3, 0.4, 0.7],
                    "specular": [1, 1, 1], "shininess": 40},
       "light_model": {"local_viewer": true}
     })"},
};

class PlantedBug : public ::testing::TestWithParam<PlantedCase> {};

std::string describe(const TermComparison& r) {
  std::string s = r.term.label() + " " + outcomeName(r.status) + " max_abs " + std::to_string(r.max_abs) +
                  " tol " + std::to_string(r.tolerance.maxAbs());
  if (!r.reason.empty()) s += " (" + r.reason + ")";
  return s;
}

TEST_P(PlantedBug, ExpectedTermFailsAndTheCleanBackendPasses) {
  const PlantedCase& pc = GetParam();
  const std::string path =
      (std::filesystem::path(GLP_TEST_DIR) / "scenes" / ("planted_" + glslBugName(pc.bug) + ".json")).string();
  const std::vector<Scene> scenes = parseScene(pc.scene_json, path);
  ASSERT_EQ(scenes.size(), 1u);
  const Scene& scene = scenes.front();

  GlslBackend buggy(GlslOptions::Stage::PerVertex, "llvmpipe", pc.bug);
  GlslBackend clean(GlslOptions::Stage::PerVertex, "llvmpipe");
  if (auto why = clean.unavailableReason()) GTEST_SKIP() << "no GLSL context on this machine: " << *why;
  ASSERT_FALSE(buggy.unavailableReason().has_value()) << *buggy.unavailableReason();
  EXPECT_NE(buggy.id(), clean.id());

  CheckData data;
  const CaseResult cr = checkScene(scene, {&buggy, &clean}, CheckOptions{}, &data);
  ASSERT_EQ(cr.backends.size(), 2u);
  for (const BackendStatus& b : cr.backends) EXPECT_TRUE(b.available) << b.id << ": " << b.reason;
  ASSERT_GT(cr.samples, 100u);

  bool found = false;
  for (const TermComparison& r : cr.results) {
    if (r.backend == clean.id()) {
      EXPECT_EQ(r.status, Outcome::Pass) << clean.id() << " " << describe(r);
    } else {
      ASSERT_EQ(r.backend, buggy.id());
      if (r.term.label() == pc.expected_failing_term) {
        found = true;
        EXPECT_EQ(r.status, Outcome::Fail) << buggy.id() << " " << describe(r);
        EXPECT_GT(r.over, 0u) << describe(r);
        EXPECT_EQ(r.nan_count + r.inf_count, 0u) << describe(r);
      }
    }
  }
  EXPECT_TRUE(found) << "the scene has no term " << pc.expected_failing_term;
  EXPECT_EQ(cr.backends[0].status, Outcome::Fail);
  EXPECT_EQ(cr.backends[1].status, Outcome::Pass);
}

INSTANTIATE_TEST_SUITE_P(GlslBugs, PlantedBug, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<PlantedCase>& info) {
                           std::string n = glslBugName(info.param.bug);
                           for (char& c : n)
                             if (c == '-') c = '_';
                           return n;
                         });

}  // namespace
}  // namespace glp
