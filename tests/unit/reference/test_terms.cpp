// The plan leaves out what the state does not need, and the per-term passes add up.
#include <gtest/gtest.h>

#include "reference/lighting.hpp"
#include "reference/terms.hpp"

namespace glp {
namespace {

std::vector<std::string> labels(const LightingState& s) {
  std::vector<std::string> v;
  for (const auto& t : activeTerms(s)) v.push_back(t.label());
  return v;
}

TEST(Terms, GlDefaultsWithLightZero) {
  LightingState s = defaultLightingState();
  s.lights[0].enabled = true;
  // Material specular and emission are black, light 0's ambient is black.
  EXPECT_EQ(labels(s), (std::vector<std::string>{"scene_ambient", "light0.diffuse", "sum"}));
}

TEST(Terms, DisabledLightsAndZeroTermsCostNothing) {
  LightingState s = defaultLightingState();
  s.lights[0].enabled = false;
  s.lights[5].enabled = true;
  s.lights[5].specular = {1, 1, 1, 1};   // but material specular is black
  s.lights[5].ambient = {0.1, 0.1, 0.1, 1};
  s.lights[6].enabled = true;            // all black: contributes nothing
  s.model.ambient = {0, 0, 0, 1};
  EXPECT_EQ(labels(s), (std::vector<std::string>{"light5.ambient", "sum"}));
  const auto plan = ref::makePlan<double>(s, dmat4(1.0));
  ASSERT_EQ(plan.lights.size(), 1u);
  EXPECT_EQ(plan.lights[0].index, 5);
}

TEST(Terms, ColourMaterialMakesTrackedTermsActive) {
  LightingState s = defaultLightingState();
  s.lights[0].enabled = true;
  s.front.emission = {0, 0, 0, 1};
  s.color_material.enabled = true;
  s.color_material.mode = ColorMaterialMode::Emission;
  const auto l = labels(s);
  EXPECT_EQ(l.front(), "emission");
  // The emission pass keeps the vertex colour; every other pass zeroes it.
  for (const Pass& p : makePasses(s))
    EXPECT_EQ(p.zero_vertex_color, p.term.kind != TermKind::Emission && p.term.kind != TermKind::Sum)
        << p.term.label();
}

TEST(Terms, PassesAddUpToTheUnclampedSum) {
  LightingState s = defaultLightingState();
  for (int i : {0, 2, 7}) {
    Light& L = s.lights[i];
    L.enabled = true;
    L.ambient = {0.1 * i, 0.2, 0.05, 1};
    L.diffuse = {0.9, 0.5 + 0.05 * i, 0.3, 1};
    L.specular = {0.4, 0.4, 0.8, 1};
    L.position = {0.2 * i - 0.5, 0.5, 1, i == 2 ? 1.0 : 0.0};
    L.linear_attenuation = i == 2 ? 0.3 : 0;
  }
  s.front.specular = {0.5, 0.6, 0.7, 1};
  s.front.emission = {0.05, 0.0, 0.1, 1};
  s.front.shininess = 20;
  s.model.separate_specular = true;
  const ref::vec3<double> pos(0.1, -0.2, -2), n = glm::normalize(ref::vec3<double>(0.2, 0.3, 1));
  const auto full = ref::evaluate(ref::makePlan<double>(s, dmat4(1.0)), pos, n, ref::vec4<double>(1), true);
  ref::vec3<double> sum(0);
  const auto passes = makePasses(s);
  EXPECT_EQ(passes.size(), 2u + 3u * 3u + 1u);
  for (const Pass& p : passes) {
    if (p.term.kind == TermKind::Sum) continue;
    EXPECT_FALSE(p.clamp);
    const auto lit = ref::evaluate(ref::makePlan<double>(p.state, dmat4(1.0)), pos, n,
                                   ref::vec4<double>(p.zero_vertex_color ? 0.0 : 1.0), true);
    sum += ref::vec3<double>(lit.primary) + lit.secondary;
  }
  const auto want = ref::vec3<double>(full.primary) + full.secondary;
  EXPECT_NEAR(sum.x, want.x, 1e-12);
  EXPECT_NEAR(sum.y, want.y, 1e-12);
  EXPECT_NEAR(sum.z, want.z, 1e-12);
}

}  // namespace
}  // namespace glp
