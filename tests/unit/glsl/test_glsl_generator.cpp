// The GLSL generator: disabled lights and features produce no code, the planted
// bugs change the source, uniform values are what glLight would store.
#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include "glsl/glsl_generator.hpp"
#include "glsl_sources.hpp"

namespace glp {
namespace {

bool has(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }

/// Vertex + fragment source of `s`, per-vertex stage unless told otherwise.
std::string source(const LightingState& s, GlslBug bug = GlslBug::None,
                   GlslOptions::Stage stage = GlslOptions::Stage::PerVertex) {
  const GlslProgramSource p = generateGlsl(s, GlslOptions{stage, bug});
  return p.vertex + "\n" + p.fragment;
}

/// One white directional light 0 from +z, white diffuse and specular material.
LightingState oneLight() {
  LightingState s = defaultLightingState();
  s.lights[0].enabled = true;
  s.front.specular = {1, 1, 1, 1};
  s.front.shininess = 10;
  return s;
}

TEST(GlslGenerator, OnlyEnabledLightsHaveCode) {
  LightingState s = defaultLightingState();
  s.lights[3].enabled = true;
  s.lights[3].diffuse = {1, 1, 1, 1};
  const GlslProgramSource p = generateGlsl(s, {});
  const std::string src = p.vertex + p.fragment;
  EXPECT_TRUE(has(src, "light3_")) << src;
  for (int i = 0; i < kMaxLights; ++i) {
    if (i == 3) continue;
    EXPECT_FALSE(has(src, "light" + std::to_string(i))) << "light " << i << " has code:\n" << src;
  }
  for (const GlslUniform& u : p.uniforms) EXPECT_FALSE(has(u.name, "light0")) << u.name;
}

TEST(GlslGenerator, EnabledLightWithBlackColoursHasNoCode) {
  LightingState s = oneLight();
  s.lights[5].enabled = true;  // ambient, diffuse and specular all (0,0,0): no term
  EXPECT_FALSE(has(source(s), "light5"));
}

TEST(GlslGenerator, SpotCodeOnlyBelowCutoff180) {
  LightingState s = oneLight();
  EXPECT_FALSE(has(source(s), "spot"));
  s.lights[0].spot_cutoff = 30;
  const std::string src = source(s);
  EXPECT_TRUE(has(src, "spotFactor("));
  EXPECT_TRUE(has(src, "u_light0_spot_direction"));
}

TEST(GlslGenerator, AttenuationCodeOnlyForAttenuatedPositionalLights) {
  LightingState s = oneLight();
  s.lights[0].linear_attenuation = 0.5;  // directional: attenuation is 1 whatever k is
  EXPECT_FALSE(has(source(s), "attenuationFactor"));
  EXPECT_FALSE(has(source(s), "u_light0_k"));
  s.lights[0].position = {1, 2, 3, 1};
  s.lights[0].linear_attenuation = 0;  // k = (1,0,0): 1 / 1 = 1
  EXPECT_FALSE(has(source(s), "attenuationFactor"));
  s.lights[0].quadratic_attenuation = 0.25;
  EXPECT_TRUE(has(source(s), "attenuationFactor(true, u_light0_k.x"));
}

TEST(GlslGenerator, TwoSidedCodeOnlyWithTwoSide) {
  LightingState s = oneLight();
  std::string src = source(s);
  EXPECT_FALSE(has(src, "back"));
  EXPECT_FALSE(has(src, "gl_FrontFacing"));
  s.model.two_side = true;
  src = source(s);
  EXPECT_TRUE(has(src, "v_back = shade_back(V, -n)"));
  EXPECT_TRUE(has(src, "gl_FrontFacing ? v_front : v_back"));
  EXPECT_TRUE(has(src, "u_back_shininess"));
  src = source(s, GlslBug::None, GlslOptions::Stage::PerFragment);
  EXPECT_TRUE(has(src, "gl_FrontFacing ? shade_front(V, n) : shade_back(V, -n)"));
}

TEST(GlslGenerator, ColourMaterialCodeOnlyWhenEnabled) {
  LightingState s = oneLight();
  GlslProgramSource p = generateGlsl(s, {});
  EXPECT_FALSE(has(p.vertex, "color"));
  EXPECT_FALSE(p.uses_color);
  s.color_material.enabled = true;  // GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE
  p = generateGlsl(s, {});
  EXPECT_TRUE(p.uses_color);
  EXPECT_TRUE(has(p.vertex, "in vec4 in_color"));
  EXPECT_TRUE(has(p.vertex, "vec3 d_cm = color.rgb;"));
  EXPECT_TRUE(has(p.vertex, "float alpha = color.a;"));  // lit alpha = d_cm's alpha
  EXPECT_TRUE(has(p.vertex, "vec3 s_cm = u_front_specular;"));
}

TEST(GlslGenerator, SeparateSpecularOnlyWhenEnabled) {
  LightingState s = oneLight();
  EXPECT_FALSE(has(source(s), "vec3 sec"));
  s.model.separate_specular = true;
  const std::string src = source(s);
  EXPECT_TRUE(has(src, "sec += light0_specular;"));
  EXPECT_TRUE(has(src, "clamp(clamp(pri, 0.0, 1.0) + clamp(sec, 0.0, 1.0), 0.0, 1.0)"));
}

TEST(GlslGenerator, ViewerAndSpecularModelAreSpecialised) {
  LightingState s = oneLight();
  EXPECT_TRUE(has(source(s), "halfVector(light0_vp, V, false)"));
  s.model.local_viewer = true;
  EXPECT_TRUE(has(source(s), "halfVector(light0_vp, V, true)"));
  s.specular_model = SpecularModel::Phong;
  const std::string src = source(s);
  EXPECT_FALSE(has(src, "halfVector"));
  EXPECT_TRUE(has(src, "reflectVector(n, light0_vp)"));
  EXPECT_TRUE(has(src, "vec3 to_eye = normalizeVec(-V);"));
}

TEST(GlslGenerator, NormalizeAndRescaleAsTheStateSays) {
  LightingState s = oneLight();
  EXPECT_TRUE(has(source(s), "eyeNormal(u_eyeFromObjectInv, in_normal_obj, false, false)"));
  s.rescale_normal = true;
  EXPECT_TRUE(has(source(s), "eyeNormal(u_eyeFromObjectInv, in_normal_obj, true, false)"));
  s.normalize = true;  // GL_NORMALIZE wins: rescaling first changes nothing
  EXPECT_TRUE(has(source(s), "eyeNormal(u_eyeFromObjectInv, in_normal_obj, false, true)"));
}

TEST(GlslGenerator, ZeroTermsAreOmitted) {
  LightingState s = oneLight();
  s.model.ambient = {0, 0, 0, 1};
  std::string src = source(s);
  EXPECT_FALSE(has(src, "u_scene_ambient"));
  EXPECT_FALSE(has(src, "emission"));      // material emission is black
  EXPECT_FALSE(has(src, "light0_ambient"));  // light 0's ambient is black
  EXPECT_TRUE(has(src, "light0_diffuse"));
  s.front.specular = {0, 0, 0, 1};
  src = source(s);
  EXPECT_FALSE(has(src, "specularFactor"));
  EXPECT_FALSE(has(src, "halfVector"));
  s.front.emission = {0.5, 0, 0, 1};
  EXPECT_TRUE(has(source(s), "pri += u_front_emission;"));
}

TEST(GlslGenerator, PerFragmentLightsInTheFragmentShader) {
  const GlslProgramSource p = generateGlsl(oneLight(), {GlslOptions::Stage::PerFragment, GlslBug::None});
  EXPECT_FALSE(has(p.vertex, "shade_front"));
  EXPECT_TRUE(has(p.vertex, "flat out vec3 v_normal_eye;"));
  EXPECT_TRUE(has(p.fragment, "out_color = shade_front(V, n);"));
  EXPECT_TRUE(has(p.fragment, "specularFactor("));
  const GlslProgramSource v = generateGlsl(oneLight(), {});
  EXPECT_TRUE(has(v.fragment, "flat in vec4 v_front;"));
  EXPECT_FALSE(has(v.fragment, "specularFactor("));
  EXPECT_NE(p.key, v.key);
}

TEST(GlslGenerator, OnlyUsedTwinsAreEmittedAndAllTwinsExist) {
  for (const char* twin : {"dotClamped", "normalizeVec", "eyeNormal", "lightVector", "attenuationFactor",
                           "spotFactor", "halfVector", "reflectVector", "specularFactor"})
    EXPECT_TRUE(has(std::string(glsl_files::lighting), std::string("//@ ") + twin + "\n")) << twin;
  const std::string src = source(oneLight());
  EXPECT_FALSE(has(src, "reflectVector"));
  EXPECT_FALSE(has(src, "attenuationFactor"));
  EXPECT_FALSE(has(src, "//@"));
  // GL's 0^0 = 1 is answered explicitly (GLSL's pow(0, 0) is undefined).
  EXPECT_TRUE(has(src, "if (shininess == 0.0) return 1.0;"));
}

/// A state that exercises every planted bug.
LightingState bugState() {
  LightingState s = oneLight();
  s.lights[0].spot_cutoff = 45;  // directional spot
  Light& L = s.lights[1];
  L.enabled = true;
  L.ambient = {0.2, 0.2, 0.2, 1};
  L.diffuse = {1, 1, 1, 1};
  L.position = {0, 0, 5, 1};
  L.linear_attenuation = 0.5;
  s.model.two_side = true;
  s.rescale_normal = true;
  return s;
}

TEST(GlslGenerator, EachPlantedBugChangesTheSource) {
  const LightingState s = bugState();
  const std::string good = source(s);
  const std::pair<GlslBug, std::string> expected[] = {
      {GlslBug::SpecularWithoutFacingTest, "specularFactor(1.0, max(light0_n_dot_h, 0.0)"},
      {GlslBug::AttenuationOffAmbient, "vec3 light1_ambient = (a_cm * u_light1_ambient);"},
      {GlslBug::BackFaceFrontNormal, "v_back = shade_back(V, n)"},
      {GlslBug::RescaleAsNormalize, "in_normal_obj, false, true)"},
      {GlslBug::HalfVectorWrongViewer, "halfVector(light0_vp, V, true)"},
  };
  for (const auto& [bug, text] : expected) {
    const std::string bad = source(s, bug);
    EXPECT_NE(bad, good) << glslBugName(bug);
    EXPECT_TRUE(has(bad, text)) << glslBugName(bug) << ":\n" << bad;
    EXPECT_FALSE(has(good, text)) << glslBugName(bug);
  }
  const std::string bad = source(s, GlslBug::SpotIgnoredOnDirectional);
  EXPECT_TRUE(has(good, "light0_spot"));
  EXPECT_FALSE(has(bad, "light0_spot"));
}

TEST(GlslGenerator, TermPassesShareTheSceneProgram) {
  // Passes differ only in uniform values: the key of the scene's program is stable
  // under the zeroing makePasses does, because the backend generates from the scene.
  const LightingState s = bugState();
  EXPECT_EQ(generateGlsl(s, {}).key, generateGlsl(s, {}).key);
  LightingState other = s;
  other.model.local_viewer = true;
  EXPECT_NE(generateGlsl(s, {}).key, generateGlsl(other, {}).key);
}

const GlslUniformValue& find(const std::vector<GlslUniformValue>& vs, const std::string& name) {
  for (const auto& v : vs)
    if (v.name == name) return v;
  throw std::runtime_error("no uniform " + name);
}

TEST(GlslGenerator, UniformValuesAreWhatGlLightStores) {
  LightingState s = bugState();
  // Light specified under a modelview that translates by (1,2,3) and turns 90° about z.
  s.eyeFromLight = glm::rotate(glm::translate(dmat4(1.0), dvec3(1, 2, 3)), glm::radians(90.0), dvec3(0, 0, 1));
  s.lights[1].position = {1, 0, 0, 1};
  s.lights[1].spot_direction = {2, 0, 0};  // not unit: GL normalizes it
  s.lights[1].spot_cutoff = 60;
  const GlslProgramSource p = generateGlsl(s, {});
  const auto vs = glslUniformValues(p, s, dmat4(1.0), dmat4(1.0), true);
  // rotate (1,0,0) -> (0,1,0), then translate: (1,3,3,1).
  const auto& pos = find(vs, "u_light1_position").value;
  EXPECT_NEAR(pos[0], 1.0f, 1e-6);
  EXPECT_NEAR(pos[1], 3.0f, 1e-6);
  EXPECT_NEAR(pos[2], 3.0f, 1e-6);
  EXPECT_EQ(pos[3], 1.0f);
  // Upper 3x3 only (no translation), then unit length: (0,1,0).
  const auto& dir = find(vs, "u_light1_spot_direction").value;
  EXPECT_NEAR(dir[0], 0.0f, 1e-7);
  EXPECT_NEAR(dir[1], 1.0f, 1e-7);
  EXPECT_NEAR(dir[2], 0.0f, 1e-7);
  EXPECT_NEAR(find(vs, "u_light1_cos_cutoff").value[0], 0.5f, 1e-7);  // cos 60°
  EXPECT_EQ(find(vs, "u_light1_k").value, (std::vector<float>{1.0f, 0.5f, 0.0f}));
  EXPECT_EQ(find(vs, "u_clamp").value[0], 1.0f);
  // A term pass with light 1's diffuse zeroed gets 0 in the same uniform.
  LightingState pass = s;
  pass.lights[1].diffuse = {0, 0, 0, 1};
  EXPECT_EQ(find(glslUniformValues(p, pass, dmat4(1.0), dmat4(1.0), false), "u_light1_diffuse").value,
            (std::vector<float>{0, 0, 0}));
  // The normal matrix is the inverse of the upper 3x3: scale 2 -> 0.5 on the diagonal.
  // (Keep the returned vector alive: find() returns a reference into it.)
  const auto scaled = glslUniformValues(p, s, glm::scale(dmat4(1.0), dvec3(2.0)), dmat4(1.0), true);
  EXPECT_EQ(find(scaled, "u_eyeFromObjectInv").value, (std::vector<float>{0.5f, 0, 0, 0, 0.5f, 0, 0, 0, 0.5f}));
  // Not transposed, column-major: the shear x += y (M[1][0] = 1) has the inverse
  // x -= y, i.e. column 1 = (-1, 1, 0).
  dmat4 shear(1.0);
  shear[1][0] = 1.0;
  const auto sheared = glslUniformValues(p, s, shear, dmat4(1.0), true);
  EXPECT_EQ(find(sheared, "u_eyeFromObjectInv").value, (std::vector<float>{1, 0, 0, -1, 1, 0, 0, 0, 1}));
}

}  // namespace
}  // namespace glp
