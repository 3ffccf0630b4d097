// The robust GLSL variant the stability tool compares (stability_robust.cpp), as text.
#include <gtest/gtest.h>

#include "glsl/glsl_generator.hpp"

#include "tools/stability/stability.hpp"
#include "tools/stability/stability_test_util.hpp"

namespace glp::stability {
namespace {

using namespace test_util;

TEST(StabilityRobustGlsl, UsesScaledNormsAndGuardedPow) {
  const Case& c = byName("magnitude-position");
  GlslOptions plain, robust;
  robust.robust = true;
  const GlslProgramSource p = generateGlsl(c.scene.state, plain), r = generateGlsl(c.scene.state, robust);
  EXPECT_NE(p.key, r.key);
  EXPECT_EQ(p.vertex.find("maxAbs3"), std::string::npos);
  EXPECT_NE(r.vertex.find("float maxAbs3(vec3 v)"), std::string::npos);
  EXPECT_NE(r.vertex.find("vec3 s = v / m;"), std::string::npos);
  EXPECT_LT(r.vertex.find("float maxAbs3"), r.vertex.find("vec3 normalizeVec"));  // helpers first
  // One definition of each twin.
  size_t count = 0;
  for (size_t at = r.vertex.find("vec3 normalizeVec("); at != std::string::npos; at = r.vertex.find("vec3 normalizeVec(", at + 1))
    ++count;
  EXPECT_EQ(count, 1u);
  const GlslProgramSource s0 = generateGlsl(byName("shininess-0").scene.state, robust);
  EXPECT_NE(s0.vertex.find("if (!(n_dot_x_clamped > 0.0)) return 0.0;"), std::string::npos);
  GlslOptions bug;
  bug.bug = GlslBug::UnguardedPow;
  const GlslProgramSource b0 = generateGlsl(byName("shininess-0").scene.state, bug);
  EXPECT_NE(b0.vertex.find("specularFactorUnguarded("), std::string::npos);
  EXPECT_EQ(b0.vertex.find("float specularFactor("), std::string::npos);
}

}  // namespace
}  // namespace glp::stability
