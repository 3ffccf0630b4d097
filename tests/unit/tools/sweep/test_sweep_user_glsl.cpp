// A user's own GLSL lighting code under the contract of src/gl/backend_user_glsl.hpp:
// the planted bugs of tests/user_glsl/ (docs/lighting-facts.md §6) are each caught, reduced to a
// minimal reproducer that names the failing term, and exit 1; the correct shader passes.
#include <nlohmann/json.hpp>

#include "gl/backend_user_glsl.hpp"
#include "gl_skip.hpp"
#include "test_sweep_util.hpp"

namespace glp::sweep_test {
namespace {

TEST(UserGlslSource, DefinesGoAfterTheVersionLineAndKeepLineNumbers) {
  LightingState s = defaultLightingState();
  s.lights[0].enabled = s.lights[5].enabled = true;
  s.model.two_side = true;
  s.color_material.enabled = true;
  s.color_material.face = Face::Back;
  s.color_material.mode = ColorMaterialMode::Diffuse;
  const std::string out = userGlslSource("// c\n#version 120\nvoid main() {}\n", s);
  EXPECT_EQ(out.rfind("// c\n#version 120\n#define GLP_MAX_LIGHTS 8\n", 0), 0u) << out;
  for (const char* d : {"#define GLP_LIGHT0 1\n", "#define GLP_LIGHT1 0\n", "#define GLP_LIGHT5 1\n",
                        "#define GLP_TWO_SIDE 1\n", "#define GLP_LOCAL_VIEWER 0\n", "#define GLP_COLOR_MATERIAL 1\n",
                        "#define GLP_COLOR_MATERIAL_FACE 0x0405\n", "#define GLP_COLOR_MATERIAL_MODE 0x1201\n",
                        "#line 3\nvoid main() {}\n"})
    EXPECT_NE(out.find(d), std::string::npos) << d;
  EXPECT_EQ(userGlslSource("void main() {}", s).rfind("#define GLP_MAX_LIGHTS 8\n", 0), 0u);
}

class UserGlsl : public TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    if (auto why = unavailable("ff-egl-llvmpipe")) GLP_SKIP_WITHOUT_GL(*why);
  }
};

struct Planted {
  const char* shader;  // tests/user_glsl/<shader>.vert
  const char* cases;   // the cases that exercise it
  const char* term;    // the term it fails
  size_t lights;       // lights left in the reduced state
};

class PlantedUserGlsl : public UserGlsl, public ::testing::WithParamInterface<Planted> {};

TEST_P(PlantedUserGlsl, IsCaughtReducedToTheFailingTermAndExitsOne) {
  const Planted& p = GetParam();
  const std::string id = std::string("user-glsl:") + p.shader;
  CliRun r = glparity("sweep --user-glsl '" + userGlsl(p.shader) + "' --include '" + p.cases + "' --out '" + path("out") +
                      "' --junit '" + path("j.xml") + "' --jobs 1");
  ASSERT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find(p.cases + std::string(" [") + id + "] fail: " + p.term), std::string::npos) << r.out;
  EXPECT_NE(readText(path("out/failures.txt")).find(p.cases + std::string("\t") + id + "\tfail\t" + p.term),
            std::string::npos);
  const std::string junit = readText(path("j.xml"));
  const size_t at = junit.find("<failure type=\"fail\" message=\"" + std::string(p.term) + ":");
  ASSERT_NE(at, std::string::npos) << junit;
  // The message: the term, the worst pixel and the path of the term's diff image.
  const size_t from = junit.find("message=\"", at) + 9;
  const std::string message = junit.substr(from, junit.find('"', from) - from);
  EXPECT_NE(message.find(", worst pixel ("), std::string::npos) << message;
  const size_t heat = message.find("; heat map ");
  ASSERT_NE(heat, std::string::npos) << message;
  const std::string heat_map = message.substr(heat + 11);
  EXPECT_NE(heat_map.find(std::string(p.term) + ".error.png"), std::string::npos) << heat_map;
  EXPECT_TRUE(fs::is_regular_file(heat_map)) << heat_map;

  // The reduced reproducer: still the same term, one light, GL calls beside it.
  const std::string reduced = path("out/repro/" + std::string(p.cases) + ".user-glsl_" + p.shader + ".min.json");
  ASSERT_TRUE(fs::exists(reduced)) << r.out;
  const nlohmann::json j = nlohmann::json::parse(readText(reduced));
  EXPECT_NE(j.at("description").get<std::string>().find(std::string(" reduced for ") + id + ": " + p.term + ":"),
            std::string::npos)
      << j.at("description");
  size_t lights = 0;
  for (const auto& l : j.at("lights")) lights += l.value("enabled", true);
  EXPECT_EQ(lights, p.lights) << "fewest lights";
  EXPECT_NE(readText(path("out/repro/" + std::string(p.cases) + ".user-glsl_" + p.shader + ".min.c")).find("GL_LIGHTING"),
            std::string::npos);

  // `glparity state` on it prints the GL calls that set it.
  r = glparity("state '" + reduced + "'");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("glEnable(GL_LIGHTING);"), std::string::npos) << r.out;
  if (p.lights > 0) {
    EXPECT_NE(r.out.find("glLightfv(GL_LIGHT"), std::string::npos) << r.out;
  }

  // It replays with the command its description gives: the bug still fails the same term.
  const std::string description = j.at("description").get<std::string>();
  const size_t q0 = description.find("`glparity "), q1 = description.find("` replays it");
  ASSERT_TRUE(q0 != std::string::npos && q1 != std::string::npos && q0 < q1) << description;
  const std::string replay = description.substr(q0 + 10, q1 - q0 - 10);
  r = glparity(replay + " --out '" + path("replay") + "'");
  EXPECT_EQ(r.code, 1) << replay << "\n" << r.out;
  EXPECT_NE(r.out.find(std::string(" [") + id + "] fail: " + p.term + ":"), std::string::npos) << r.out;
  // ... the correct shader under the same name passes it.
  r = glparity("sweep --scene '" + reduced + "' --user-glsl '" + std::string(p.shader) + "=" + userGlsl("correct") +
               "' --reduce none --out '" + path("fixed") + "'");
  EXPECT_EQ(r.code, 0) << r.out;
}

