// The point of the tolerance profiles: a 0.5 % error (the planted GLSL bug
// diffuse-half-percent-high, every diffuse term times 1.005) is caught by strict and
// spec, and missed by piglit's 0.01 and by conform's 1/255 + 2^-13, on the same render.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "core/scene.hpp"
#include "gl/backend_glsl.hpp"
#include "gl_skip.hpp"
#include "judge/check.hpp"

namespace glp {
namespace {

// A diffuse peak of 0.6 (material 0.6, white light): the bug moves it by at most 0.003,
// 100 times the strict bound and below 0.01 and 0.00404.
constexpr const char* kScene = R"({
  "mesh": {"type": "sphere", "level": 6},
  "image": {"width": 48, "height": 48},
  "lights": [{"ambient": [0, 0, 0], "diffuse": [1, 1, 1], "specular": [0.5, 0.5, 0.5],
              "position": [1, 1, 2, 0]}],
  "material": {"ambient": [0.2, 0.2, 0.2], "diffuse": [0.6, 0.5, 0.4],
               "specular": [0.5, 0.5, 0.5], "shininess": 20}
})";

struct Verdict {
  Outcome buggy = Outcome::Skip, clean = Outcome::Skip;
  const TermComparison* diffuse = nullptr;
  CaseResult cr;
};

Verdict judge(ToleranceProfile profile, GlslBackend& buggy, GlslBackend& clean, const Scene& scene) {
  Verdict v;
  CheckOptions opt;
  opt.profile = profile;
  v.cr = checkScene(scene, {&buggy, &clean}, opt);
  v.buggy = v.cr.backends.at(0).status;
  v.clean = v.cr.backends.at(1).status;
  for (const TermComparison& r : v.cr.results)
    if (r.backend == buggy.id() && r.term.kind == TermKind::Diffuse) v.diffuse = &r;
  return v;
}

TEST(PlantedBugProfiles, HalfAPercentIsCaughtByStrictAndSpecAndMissedByPiglitAndConform) {
  const std::vector<Scene> scenes =
      parseScene(kScene, (std::filesystem::path(GLP_TEST_DIR) / "scenes" / "planted_diffuse_half_percent.json").string());
  ASSERT_EQ(scenes.size(), 1u);
  GlslBackend buggy(GlslOptions::Stage::PerVertex, "llvmpipe", GlslBug::DiffuseHalfPercentHigh);
  GlslBackend clean(GlslOptions::Stage::PerVertex, "llvmpipe");
  if (auto why = clean.unavailableReason()) GLP_SKIP_WITHOUT_GL("no GLSL context on this machine: " << *why);
  EXPECT_EQ(buggy.id(), "glsl-vertex-llvmpipe+bug-diffuse-half-percent-high");

  for (ToleranceProfile p : {ToleranceProfile::Strict, ToleranceProfile::Spec}) {
    SCOPED_TRACE(profileName(p));
    const Verdict v = judge(p, buggy, clean, scenes.front());
    EXPECT_EQ(v.clean, Outcome::Pass);
    EXPECT_EQ(v.buggy, Outcome::Fail);
    ASSERT_NE(v.diffuse, nullptr);
    EXPECT_EQ(v.diffuse->status, Outcome::Fail) << v.diffuse->reason;
    EXPECT_GT(v.diffuse->over, 0u);
    // The error is the bug's: 0.5 % of the diffuse peak (0.6), well above the bound.
    EXPECT_NEAR(v.diffuse->max_abs, 0.005 * v.diffuse->tolerance.peak[0], 2e-4);
    EXPECT_LT(v.diffuse->tolerance.maxAbs(), 0.1 * v.diffuse->max_abs);
  }
  for (ToleranceProfile p : {ToleranceProfile::Piglit, ToleranceProfile::Conform}) {
    SCOPED_TRACE(profileName(p));
    const Verdict v = judge(p, buggy, clean, scenes.front());
    EXPECT_EQ(v.clean, Outcome::Pass);
    EXPECT_EQ(v.buggy, Outcome::Pass);  // the bug goes unseen
    ASSERT_NE(v.diffuse, nullptr);
    EXPECT_GT(v.diffuse->max_abs, 0.0025);  // it is there: 0.5 % of 0.6
    EXPECT_LT(v.diffuse->max_abs, v.diffuse->tolerance.maxAbs());
  }
}

}  // namespace
}  // namespace glp
