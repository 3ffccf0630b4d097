// The reference evaluator against values worked out by hand (GL 2.1 §2.14.1).
#include <gtest/gtest.h>

#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "reference/lighting.hpp"
#include "reference/terms.hpp"

namespace glp {
namespace {

using V3 = ref::vec3<double>;
using V4 = ref::vec4<double>;

struct Fixture {
  LightingState s = defaultLightingState();
  dmat4 eyeFromObject{1.0};
  ref::Lit<double> lit(V3 pos, V3 nrm, V4 color = V4(1), bool front = true) const {
    const auto plan = ref::makePlan<double>(s, eyeFromObject);
    return ref::evaluate(plan, pos, nrm, color, front);
  }
};

constexpr double kEps = 1e-12;

void expectVec(const V3& got, const V3& want, double eps = kEps) {
  EXPECT_NEAR(got.x, want.x, eps);
  EXPECT_NEAR(got.y, want.y, eps);
  EXPECT_NEAR(got.z, want.z, eps);
}

Fixture headOn() {
  Fixture f;
  Light& L = f.s.lights[0];
  L.enabled = true;
  L.position = {0, 0, 1, 0};
  L.ambient = {0.1, 0.2, 0.3, 1};
  L.diffuse = {1, 1, 1, 1};
  L.specular = {1, 1, 1, 1};
  f.s.front.ambient = {0.5, 0.5, 0.5, 1};
  f.s.front.diffuse = {0.4, 0.6, 0.8, 0.25};
  f.s.front.specular = {0.1, 0.1, 0.1, 1};
  f.s.front.emission = {0.01, 0.02, 0.03, 1};
  f.s.front.shininess = 10;
  f.s.model.ambient = {0.2, 0.2, 0.2, 1};
  return f;
}

TEST(Reference, EveryTermHeadOn) {
  const Fixture f = headOn();
  const auto r = f.lit({0, 0, -5}, {0, 0, 1});
  expectVec(r.emission, {0.01, 0.02, 0.03});
  expectVec(r.scene_ambient, {0.1, 0.1, 0.1});          // a_cm * a_cs
  expectVec(r.light[0].ambient, {0.05, 0.1, 0.15});      // a_cm * a_cl
  expectVec(r.light[0].diffuse, {0.4, 0.6, 0.8});        // n·VP = 1
  expectVec(r.light[0].specular, {0.1, 0.1, 0.1});       // ĥ = n, 1^10
  // Sum 0.66, 0.92, 1.18 -> clamped; alpha is the diffuse alpha.
  EXPECT_NEAR(r.color.x, 0.66, kEps);
  EXPECT_NEAR(r.color.y, 0.92, kEps);
  EXPECT_EQ(r.color.z, 1.0);
  EXPECT_EQ(r.color.w, 0.25);
  EXPECT_NEAR(r.primary.z, 1.18, kEps);
}

TEST(Reference, BlinnAndPhongAtSixtyDegrees) {
  Fixture f = headOn();
  f.s.lights[0].position = {std::sqrt(3.0) / 2, 0, 0.5, 0};  // VP at 60° from n
  f.s.front.shininess = 4;
  auto r = f.lit({0, 0, -5}, {0, 0, 1});
  expectVec(r.light[0].diffuse, {0.2, 0.3, 0.4});  // 0.5 * d_cm
  // h = VP + (0,0,1) = (√3/2, 0, 3/2): n·ĥ = cos 30°; (√3/2)^4 = 9/16.
  EXPECT_NEAR(r.light[0].n_dot_h, std::sqrt(3.0) / 2, kEps);
  expectVec(r.light[0].specular, V3(0.1 * 9.0 / 16.0));
  // Phong: R = 2(n·VP)n − VP = (−√3/2, 0, 1/2); R·(0,0,1) = 1/2; 0.5^4.
  f.s.specular_model = SpecularModel::Phong;
  r = f.lit({0, 0, -5}, {0, 0, 1});
  expectVec(r.light[0].specular, V3(0.1 / 16.0));
}

TEST(Reference, LocalViewerChangesTheHalfVector) {
  Fixture f = headOn();
  f.s.lights[0].position = {1, 0, 1, 0};  // 45°
  f.s.front.shininess = 8;
  // Vertex at (2,0,-2): VP_e = (−1,0,1)/√2, so h = (0,0,√2) and ĥ = n.
  f.s.model.local_viewer = true;
  auto r = f.lit({2, 0, -2}, {0, 0, 1});
  EXPECT_NEAR(r.light[0].n_dot_h, 1.0, kEps);
  expectVec(r.light[0].specular, V3(0.1));
  // Infinite viewer: n·ĥ = cos 22.5°.
  f.s.model.local_viewer = false;
  r = f.lit({2, 0, -2}, {0, 0, 1});
  const double c = std::cos(M_PI / 8);
  EXPECT_NEAR(r.light[0].n_dot_h, c, kEps);
  expectVec(r.light[0].specular, V3(0.1 * std::pow(c, 8)));
}

TEST(Reference, AttenuationAppliesToAmbientToo) {
  Fixture f = headOn();
  Light& L = f.s.lights[0];
  L.position = {0, 0, 1, 1};  // positional, d = 2 from (0,0,-1)
  L.constant_attenuation = 1;
  L.linear_attenuation = 0.5;
  L.quadratic_attenuation = 0.25;  // 1 + 1 + 1 = 3
  auto r = f.lit({0, 0, -1}, {0, 0, 1});
  EXPECT_NEAR(r.light[0].distance, 2.0, kEps);
  EXPECT_NEAR(r.light[0].attenuation, 1.0 / 3.0, kEps);
  expectVec(r.light[0].ambient, V3(0.05, 0.1, 0.15) / 3.0);
  expectVec(r.light[0].diffuse, V3(0.4, 0.6, 0.8) / 3.0);
  // w = 2 is homogeneous: (0,0,2,2) is the point (0,0,1), the same light.
  L.position = {0, 0, 2, 2};
  r = f.lit({0, 0, -1}, {0, 0, 1});
  expectVec(r.light[0].diffuse, V3(0.4, 0.6, 0.8) / 3.0);
  // Directional lights are never attenuated.
  L.position = {0, 0, 1, 0};
  r = f.lit({0, 0, -1}, {0, 0, 1});
  EXPECT_EQ(r.light[0].attenuation, 1.0);
}

TEST(Reference, SpotConeExponentAndCutoff) {
  Fixture f = headOn();
  Light& L = f.s.lights[0];
  L.position = {0, 0, 0, 1};
  L.spot_direction = {0, 0, -1};
  L.spot_exponent = 2;
  const V3 v(1, 0, -1);                        // 45° off the spot axis
  const V3 n = glm::normalize(V3(-1, 0, 1));  // facing the light: n·VP = 1
  L.spot_cutoff = 60;
  auto r = f.lit(v, n);
  EXPECT_NEAR(r.light[0].spot, 0.5, kEps);     // cos²45°
  expectVec(r.light[0].diffuse, V3(0.2, 0.3, 0.4));
  L.spot_cutoff = 30;                          // outside the cone
  r = f.lit(v, n);
  EXPECT_EQ(r.light[0].spot, 0.0);
  expectVec(r.light[0].ambient, V3(0));        // spot multiplies ambient too
  L.spot_cutoff = 180;
  r = f.lit(v, n);
  EXPECT_EQ(r.light[0].spot, 1.0);
  L.spot_cutoff = 60;
  L.spot_exponent = 0;                         // cos^0 = 1 inside the cone
  r = f.lit(v, n);
  EXPECT_EQ(r.light[0].spot, 1.0);
}

TEST(Reference, SpotAppliesToDirectionalLights) {
  Fixture f = headOn();
  Light& L = f.s.lights[0];
  L.position = {0, 0, 1, 0};        // −VP = (0,0,−1)
  L.spot_direction = {0, 0.6, -0.8};
  L.spot_exponent = 2;
  L.spot_cutoff = 45;               // cos 45° < 0.8: inside
  auto r = f.lit({0, 0, -1}, {0, 0, 1});
  EXPECT_NEAR(r.light[0].spot, 0.64, kEps);
  L.spot_cutoff = 30;               // cos 30° > 0.8: outside
  r = f.lit({0, 0, -1}, {0, 0, 1});
  EXPECT_EQ(r.light[0].spot, 0.0);
}

TEST(Reference, TwoSidedUsesBackMaterialAndFlippedNormal) {
  Fixture f = headOn();
  f.s.lights[0].position = {0, 0, -1, 0};  // behind the surface
  f.s.back.diffuse = {0.9, 0.1, 0.2, 0.5};
  f.s.model.two_side = true;
  auto r = f.lit({0, 0, -1}, {0, 0, 1}, V4(1), /*front=*/false);
  EXPECT_TRUE(r.back);
  EXPECT_NEAR(r.light[0].n_dot_vp, 1.0, kEps);
  expectVec(r.light[0].diffuse, {0.9, 0.1, 0.2});
  EXPECT_EQ(r.color.w, 0.5);
  // Without two-sided lighting the front material and n are used: unlit, no specular.
  f.s.model.two_side = false;
  r = f.lit({0, 0, -1}, {0, 0, 1}, V4(1), false);
  EXPECT_FALSE(r.back);
  expectVec(r.light[0].diffuse, V3(0));
  expectVec(r.light[0].specular, V3(0));
}

TEST(Reference, SeparateSpecularGoesToTheSecondaryColour) {
  Fixture f = headOn();
  f.s.model.separate_specular = true;
  f.s.front.specular = {0.7, 0.7, 0.7, 1};
  const auto r = f.lit({0, 0, -5}, {0, 0, 1});
  expectVec(r.secondary, V3(0.7));
  EXPECT_NEAR(r.primary.x, 0.56, kEps);  // 0.01 + 0.1 + 0.05 + 0.4
  // clamp(clamp(pri) + clamp(sec)): 0.56 + 0.7 -> 1
  EXPECT_EQ(r.color.x, 1.0);
}

TEST(Reference, ColourMaterialModes) {
  const V4 c(0.3, 0.4, 0.5, 0.7);
  struct Case { ColorMaterialMode mode; };
  Fixture f = headOn();
  f.s.color_material.enabled = true;

  f.s.color_material.mode = ColorMaterialMode::Diffuse;
  auto r = f.lit({0, 0, -5}, {0, 0, 1}, c);
  expectVec(r.light[0].diffuse, {0.3, 0.4, 0.5});
  EXPECT_EQ(r.color.w, 0.7);  // alpha follows the tracked diffuse

  f.s.color_material.mode = ColorMaterialMode::Ambient;
  r = f.lit({0, 0, -5}, {0, 0, 1}, c);
  expectVec(r.scene_ambient, {0.06, 0.08, 0.1});
  expectVec(r.light[0].ambient, {0.03, 0.08, 0.15});
  expectVec(r.light[0].diffuse, {0.4, 0.6, 0.8});
  EXPECT_EQ(r.color.w, 0.25);

  f.s.color_material.mode = ColorMaterialMode::AmbientAndDiffuse;
  r = f.lit({0, 0, -5}, {0, 0, 1}, c);
  expectVec(r.scene_ambient, {0.06, 0.08, 0.1});
  expectVec(r.light[0].diffuse, {0.3, 0.4, 0.5});

  f.s.color_material.mode = ColorMaterialMode::Specular;
  r = f.lit({0, 0, -5}, {0, 0, 1}, c);
  expectVec(r.light[0].specular, {0.3, 0.4, 0.5});

  f.s.color_material.mode = ColorMaterialMode::Emission;
  r = f.lit({0, 0, -5}, {0, 0, 1}, c);
  expectVec(r.emission, {0.3, 0.4, 0.5});

  // Face FRONT only: a back face (two-sided) keeps its own material.
  f.s.color_material.mode = ColorMaterialMode::Diffuse;
  f.s.color_material.face = Face::Front;
  f.s.model.two_side = true;
  f.s.lights[0].position = {0, 0, -1, 0};
  r = f.lit({0, 0, -1}, {0, 0, 1}, c, false);
  expectVec(r.light[0].diffuse, {0.8, 0.8, 0.8});  // GL's default back diffuse
}

TEST(Reference, NormalizeVersusRescale) {
  Fixture f = headOn();
  // Uniform scale 2: n M⁻¹ halves the normal; rescale and normalize both restore it.
  f.eyeFromObject = glm::scale(dmat4(1.0), dvec3(2, 2, 2));
  auto r = f.lit({0, 0, -1}, {0, 0, 1});
  EXPECT_NEAR(r.light[0].n_dot_vp, 0.5, kEps);
  f.s.rescale_normal = true;
  r = f.lit({0, 0, -1}, {0, 0, 1});
  EXPECT_NEAR(r.light[0].n_dot_vp, 1.0, kEps);
  // Non-uniform scale (1,1,4), n = (0,0.6,0.8): n M⁻¹ = (0,0.6,0.2).
  f.eyeFromObject = glm::scale(dmat4(1.0), dvec3(1, 1, 4));
  f.s.rescale_normal = false;
  r = f.lit({0, 0, -1}, {0, 0.6, 0.8});
  EXPECT_NEAR(r.light[0].n_dot_vp, 0.2, kEps);
  f.s.rescale_normal = true;  // factor 1/|third row of M⁻¹| = 4: exact only for uniform scale
  r = f.lit({0, 0, -1}, {0, 0.6, 0.8});
  EXPECT_NEAR(r.light[0].n_dot_vp, 0.8, kEps);
  f.s.normalize = true;       // normalize wins
  r = f.lit({0, 0, -1}, {0, 0.6, 0.8});
  EXPECT_NEAR(r.light[0].n_dot_vp, 0.2 / std::sqrt(0.4), kEps);
  // A non-unit input normal under identity: rescale keeps its length, normalize does not.
  f.eyeFromObject = dmat4(1.0);
  f.s.normalize = false;
  r = f.lit({0, 0, -1}, {0, 0, 2.5});
  EXPECT_NEAR(r.light[0].n_dot_vp, 2.5, kEps);
  f.s.normalize = true;
  r = f.lit({0, 0, -1}, {0, 0, 2.5});
  EXPECT_NEAR(r.light[0].n_dot_vp, 1.0, kEps);
}

TEST(Reference, ShininessZeroIsZeroToTheZero) {
  Fixture f = headOn();
  f.s.front.shininess = 0;
  f.s.lights[0].position = {1, 0, 0, 0};
  // n faces away from the viewer: n·VP = 0.6 > 0 but n·ĥ = −0.2/√2 < 0.
  const V3 n(0.6, 0, -0.8);
  auto r = f.lit({0, 0, -1}, n);
  EXPECT_LT(r.light[0].n_dot_h, 0);
  expectVec(r.light[0].specular, V3(0.1));  // (n ⊙ ĥ)^0 = 0^0 = 1 (GL 2.1 §2.1.1)
  f.s.front.shininess = 2;
  r = f.lit({0, 0, -1}, n);
  expectVec(r.light[0].specular, V3(0));
  // Light behind the surface: f = 0, no specular even at shininess 0.
  f.s.front.shininess = 0;
  f.s.lights[0].position = {-1, 0, 0, 0};
  r = f.lit({0, 0, -1}, n);
  expectVec(r.light[0].specular, V3(0));
}

TEST(Reference, NegativeAndLargeColoursClampOnlyAtTheEnd) {
  Fixture f = headOn();
  f.s.lights[0].diffuse = {-1, 3, 0.5, 1};
  f.s.front.specular = {0, 0, 0, 1};
  f.s.front.emission = {0, 0, 0, 1};
  f.s.model.ambient = {0, 0, 0, 1};
  f.s.lights[0].ambient = {0, 0, 0, 1};
  auto r = f.lit({0, 0, -5}, {0, 0, 1});
  expectVec(r.light[0].diffuse, {-0.4, 1.8, 0.4});
  EXPECT_EQ(r.color.x, 0.0);
  EXPECT_EQ(r.color.y, 1.0);
  EXPECT_NEAR(r.color.z, 0.4, kEps);
  f.s.clamp_color = false;  // GL_CLAMP_VERTEX_COLOR FALSE
  r = f.lit({0, 0, -5}, {0, 0, 1});
  EXPECT_NEAR(r.color.x, -0.4, kEps);
  EXPECT_NEAR(r.color.y, 1.8, kEps);
}

TEST(Reference, LightsAreStoredInEyeSpaceWithTheirModelview) {
  Fixture f = headOn();
  // A rotation of −90° about y maps +x to +z: R_y(θ)x = (cos θ, 0, −sin θ).
  f.s.eyeFromLight = glm::rotate(dmat4(1.0), -M_PI / 2, dvec3(0, 1, 0));
  f.s.lights[0].position = {1, 0, 0, 0};
  const auto plan = ref::makePlan<double>(f.s, f.eyeFromObject);
  ASSERT_EQ(plan.lights.size(), 1u);
  EXPECT_NEAR(plan.lights[0].position_eye.z, 1.0, kEps);
  EXPECT_NEAR(plan.lights[0].position_eye.x, 0.0, kEps);
}

TEST(Reference, FloatAndLongDoubleAgreeWithDouble) {
  Fixture f = headOn();
  f.s.lights[0].position = {0.3, 0.4, 0.8, 0};
  f.s.front.shininess = 64;
  const auto pd = ref::makePlan<double>(f.s, f.eyeFromObject);
  const auto pf = ref::makePlan<float>(f.s, f.eyeFromObject);
  const auto pl = ref::makePlan<long double>(f.s, f.eyeFromObject);
  const V3 n = glm::normalize(V3(0.1, 0.2, 0.9));
  const auto rd = ref::evaluate(pd, V3(0.1, 0.2, -3), n, V4(1), true);
  const auto rf = ref::evaluate(pf, ref::vec3<float>(0.1f, 0.2f, -3.f), ref::vec3<float>(n), ref::vec4<float>(1), true);
  const auto rl = ref::evaluate(pl, ref::vec3<long double>(0.1, 0.2, -3), ref::vec3<long double>(n), ref::vec4<long double>(1), true);
  // float: a few ULPs amplified by shininess 64 (condition number s).
  EXPECT_NEAR(rf.light[0].specular.x, rd.light[0].specular.x, 64 * 16 * 6e-8);
  EXPECT_NEAR(double(rl.light[0].specular.x), rd.light[0].specular.x, 1e-13);
}

}  // namespace
}  // namespace glp
