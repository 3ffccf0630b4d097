// A GLES2-based emulator's GLSL ES 1.00 lighting shader under the contract of
// src/gl/user_gles2_contract.hpp (docs/user-gles2.md): the contract's names and the mapping
// file, the sources glparity compiles and the uniform values (no GL); then, on an OpenGL ES
// 2.0 context, the correct shaders of tests/user_gles2/ pass and each planted bug is caught
// on the case that exercises it, reduced, and replays.
#include <cmath>
#include <functional>

#include <glm/gtc/matrix_transform.hpp>

#include <nlohmann/json.hpp>

#include "core/errors.hpp"
#include "gl/backend_user_gles2.hpp"
#include "gl/gl_calls.hpp"
#include "gl_skip.hpp"
#include "test_sweep_util.hpp"

namespace glp::sweep_test {
namespace {

std::string gles2(const std::string& name) { return std::string(GLP_TEST_DIR) + "/user_gles2/" + name; }

std::string mappedArg() { return gles2("correct_mapped.vert") + ",map=" + gles2("correct_mapped.json"); }

// ---- the contract's names and the mapping file (no GL) --------------------------------

TEST(UserGles2Names, TheContractNamesMirrorTheBuiltInsAndExpandPerLight) {
  const UserGles2Names n;
  EXPECT_EQ(n.name("glp_Vertex"), "glp_Vertex");
  EXPECT_EQ(n.name("glp_LightSource[i].spotCosCutoff", 3), "glp_LightSource[3].spotCosCutoff");
  EXPECT_EQ(n.name("glp_light_enabled[i]", 7), "glp_light_enabled[7]");
  EXPECT_EQ(n.name("glp_BackMaterial.shininess"), "glp_BackMaterial.shininess");
  EXPECT_EQ(n.name("glp_FrontColor"), "glp_FrontColor");
  // Every per-light slot holds "[i]"; every GL light field of gl_LightSourceParameters is there.
  size_t light_fields = 0;
  for (const Gles2Slot& s : userGles2Slots()) {
    EXPECT_EQ(s.per_light, s.key.find("[i]") != std::string::npos) << s.key;
    light_fields += s.group == "glp_LightSource";
  }
  EXPECT_EQ(light_fields, 12u);
}

TEST(UserGles2Names, AGroupRenamesItsMembersAndASlotKeyWins) {
  const UserGles2Names n = UserGles2Names::fromMapping(
      R"({"description": "x", "glp_LightSource": "lights", "glp_LightSource[i].spotCosCutoff": "spot_cos[i]",
          "glp_FrontMaterial": "front", "glp_light_enabled": "on", "glp_Vertex": "pos"})",
      "m.json");
  EXPECT_EQ(n.name("glp_LightSource[i].ambient", 2), "lights[2].ambient");
  EXPECT_EQ(n.name("glp_LightSource[i].spotCosCutoff", 5), "spot_cos[5]");
  EXPECT_EQ(n.name("glp_FrontMaterial.shininess"), "front.shininess");
  EXPECT_EQ(n.name("glp_BackMaterial.shininess"), "glp_BackMaterial.shininess");
  EXPECT_EQ(n.name("glp_light_enabled[i]", 1), "on[1]");
  EXPECT_EQ(n.name("glp_Vertex"), "pos");
  EXPECT_EQ(n.given().size(), 5u) << "the description is no name";
}

