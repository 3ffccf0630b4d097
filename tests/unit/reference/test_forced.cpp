// ref::Forced: each decision inside the equation, forced to a side against its inputs,
// gives the value that side's branch gives, worked out by hand (the alternative values of
// observable coverage, docs/coverage.md). With nothing forced, evaluate() is unchanged.
#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include "reference/exact.hpp"
#include "reference/lighting.hpp"

namespace glp {
namespace {

using V3 = ref::vec3<double>;
using V4 = ref::vec4<double>;

// One directional light from +z, white; the sample at (0, 0, -3) faces away from it
// (n = (0, 0, -1)): n·VP = −1, ĥ = (0, 0, 1), n·ĥ = −1.
struct Rig {
  LightingState s = defaultLightingState();
  Rig() {
    Light& L = s.lights[0];
    L.enabled = true;
    L.position = {0, 0, 1, 0};
    L.ambient = {0.5, 0.5, 0.5, 1};
    L.diffuse = L.specular = {1, 1, 1, 1};
    s.front.ambient = s.front.diffuse = s.front.specular = {1, 1, 1, 1};
    s.front.emission = {0, 0, 0, 1};
    s.model.ambient = {0, 0, 0, 1};
    s.front.shininess = 10;
  }
  ref::Lit<double> lit(const ref::Forced& f = ref::Forced{}, V3 nrm = {0, 0, -1}) const {
    const auto plan = ref::makePlan<double>(s, dmat4(1.0));
    return ref::evaluate(plan, V3(0, 0, -3), nrm, V4(1), true, f);
  }
};

ref::Forced on0() {
  ref::Forced f;
  f.light = 0;
  return f;
}

TEST(Forced, NothingForcedIsTheEquation) {
  const Rig r;
  const auto a = r.lit(), b = r.lit(ref::Forced{});
  EXPECT_EQ(a.light[0].diffuse.x, 0.0);
  EXPECT_EQ(a.light[0].specular.x, 0.0);
  EXPECT_EQ(a.color, b.color);
}

TEST(Forced, DiffuseClampAndTheSpecularSwitch) {
  const Rig r;
  ref::Forced f = on0();
  f.diffuse = 0;  // n·VP unclamped: −1
  EXPECT_EQ(r.lit(f).light[0].diffuse.x, -1.0);
  f = on0();
  f.f = 1;  // f_i = 1, but max(n·ĥ, 0)^10 = 0
  EXPECT_EQ(r.lit(f).light[0].specular.x, 0.0);
  f.base = 0;  // n·ĥ unclamped: (−1)^10 = 1
  EXPECT_EQ(r.lit(f).light[0].specular.x, 1.0);
  f.base = -1;
  f.zero_power = 1;  // 0^10 taken as 1
  EXPECT_EQ(r.lit(f).light[0].specular.x, 1.0);
  // Another light's fields do not touch light 0.
  f.light = 1;
  EXPECT_EQ(r.lit(f).light[0].specular.x, 0.0);
}

TEST(Forced, AttenuationSpotAndCone) {
  Rig r;
  r.s.lights[0].constant_attenuation = 2;  // a directional light ignores it
  EXPECT_EQ(r.lit().light[0].ambient.x, 0.5);
  ref::Forced f = on0();
  f.attenuation = 1;  // 1/(k0 + 0·d + 0·d²) = 1/2
  EXPECT_EQ(r.lit(f).light[0].ambient.x, 0.25);
  // A 30° cone pointing away from the sample (ŝ = (0, 0, 1), −VP·ŝ = −1): spot = 0.
  r.s.lights[0].constant_attenuation = 1;
  r.s.lights[0].spot_cutoff = 30;
  r.s.lights[0].spot_direction = {0, 0, 1};
  EXPECT_EQ(r.lit().light[0].ambient.x, 0.0);
  f = on0();
  f.spot = 0;  // no cone: spot = 1
  EXPECT_EQ(r.lit(f).light[0].ambient.x, 0.5);
  f = on0();
  f.cone = 0;  // inside: max(−1, 0)^0 = 0^0 = 1
  EXPECT_EQ(r.lit(f).light[0].ambient.x, 0.5);
  r.s.lights[0].spot_exponent = 2;  // max(−1, 0)^2 = 0
  EXPECT_EQ(r.lit(f).light[0].ambient.x, 0.0);
  // Facing the light (ŝ = (0, 0, −1), −VP·ŝ = 1): inside, spot = 1; forced outside, 0.
  r.s.lights[0].spot_direction = {0, 0, -1};
  EXPECT_EQ(r.lit().light[0].ambient.x, 0.5);
  f.cone = 1;
  EXPECT_EQ(r.lit(f).light[0].ambient.x, 0.0);
}

TEST(Forced, FaceAndClampBranches) {
  Rig r;
  r.s.back.emission = {0.25, 0.25, 0.25, 1};
  r.s.front.emission = {2, 0.5, -1, 1};
  r.s.front.diffuse.w = 1.5;
  r.s.lights[0].enabled = false;
  ref::Forced f;
  EXPECT_EQ(r.lit().color, V4(1, 0.5, 0, 1));
  f.flip_face = 1;  // the back material lit (one-sided: GL never does)
  EXPECT_EQ(r.lit(f).color.x, 0.25);
  f = ref::Forced{};
  f.clamp_primary = 2;  // c_pri unclamped, then the sum clamps: 1, 0.5, 0
  EXPECT_EQ(r.lit(f).color, V4(1, 0.5, 0, 1));
  f.clamp_sum = 1;  // and the sum unclamped too
  EXPECT_EQ(r.lit(f).color, V4(2, 0.5, -1, 1));
  f = ref::Forced{};
  f.clamp_primary = 0;  // the upper branch on every channel
  EXPECT_EQ(r.lit(f).color, V4(1, 1, 1, 1));
  f = ref::Forced{};
  f.clamp_alpha = 2;  // 1.5 unclamped
  EXPECT_EQ(r.lit(f).color.w, 1.5);
}

TEST(ExactZeros, ProductsWithAZeroFactorAndAxisPermutingMatrices) {
  const dmat4 id(1.0);
  EXPECT_EQ(ref::exactZeros(id, dvec4(1, 0, 0, 0)), 0b110);
  EXPECT_EQ(ref::exactZeros(id, dvec4(0, 0, 0, 1)), 0b111);
  const dmat4 shift = glm::translate(id, glm::dvec3(0, 0, -4));  // w = 1 picks up the translation in z
  EXPECT_EQ(ref::exactZeros(shift, dvec4(0, 0, 0, 1)), 0b011);
  EXPECT_EQ(ref::exactZeros(shift, dvec4(1, 1, 0, 0)), 0b100);
  EXPECT_TRUE(ref::isAxisPermuting(id));
  EXPECT_TRUE(ref::isAxisPermuting(dmat4(dvec4(0, 2, 0, 0), dvec4(0, 0, -1, 0), dvec4(3, 0, 0, 0), dvec4(0, 0, 0, 1))));
  EXPECT_FALSE(ref::isAxisPermuting(glm::rotate(id, 0.5, glm::dvec3(0, 0, 1))));
  // x → y, y → −z, z → x: the normal (0, 0, 1) goes to x, so y and z are exactly 0.
  const dmat4 perm(dvec4(0, 1, 0, 0), dvec4(0, 0, -1, 0), dvec4(1, 0, 0, 0), dvec4(0, 0, 0, 1));
  EXPECT_EQ(ref::exactNormalZeros(perm, dvec3(0, 0, 1)), 0b110);
  EXPECT_EQ(ref::exactNormalZeros(glm::rotate(id, 0.5, glm::dvec3(0, 0, 1)), dvec3(0, 0, 1)), 0)
      << "not axis-permuting: nothing claimed";
  // A positional light at (0, 0, 5) and the vertex (0, 0, 0): x and y of P − V are 0 - 0.
  EXPECT_EQ(ref::exactLightVectorZeros(id, dvec4(0, 0, 5, 1), id, dvec3(0, 0, 0)), 0b011);
  EXPECT_EQ(ref::exactLightVectorZeros(id, dvec4(0, 0, 5, 1), id, dvec3(1, 0, 0)), 0b010);
}

}  // namespace
}  // namespace glp
