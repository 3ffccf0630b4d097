// The GLSL program's state key (GlslStateKey): computed before any source exists, it is
// all the generator reads. States with the same key get the same source; states whose
// sources differ get different keys; values that are uniforms never change the key.
#include <gtest/gtest.h>

#include <map>
#include <random>

#include "glsl/glsl_generator.hpp"

namespace glp {
namespace {

/// A state drawn over the choices the generator specialises on (lights on or off,
/// black or coloured terms, directional or positional, attenuation, spot, viewer,
/// specular model, two-sided, colour material, normal rescaling) and over values that
/// are uniforms (colours, positions, exponents, cutoffs below 180).
LightingState drawState(std::mt19937& rng) {
  auto coin = [&] { return std::uniform_int_distribution<int>(0, 1)(rng) == 1; };
  auto value = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  auto colour = [&] { return coin() ? dvec4(0, 0, 0, 1) : dvec4(value(0.1, 1), value(0.1, 1), value(0.1, 1), 1); };
  LightingState s = defaultLightingState();
  for (int i = 0; i < 3; ++i) {
    Light& L = s.lights[i];
    L.enabled = coin();
    L.ambient = colour();
    L.diffuse = colour();
    L.specular = colour();
    L.position = coin() ? dvec4(value(-1, 1), value(-1, 1), 1, 0) : dvec4(value(-2, 2), value(-2, 2), 3, 1);
    L.spot_cutoff = coin() ? 180.0 : value(5, 89);
    L.spot_exponent = value(0, 64);
    L.linear_attenuation = coin() ? 0.0 : value(0.01, 1);
  }
  s.front.ambient = colour();
  s.front.emission = colour();
  s.front.specular = colour();
  s.front.shininess = value(0, 128);
  s.back = s.front;
  s.model.ambient = colour();
  s.model.local_viewer = coin();
  s.model.two_side = coin();
  s.model.separate_specular = coin();
  s.specular_model = coin() ? SpecularModel::Phong : SpecularModel::Blinn;
  s.normalize = coin();
  s.rescale_normal = coin();
  s.color_material.enabled = coin();
  s.color_material.mode = coin() ? ColorMaterialMode::Specular : ColorMaterialMode::AmbientAndDiffuse;
  return s;
}

std::string sourceOf(const GlslProgramSource& p) { return p.vertex + '\0' + p.fragment; }

TEST(GlslStateKey, SameKeyGivesTheSameSourceAndDifferentSourcesDifferentKeys) {
  std::mt19937 rng(7);
  for (GlslOptions::Stage stage : {GlslOptions::Stage::PerVertex, GlslOptions::Stage::PerFragment}) {
    GlslOptions options;
    options.stage = stage;
    std::map<std::string, std::string> source_of_key, key_of_source;
    int shared = 0;
    for (int n = 0; n < 2000; ++n) {
      const LightingState s = drawState(rng);
      const GlslStateKey key = glslStateKey(s, options);
      const GlslProgramSource p = generateGlsl(s, options);
      ASSERT_EQ(p.key, key.text());
      const std::string src = sourceOf(p);
      auto [k, new_key] = source_of_key.emplace(key.text(), src);
      if (!new_key) {
        ++shared;
        EXPECT_EQ(k->second, src) << "one key, two sources: " << key.text();
      }
      auto [sk, new_source] = key_of_source.emplace(src, key.text());
      if (!new_source) {
        EXPECT_EQ(sk->second, key.text()) << "one source, two keys";
      }
    }
    // The draw must put several states on one key, or the first check proves nothing.
    EXPECT_GT(shared, 300);
    EXPECT_GT(source_of_key.size(), 50u);
  }
}

TEST(GlslStateKey, UniformValuesDoNotChangeTheKey) {
  LightingState a = defaultLightingState();
  a.lights[0].enabled = true;
  a.lights[0].position = {1, 2, 3, 1};
  a.lights[0].linear_attenuation = 0.5;
  a.lights[0].spot_cutoff = 30;
  a.front.specular = {1, 1, 1, 1};
  LightingState b = a;
  b.lights[0].position = {-4, 0, 9, 2};  // still positional
  b.lights[0].linear_attenuation = 0.125;
  b.lights[0].spot_cutoff = 60;  // still a spot
  b.lights[0].spot_exponent = 17;
  b.lights[0].diffuse = {0.3, 0.2, 0.1, 1};  // still non-zero
  b.front.shininess = 90;
  EXPECT_EQ(glslStateKey(a, {}), glslStateKey(b, {}));
  EXPECT_EQ(sourceOf(generateGlsl(a, {})), sourceOf(generateGlsl(b, {})));
  // A choice the generator specialises on changes it.
  b.lights[0].position.w = 0;  // directional: no attenuation code
  EXPECT_NE(glslStateKey(a, {}), glslStateKey(b, {}));
  EXPECT_NE(sourceOf(generateGlsl(a, {})), sourceOf(generateGlsl(b, {})));
}

TEST(GlslStateKey, OptionsAreInTheKey) {
  LightingState s = defaultLightingState();
  s.lights[0].enabled = true;
  GlslOptions fragment;
  fragment.stage = GlslOptions::Stage::PerFragment;
  GlslOptions smooth;
  smooth.interpolation = GlslOptions::Interpolation::Smooth;
  GlslOptions robust;
  robust.robust = true;
  GlslOptions bug;
  bug.bug = GlslBug::UnguardedPow;
  const GlslStateKey plain = glslStateKey(s, {});
  for (const GlslOptions& o : {fragment, smooth, robust, bug}) EXPECT_NE(plain.text(), glslStateKey(s, o).text());
  // The uber variant reads no state: one key for every state.
  GlslOptions uber;
  uber.uber = true;
  LightingState other = s;
  other.model.two_side = true;
  EXPECT_EQ(glslStateKey(s, uber), glslStateKey(other, uber));
  EXPECT_EQ(sourceOf(generateGlsl(s, uber)), sourceOf(generateGlsl(other, uber)));
}

}  // namespace
}  // namespace glp