/// The InputError fromMapping throws for `json`.
InputError mappingError(const std::string& json) {
  try {
    UserGles2Names::fromMapping(json, "m.json");
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted: " << json;
  return InputError("", "", "");
}

TEST(UserGles2Names, BadMappingsNameTheFileTheKeyAndTheReason) {
  InputError e = mappingError(R"({"glp_LightSource[i].spotCosCutof": "c[i]"})");
  EXPECT_EQ(e.file, "m.json");
  EXPECT_EQ(e.where, "glp_LightSource[i].spotCosCutof");
  EXPECT_NE(e.reason.find("did you mean 'glp_LightSource[i].spotCosCutoff'"), std::string::npos) << e.reason;
  e = mappingError(R"({"glp_FrontMaterial.ambient": "ka", "glp_BackMaterial.ambient": "ka"})");
  EXPECT_NE(e.reason.find("maps to \"ka\""), std::string::npos) << e.reason;
  EXPECT_TRUE(e.where == "glp_FrontMaterial.ambient" || e.where == "glp_BackMaterial.ambient") << e.where;
  // A mapped name may not take another slot's contract name either.
  e = mappingError(R"({"glp_Color": "glp_Vertex"})");
  EXPECT_EQ(e.where, "glp_Color");
  e = mappingError(R"({"glp_LightSource[i].ambient": "amb"})");
  EXPECT_NE(e.reason.find("\"[i]\""), std::string::npos) << e.reason;
  e = mappingError(R"({"glp_Vertex": "pos[i]"})");
  EXPECT_EQ(e.where, "glp_Vertex");
  e = mappingError(R"({"glp_Vertex": 3})");
  EXPECT_NE(e.reason.find("string"), std::string::npos) << e.reason;
  e = mappingError(R"({"glp_LightSource": "lights[i]"})");
  EXPECT_EQ(e.where, "glp_LightSource");
  e = mappingError(R"(["glp_Vertex"])");
  EXPECT_NE(e.reason.find("JSON object"), std::string::npos) << e.reason;
  e = mappingError(R"({"glp_Vertex": )");
  EXPECT_NE(e.reason.find("not a JSON"), std::string::npos) << e.reason;
}

// ---- the shader's text -------------------------------------------------------------------

/// The InputError checkUserGles2Source throws, or one with an empty reason.
InputError sourceError(const std::string& source, const UserGles2Names& names = {}) {
  try {
    checkUserGles2Source(source, "s.vert", names, "m.json");
  } catch (const InputError& e) {
    return e;
  }
  return InputError("", "", "");
}

TEST(UserGles2Source, TheTextIsCheckedAgainstTheContractAndTheMapping) {
  const std::string ok = "#version 100\nattribute vec4 a_position;\nvarying vec4 glp_FrontColor;\n"
                         "void main() { gl_Position = a_position; glp_FrontColor = vec4(1.0); }\n";
  EXPECT_EQ(sourceError(ok).reason, "");
  // A mapped name the shader does not declare (here only in a comment): the file, the key
  // and the nearest identifier it does declare.
  const UserGles2Names names = UserGles2Names::fromMapping(R"({"glp_Vertex": "a_positon"})", "m.json");
  InputError e = sourceError(ok + "// a_positon\n", names);
  EXPECT_EQ(e.file, "m.json");
  EXPECT_EQ(e.where, "glp_Vertex");
  EXPECT_NE(e.reason.find("'a_positon' is not declared in s.vert (did you mean 'a_position'?)"), std::string::npos)
      << e.reason;
  EXPECT_EQ(sourceError(ok, UserGles2Names::fromMapping(R"({"glp_Vertex": "a_position"})", "m.json")).reason, "");
  // Precision: highp only.
  e = sourceError("#version 100\nprecision mediump float;\n" + ok.substr(13));
  EXPECT_EQ(e.file, "s.vert");
  EXPECT_EQ(e.where, "line 2");
  EXPECT_NE(e.reason.find("highp"), std::string::npos) << e.reason;
  EXPECT_EQ(sourceError(ok + "/* lowp */\n").reason, "") << "comments do not count";
  // No front colour, no main, a reserved name.
  EXPECT_NE(sourceError("#version 100\nvoid main() {}\n").reason.find("glp_FrontColor"), std::string::npos);
  EXPECT_NE(sourceError("#version 100\nvarying vec4 glp_FrontColor;\n").reason.find("main()"), std::string::npos);
  EXPECT_NE(sourceError(ok + "attribute vec2 glp_SampleCorner;\n").reason.find("reserves"), std::string::npos);
}

TEST(UserGles2Source, TheVertexShaderKeepsItsLineNumbersAndMovesOnlyTheCorners) {
  LightingState s = defaultLightingState();
  s.lights[2].enabled = true;
  const std::string v = userGles2VertexSource("// c\n#version 100\nvoid main() {}\n", s);
  EXPECT_EQ(v.rfind("// c\n#version 100\n#define GLP_MAX_LIGHTS 8\n", 0), 0u) << v;
  for (const char* d : {"#define GLP_LIGHT2 1\n", "#define main glp_user_main\n#line 3\nvoid main() {}\n#undef main\n",
                        "attribute vec2 glp_SampleCorner;\n", "  glp_user_main();\n",
                        "  gl_Position.xy += glp_SampleCorner * gl_Position.w;\n"})
    EXPECT_NE(v.find(d), std::string::npos) << d << "\n" << v;
}

TEST(UserGles2Source, TheFragmentShaderPicksTheFaceAndAddsTheSecondaryColour) {
  LightingState s = defaultLightingState();
  const UserGles2Names names = UserGles2Names::fromMapping(R"({"glp_FrontColor": "front", "glp_BackColor": "back"})",
                                                           "m.json");
  const std::string vs = "varying vec4 front, back;\nvarying vec4 glp_FrontSecondaryColor;\n";
  std::string f = userGles2FragmentSource(vs, names, s);
  EXPECT_EQ(f.rfind("#version 100\nprecision highp float;\n", 0), 0u) << f;
  EXPECT_NE(f.find("varying vec4 front;"), std::string::npos) << f;
  EXPECT_EQ(f.find("gl_FrontFacing"), std::string::npos) << "one-sided: the front colour only\n" << f;
  EXPECT_NE(f.find("gl_FragColor = c;"), std::string::npos) << f;
  s.model.two_side = s.model.separate_specular = true;
  f = userGles2FragmentSource(vs, names, s);
  EXPECT_NE(f.find("if (!gl_FrontFacing)"), std::string::npos) << f;
  EXPECT_NE(f.find("c = back;"), std::string::npos) << f;
  EXPECT_NE(f.find("s = glp_FrontSecondaryColor;"), std::string::npos) << f;
  // The back secondary colour is not declared: it reads as 0, and is not declared here either.
  EXPECT_EQ(f.find("glp_BackSecondaryColor"), std::string::npos) << f;
  EXPECT_NE(f.find("    s = vec4(0.0);"), std::string::npos) << f;
  EXPECT_NE(f.find("gl_FragColor = vec4(c.rgb + s.rgb, c.a);"), std::string::npos) << f;
}

// ---- the uniforms' values ------------------------------------------------------------------

const Gles2UniformValue& valueOf(const std::vector<Gles2UniformValue>& v, const std::string& key, int light = -1) {
  for (const auto& u : v)
    if (u.slot->key == key && u.light == light) return u;
  throw std::runtime_error("no value for " + key);
}

TEST(UserGles2Uniforms, TheyHoldWhatGlHoldsInItsBuiltIns) {
  LightingState s = defaultLightingState();
  s.lights[1].enabled = true;
  s.lights[1].position = {1, 2, 3, 1};
  s.lights[1].spot_direction = {0, 0, -2};
  s.lights[1].spot_cutoff = 90;
  s.lights[1].quadratic_attenuation = 0.25;
  s.eyeFromLight = glm::translate(dmat4(1.0), glm::dvec3(0, 0, -5));
  s.color_material.enabled = true;
  s.color_material.face = Face::Back;
  s.color_material.mode = ColorMaterialMode::Specular;
  s.front.shininess = 23;
  const dmat4 eye = glm::scale(dmat4(1.0), glm::dvec3(2.0));
  const auto v = userGles2Uniforms(s, eye, dmat4(1.0));
  // The light position in eye space (times the light-time modelview); the spot direction
  // transformed by its upper 3x3 and left unnormalized; cos 90° exactly 0.
  EXPECT_EQ(valueOf(v, "glp_LightSource[i].position", 1).value, (std::vector<float>{1, 2, -2, 1}));
  EXPECT_EQ(valueOf(v, "glp_LightSource[i].spotDirection", 1).value, (std::vector<float>{0, 0, -2}));
  EXPECT_EQ(valueOf(v, "glp_LightSource[i].spotCosCutoff", 1).value, (std::vector<float>{0}));
  EXPECT_EQ(valueOf(v, "glp_LightSource[i].spotCosCutoff", 0).value, (std::vector<float>{-1})) << "180: no cone";
  EXPECT_EQ(valueOf(v, "glp_LightSource[i].quadraticAttenuation", 1).value, (std::vector<float>{0.25f}));
  EXPECT_EQ(valueOf(v, "glp_light_enabled[i]", 1).value, (std::vector<float>{1}));
  EXPECT_EQ(valueOf(v, "glp_light_enabled[i]", 2).value, (std::vector<float>{0}));
  // The directional light 0 at (0, 0, 1): its half vector with the viewer at infinity.
  EXPECT_EQ(valueOf(v, "glp_LightSource[i].halfVector", 0).value, (std::vector<float>{0, 0, 1, 1}));
  // A uniform scale 2: the normal matrix is 1/2 on the diagonal, GL_RESCALE_NORMAL's factor 2.
  const std::vector<float>& nm = valueOf(v, "glp_NormalMatrix").value;
  ASSERT_EQ(nm.size(), 9u);
  EXPECT_EQ(nm[0], 0.5f);
  EXPECT_EQ(nm[4], 0.5f);
  EXPECT_EQ(nm[8], 0.5f);
  EXPECT_EQ(nm[1], 0.0f);
  EXPECT_EQ(valueOf(v, "glp_NormalScale").value, (std::vector<float>{2}));
  EXPECT_EQ(valueOf(v, "glp_FrontMaterial.shininess").value, (std::vector<float>{23}));
  EXPECT_EQ(valueOf(v, "glp_color_material_face").value, (std::vector<float>{float(0x0405)}));  // GL_BACK
  EXPECT_EQ(valueOf(v, "glp_color_material_mode").value, (std::vector<float>{float(0x1202)}));  // GL_SPECULAR
  EXPECT_EQ(valueOf(v, "glp_ModelViewMatrix").value[0], 2.0f);
  EXPECT_EQ(valueOf(v, "glp_ModelViewMatrix").value[15], 1.0f);
}

// ---- bad input on the command line (before any context is made) ---------------------------

class UserGles2Cli : public TempDirTest {};

TEST_F(UserGles2Cli, ABadMappingFileIsBadInputNamingTheFileAndTheKey) {
  nlohmann::json m = nlohmann::json::parse(readText(gles2("correct_mapped.json")));
  struct Bad {
    const char* file;
    std::function<void(nlohmann::json&)> edit;
    const char* key;
    const char* says;
  };
  const Bad cases[] = {
      {"unknown.json",
       [](nlohmann::json& j) {
         j["glp_LightSource[i].spotCosCutof"] = j["glp_LightSource[i].spotCosCutoff"];
         j.erase("glp_LightSource[i].spotCosCutoff");
       },
       "glp_LightSource[i].spotCosCutof", "did you mean 'glp_LightSource[i].spotCosCutoff'?"},
      {"undeclared.json", [](nlohmann::json& j) { j["glp_Normal"] = "a_normals"; }, "glp_Normal",
       "'a_normals' is not declared in"},
      {"twice.json", [](nlohmann::json& j) { j["glp_BackMaterial.ambient"] = "u_material[0].ka"; },
       "glp_BackMaterial.ambient", "maps to \"u_material[0].ka\", which glp_FrontMaterial.ambient has too"},
  };
  for (const Bad& b : cases) {
    nlohmann::json j = m;
    b.edit(j);
    {
      std::ofstream f(path(b.file));
      f << j.dump(2);
    }
    const CliRun r = glparity("run --user-gles2 '" + gles2("correct_mapped.vert") + ",map=" + path(b.file) +
                              "' --out '" + path("out") + "'");
    EXPECT_EQ(r.code, 2) << b.file << "\n" << r.out;
    EXPECT_NE(r.out.find(path(b.file) + ": " + b.key + ": "), std::string::npos) << r.out;
    EXPECT_NE(r.out.find(b.says), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(path("out"))) << "nothing written for bad input";
  }
  const CliRun r = glparity("sweep --user-gles2 '" + gles2("correct.vert") + ",map=" + path("missing.json") +
                            "' --include lighting.baseline --out '" + path("out") + "'");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("missing.json: cannot read the mapping file"), std::string::npos) << r.out;
}