INSTANTIATE_TEST_SUITE_P(
    Bugs, PlantedUserGlsl,
    ::testing::Values(Planted{"pow_zero_zero", "lighting.shininess.s0_backlit", "light0.specular", 1},
                      Planted{"spot_directional_ignored", "corpus.spot_directional", "light0.ambient", 1},
                      // Lit alpha needs no light at all: emission and scene ambient carry it.
                      Planted{"alpha_from_sum", "lighting.alpha.translucent", "sum", 0},
                      Planted{"rescale_as_normalize", "lighting.normals.mode.rescale", "light0.diffuse", 1},
                      Planted{"weak_light_dropped", "lighting.attenuation.weak", "light0.ambient", 1},
                      Planted{"ignore_w", "lighting.light.position.w2", "light0.diffuse", 1},
                      Planted{"spot_direction_unnormalized", "lighting.spot.direction.nonunit", "light0.ambient", 1},
                      Planted{"two_side_front_normal", "lighting.two_side.on", "light0.diffuse", 1}),
    [](const ::testing::TestParamInfo<Planted>& i) { return std::string(i.param.shader); });

// A highlight where the half vector vanishes while the light is behind the surface: f_i = 0
// decides the specular term (exactly 0), so the |h| = 0 rule must not hide the leak.
TEST_F(UserGlsl, AHighlightWhereTheHalfVectorVanishesBehindTheSurfaceIsCaught) {
  const CliRun bad = glparity("sweep --user-glsl '" + userGlsl("half_vector_zero_leak") +
                              "' --include 'corpus.half_vector_zero_behind' --reduce none --out '" + path("out") + "'");
  ASSERT_EQ(bad.code, 1) << bad.out;
  EXPECT_NE(bad.out.find("corpus.half_vector_zero_behind [user-glsl:half_vector_zero_leak] fail: light0.specular"),
            std::string::npos)
      << bad.out;
  const CliRun good = glparity("sweep --user-glsl '" + userGlsl("correct") +
                               "' --include 'corpus.half_vector_zero_behind' --reduce none --out '" + path("out2") + "'");
  EXPECT_EQ(good.code, 0) << good.out;
}

TEST_F(UserGlsl, TheCorrectShaderPassesEveryFamilyCase) {
  const CliRun r = glparity("sweep --user-glsl '" + userGlsl("correct") +
                            "' --include 'lighting.*,corpus.spot_directional,corpus.normals_*' --out '" + path("out") + "'");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("user-glsl:correct"), std::string::npos);
  EXPECT_EQ(r.out.find(" fail: "), std::string::npos) << r.out;
}

TEST_F(UserGlsl, AShaderThatDoesNotCompileIsBadInput) {
  {
    std::ofstream f(path("broken.vert"));
    f << "#version 120\nvoid main() { gl_Position = ftransform() }\n";
  }
  const CliRun r = glparity("sweep --user-glsl '" + path("broken.vert") + "' --include lighting.baseline --out '" +
                            path("out") + "'");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("broken.vert"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("does not compile"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(path("out"))) << "nothing written for bad input";
}

TEST_F(UserGlsl, AHangIsATimeoutAndTheSweepGoesOn) {
  // 6 s: long enough for the correct shader's first render (a new worker, its context and
  // the shader compile) on a loaded machine under the sanitizers, where 3 s was not.
  const CliRun r = glparity("sweep --user-glsl '" + userGlsl("hang") + "' --user-glsl '" + userGlsl("correct") +
                            "' --include 'lighting.baseline,lighting.emission.*' --timeout 6 --out '" + path("out") +
                            "' --csv '" + path("r.csv") + "'");
  EXPECT_EQ(r.code, 1) << r.out;
  const std::string csv = readText(path("r.csv"));
  EXPECT_NE(csv.find("lighting.baseline,lighting,user-glsl:hang,timeout"), std::string::npos) << csv;
  EXPECT_NE(csv.find("lighting.emission.nonzero,lighting.emission,user-glsl:hang,timeout"), std::string::npos) << csv;
  EXPECT_NE(csv.find("lighting.emission.nonzero,lighting.emission,user-glsl:correct,pass"), std::string::npos) << csv;
  EXPECT_NE(r.out.find("timeout after 6 s"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace glp::sweep_test