TEST_F(UserGles2Cli, AnUnknownUserGles2NameOrAMissingShaderIsBadInput) {
  CliRun r = glparity("sweep --include lighting.baseline --backends user-gles2:nobody --out '" + path("out") + "'");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--backends: user-gles2:nobody: no --user-gles2 file is named \"nobody\""), std::string::npos)
      << r.out;
  r = glparity("run --user-gles2 '" + path("nowhere.vert") + "'");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("nowhere.vert: cannot read the user GLSL ES shader"), std::string::npos) << r.out;
  r = glparity("run --user-gles2 '" + gles2("correct.vert") + ",map='");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("names no mapping file"), std::string::npos) << r.out;
}

// ---- on an OpenGL ES 2.0 context ------------------------------------------------------------

class UserGles2 : public TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    auto b = makeUserGles2Backend(gles2("correct.vert"));
    if (auto why = b->unavailableReason()) GLP_SKIP_WITHOUT_GL(*why);
  }
};

TEST_F(UserGles2, TheCorrectShadersPassEveryFamilyCaseAndTheDefaultScene) {
  for (const std::string& arg : {gles2("correct.vert"), mappedArg()}) {
    const std::string id = arg == mappedArg() ? "user-gles2:correct_mapped" : "user-gles2:correct";
    CliRun r = glparity("sweep --user-gles2 '" + arg +
                        "' --include 'lighting.*,corpus.spot_directional,corpus.normals_*,corpus.separate_specular,"
                        "corpus.local_viewer,corpus.two_side_*,corpus.color_material_*' --tolerance conform --out '" +
                        path("out") + "'");
    EXPECT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find(id), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find(" fail: "), std::string::npos) << r.out;
    r = glparity("run --user-gles2 '" + arg + "' --tolerance conform --json '" + path("run.json") + "'");
    EXPECT_EQ(r.code, 0) << r.out;
    const nlohmann::json j = nlohmann::json::parse(readText(path("run.json")));
    size_t passed = 0;
    for (const auto& b : j.at("backends")) {
      if (b.at("id") != id) continue;
      EXPECT_EQ(b.at("readback_bits"), 8) << "judged as an 8-bit read-back";
      passed += b.at("status") == "pass";
    }
    EXPECT_EQ(passed, 2u) << "blinn-6.94 and blinn-23 pass, phong-23 is n/a";
  }
}

struct Planted {
  const char* shader;  // tests/user_gles2/<shader>.vert
  const char* cases;   // the case that exercises it
  const char* term;    // the term it fails
};

class PlantedUserGles2 : public UserGles2, public ::testing::WithParamInterface<Planted> {};

TEST_P(PlantedUserGles2, IsCaughtReducedToTheFailingTermAndReplays) {
  const Planted& p = GetParam();
  const std::string id = std::string("user-gles2:") + p.shader;
  CliRun r = glparity("sweep --user-gles2 '" + gles2(std::string(p.shader) + ".vert") + "' --include '" + p.cases +
                      "' --tolerance conform --out '" + path("out") + "' --junit '" + path("j.xml") + "' --jobs 1");
  ASSERT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find(p.cases + std::string(" [") + id + "] fail: " + p.term), std::string::npos) << r.out;
  EXPECT_NE(readText(path("out/failures.txt")).find(p.cases + std::string("\t") + id + "\tfail\t" + p.term),
            std::string::npos);
  EXPECT_NE(readText(path("j.xml")).find("<failure type=\"fail\" message=\"" + std::string(p.term) + ":"),
            std::string::npos);
  // The reduced reproducer fails the same term and replays with the command it gives.
  const std::string reduced = path("out/repro/" + std::string(p.cases) + ".user-gles2_" + p.shader + ".min.json");
  ASSERT_TRUE(fs::exists(reduced)) << r.out;
  const std::string description = nlohmann::json::parse(readText(reduced)).at("description").get<std::string>();
  EXPECT_NE(description.find(std::string(" reduced for ") + id + ": " + p.term + ":"), std::string::npos)
      << description;
  const size_t q0 = description.find("`glparity "), q1 = description.find("` replays it");
  ASSERT_TRUE(q0 != std::string::npos && q1 != std::string::npos && q0 < q1) << description;
  const std::string replay = description.substr(q0 + 10, q1 - q0 - 10);
  EXPECT_NE(replay.find("--user-gles2 "), std::string::npos) << replay;
  r = glparity(replay + " --out '" + path("replay") + "'");
  EXPECT_EQ(r.code, 1) << replay << "\n" << r.out;
  EXPECT_NE(r.out.find(std::string(" [") + id + "] fail: " + p.term + ":"), std::string::npos) << r.out;
  // ... and the correct shader under the same name passes it.
  r = glparity("sweep --scene '" + reduced + "' --user-gles2 '" + std::string(p.shader) + "=" + gles2("correct.vert") +
               "' --tolerance conform --reduce none --out '" + path("fixed") + "'");
  EXPECT_EQ(r.code, 0) << r.out;
}

INSTANTIATE_TEST_SUITE_P(
    Bugs, PlantedUserGles2,
    ::testing::Values(Planted{"spot_directional_ignored", "corpus.spot_directional", "light0.diffuse"},
                      Planted{"rescale_as_normalize", "lighting.normals.mode.rescale", "light0.diffuse"},
                      // The back colour through gl_FrontFacing in glparity's fragment shader.
                      Planted{"two_side_front_normal", "lighting.two_side.on", "light0.diffuse"}),
    [](const ::testing::TestParamInfo<Planted>& i) { return std::string(i.param.shader); });

TEST_F(UserGles2, AShaderThatDoesNotCompileIsBadInput) {
  {
    std::ofstream f(path("broken.vert"));
    f << "#version 100\nvarying vec4 glp_FrontColor;\nvoid main() {\n  gl_Position = vec4(0.0)\n}\n";
  }
  const CliRun r = glparity("sweep --user-gles2 '" + path("broken.vert") + "' --include lighting.baseline --out '" +
                            path("out") + "'");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("broken.vert"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("does not compile"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("0:5("), std::string::npos) << "the compiler's log with the file's line numbers\n" << r.out;
  EXPECT_FALSE(fs::exists(path("out"))) << "nothing written for bad input";
}

TEST_F(UserGles2, AUniformOfAnotherTypeThanTheContractsIsBadInput) {
  std::string text = readText(gles2("correct.vert"));
  for (auto [from, to] : {std::pair<std::string, std::string>{"uniform mat3 glp_NormalMatrix;", "uniform mat4 glp_NormalMatrix;"},
                          {"vec3 n = glp_NormalMatrix * glp_Normal;", "vec3 n = mat3(glp_NormalMatrix) * glp_Normal;"}}) {
    const size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  }
  {
    std::ofstream f(path("mat4.vert"));
    f << text;
  }
  const CliRun r = glparity("run --user-gles2 '" + path("mat4.vert") + "'");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("uniform 'glp_NormalMatrix' is declared mat4; the contract has mat3"), std::string::npos)
      << r.out;
}

TEST_F(UserGles2, AnUnclampedSceneUnderSeparateSpecularIsNotApplicable) {
  nlohmann::json scene = nlohmann::json::parse(readText(std::string(GLP_TEST_DIR) + "/scenes/separate_specular.json"));
  scene["clamp_color"] = false;
  {
    std::ofstream f(path("unclamped.json"));
    f << scene.dump(2);
  }
  CliRun r = glparity("run '" + path("unclamped.json") + "' --user-gles2 '" + gles2("correct.vert") +
                      "' --tolerance conform --json '" + path("r.json") + "'");
  EXPECT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(readText(path("r.json")));
  ASSERT_EQ(j.at("backends").size(), 1u);
  EXPECT_EQ(j.at("backends")[0].at("status"), "n/a");
  EXPECT_NE(j.at("backends")[0].at("reason").get<std::string>().find("GLES 2.0 has no glClampColor"), std::string::npos)
      << j.at("backends")[0];
  // Clamped, the same scene runs and passes.
  r = glparity("run '" + std::string(GLP_TEST_DIR) + "/scenes/separate_specular.json' --user-gles2 '" +
               gles2("correct.vert") + "' --tolerance conform");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("1 pass"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace glp::sweep_test
