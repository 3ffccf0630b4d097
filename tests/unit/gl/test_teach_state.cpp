// `glparity state`: the generated C calls name the scene's values and GL's defaults,
// compile with the system C compiler, and, run under OSMesa with a small harness that
// draws the per-sample triangles, reproduce the fixed-function evaluator's image.
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "cli_run.hpp"

#include "gl/common_draw.hpp"
#include "reference/evaluate_samples.hpp"
#include "gl_skip.hpp"
#include "gl/selection.hpp"
#include "gl/gl_calls.hpp"
#include "judge/tolerance.hpp"

namespace glp::teach {
namespace {

namespace fs = std::filesystem;
using namespace glp::gl;  // the GL call list (gl/gl_calls.hpp)

std::string testScene(const std::string& name) { return std::string(GLP_TEST_DIR) + "/scenes/" + name; }
std::string defaultScene() { return std::string(GLP_SOURCE_DIR) + "/scenes/default.json"; }

int sh(const std::string& cmd, std::string* out = nullptr) {
  const test::CliRun r = test::runShell(cmd + " 2>&1");
  if (out) *out = r.out;
  return r.code;
}

bool haveCompiler() { return sh("command -v cc >/dev/null") == 0; }

class TempDir {
 public:
  TempDir() {
    path_ = fs::temp_directory_path() /
            ("glparity-state-" + std::to_string(::getpid()) + "-" +
             testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

TEST(StateCode, DefaultSceneSetsItsValuesAndNamesTheDefaults) {
  const std::vector<Scene> scenes = loadSceneFile(defaultScene());
  const Scene& s = scenes.at(2);  // blinn-23
  const StateCode c = stateCode(s);
  // The article's light ambient (31/255) and material diffuse (20,101,171)/255, as exact floats.
  EXPECT_NE(c.body.find("0.12156863f"), std::string::npos) << c.body;
  EXPECT_NE(c.body.find("glLightfv(GL_LIGHT0, GL_AMBIENT, light0_ambient)"), std::string::npos) << c.body;
  EXPECT_NE(c.body.find("glLightfv(GL_LIGHT0, GL_POSITION, light0_position)"), std::string::npos);
  EXPECT_NE(c.body.find("glMaterialfv(GL_FRONT_AND_BACK, GL_DIFFUSE, material_diffuse)"), std::string::npos);
  EXPECT_NE(c.body.find("glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, 23.0f)"), std::string::npos);
  EXPECT_NE(c.body.find("glLightModelfv(GL_LIGHT_MODEL_AMBIENT, scene_ambient)"), std::string::npos);
  EXPECT_NE(c.body.find("glEnable(GL_LIGHTING)"), std::string::npos);
  EXPECT_NE(c.body.find("glEnable(GL_LIGHT0)"), std::string::npos);
  // White diffuse and specular are GL_LIGHT0's defaults: relied on, not set.
  EXPECT_EQ(c.body.find("GL_LIGHT0, GL_DIFFUSE"), std::string::npos);
  EXPECT_EQ(c.body.find("GL_LIGHT0, GL_SPECULAR"), std::string::npos);
  auto relied = [&](const std::string& what) {
    for (const ReliedDefault& d : c.defaults)
      if (d.what == what) return d.value;
    return std::string("(not relied on)");
  };
  EXPECT_EQ(relied("GL_LIGHT0 GL_DIFFUSE"), "(1, 1, 1, 1)");
  EXPECT_EQ(relied("GL_LIGHT0 GL_SPECULAR"), "(1, 1, 1, 1)");
  EXPECT_EQ(relied("GL_LIGHT1, GL_LIGHT2, GL_LIGHT3, GL_LIGHT4, GL_LIGHT5, GL_LIGHT6, GL_LIGHT7"), "disabled");
  EXPECT_EQ(relied("GL_LIGHT0 GL_SPOT_CUTOFF"), "180");
  EXPECT_EQ(relied("GL_LIGHT_MODEL_LOCAL_VIEWER"), "GL_FALSE");
  EXPECT_EQ(relied("GL_LIGHT_MODEL_COLOR_CONTROL"), "GL_SINGLE_COLOR");
  EXPECT_EQ(relied("material GL_EMISSION"), "(0, 0, 0, 1)");
  EXPECT_EQ(relied("GL_CLAMP_VERTEX_COLOR"), "GL_TRUE");
  EXPECT_TRUE(c.warnings.empty());
  // The Phong variant warns that GL cannot compute it.
  EXPECT_FALSE(stateCode(scenes.at(0)).warnings.empty());
  const std::string all = stateProgramText(scenes);
  EXPECT_NE(all.find("void glparity_set_state_phong_23(void)"), std::string::npos);
  EXPECT_NE(all.find("void glparity_set_state_blinn_6_94(void)"), std::string::npos);
  EXPECT_NE(all.find("GL defaults"), std::string::npos);
}

TEST(StateCode, NonDefaultStateIsSet) {
  const StateCode spot = stateCode(loadSceneFile(testScene("spot_cutoff_15.json")).at(0));
  EXPECT_NE(spot.body.find("glLightf(GL_LIGHT0, GL_SPOT_CUTOFF, 15.0f)"), std::string::npos) << spot.body;
  EXPECT_NE(spot.body.find("GL_SPOT_DIRECTION"), std::string::npos);
  const StateCode two = stateCode(loadSceneFile(testScene("two_side_hemisphere.json")).at(0));
  EXPECT_NE(two.body.find("glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE)"), std::string::npos);
  EXPECT_NE(two.body.find("glMaterialfv(GL_BACK, GL_DIFFUSE, back_diffuse)"), std::string::npos) << two.body;
  const StateCode cm = stateCode(loadSceneFile(testScene("color_material_diffuse.json")).at(0));
  EXPECT_NE(cm.body.find("glColorMaterial(GL_FRONT_AND_BACK, GL_DIFFUSE)"), std::string::npos) << cm.body;
  EXPECT_LT(cm.body.find("glMaterialfv"), cm.body.find("glEnable(GL_COLOR_MATERIAL)"));
  const StateCode sep = stateCode(loadSceneFile(testScene("separate_specular.json")).at(0));
  EXPECT_NE(sep.body.find("GL_SEPARATE_SPECULAR_COLOR"), std::string::npos);
  const StateCode un = stateCode(loadSceneFile(testScene("colors_unclamped.json")).at(0));
  EXPECT_TRUE(un.needs_gl3);
  EXPECT_NE(un.body.find("glClampColor(GL_CLAMP_VERTEX_COLOR, GL_FALSE)"), std::string::npos);
}

TEST(StateCode, EveryTestSceneCompiles) {
  if (!haveCompiler()) GTEST_SKIP() << "no C compiler (cc) on PATH";
  TempDir dir;
  size_t n = 0;
  for (const auto& entry : fs::directory_iterator(std::string(GLP_TEST_DIR) + "/scenes")) {
    if (entry.path().extension() != ".json") continue;
    std::vector<Scene> scenes;
    try {
      scenes = loadSceneFile(entry.path().string());
    } catch (const std::exception&) {
      continue;  // scenes made to be refused are not this test's business
    }
    const fs::path c = dir.path() / (entry.path().stem().string() + ".c");
    std::ofstream(c) << stateProgramText(scenes);
    std::string log;
    EXPECT_EQ(sh("cc -std=c99 -Wall -Wextra -Werror -pedantic -fsyntax-only '" + c.string() + "'", &log), 0)
        << entry.path() << "\n" << log;
    ++n;
  }
  EXPECT_GT(n, 20u);
}

/// Compiles `glparity state` (the executable's own output) with the OSMesa harness,
/// runs it, and compares its image with the ff-osmesa-llvmpipe evaluator's Sum pass and
/// with the double reference.
class StateUnderOsmesa : public testing::TestWithParam<std::pair<const char*, const char*>> {};

TEST_P(StateUnderOsmesa, ReproducesTheFixedFunctionImage) {
  auto sel = selectBackends("ff-osmesa-llvmpipe");
  Backend* ff = sel.backends.at(0).get();
  if (auto why = ff->unavailableReason()) GLP_SKIP_WITHOUT_GL("ff-osmesa-llvmpipe: " << *why);
  if (!haveCompiler()) GTEST_SKIP() << "no C compiler (cc) on PATH";
  const auto [file, variant] = GetParam();
  const std::string path = std::string(file) == "default" ? defaultScene() : testScene(file);
  std::vector<Scene> scenes = loadSceneFile(path);
  size_t k = 0;
  if (*variant)
    while (k < scenes.size() && scenes[k].name.find(std::string("/") + variant) == std::string::npos) ++k;
  ASSERT_LT(k, scenes.size());
  const Scene& scene = scenes[k];
  TempDir dir;
  const fs::path c = dir.path() / "state.c", h = dir.path() / "harness.c", prog = dir.path() / "prog",
                 tri = dir.path() / "tri.bin", out = dir.path() / "out.bin";
  std::string log;
  ASSERT_EQ(sh("'" + std::string(GLP_CLI_PATH) + "' state '" + path + "'" + (*variant ? std::string(" --variant ") + variant : "") +
                   " -o '" + c.string() + "'",
               &log),
            0)
      << log;
  std::ofstream(h) << osmesaHarnessText("glparity_set_state");
  ASSERT_EQ(sh("cc -std=c99 -Wall -Wextra -Werror -O1 -o '" + prog.string() + "' '" + c.string() + "' '" + h.string() +
                   "' -lOSMesa",
               &log),
            0)
      << log;
  const SampleSet samples = rasterizeSamples(scene.mesh, scene.eyeFromObject, scene.clipFromEye, scene.width, scene.height);
  writeHarnessTriangles(tri.string(), samples);
  ASSERT_EQ(sh("GALLIUM_DRIVER=llvmpipe LIBGL_ALWAYS_SOFTWARE=1 '" + prog.string() + "' '" + tri.string() + "' '" +
                   out.string() + "'",
               &log),
            0)
      << log;
  std::vector<float> rgba(size_t(scene.width) * size_t(scene.height) * 4);
  {
    std::ifstream f(out, std::ios::binary);
    f.read(reinterpret_cast<char*>(rgba.data()), std::streamsize(rgba.size() * sizeof(float)));
    ASSERT_TRUE(f) << "short output";
  }
  const std::vector<float> got = gl::extractSamples(rgba, scene.width, scene.height, samples);

  // The evaluator's Sum pass and the reference, on the same samples.
  const std::vector<Pass> passes = makePasses(scene.state);
  const RenderOutput ref_out = ff->render(scene, samples, passes);
  const std::vector<float>& want = ref_out.passes.back();
  const auto ev = ref::evaluateSamples<double>(scene.state, scene.eyeFromObject, samples);
  const CaseTolerance tol = deriveTolerances(scene, samples, ev);
  const ToleranceInfo& st = tol.terms.back();
  double max_vs_ff = 0, max_vs_ref = 0, ff_vs_ref = 0;
  size_t over = 0;
  for (size_t i = 0; i < samples.size(); ++i)
    for (int ch = 0; ch < 4; ++ch) {
      const double g = got[4 * i + size_t(ch)], w = want[4 * i + size_t(ch)];
      const double d_ff = std::abs(g - w);
      max_vs_ff = std::max(max_vs_ff, d_ff);
      if (d_ff > st.abs[size_t(ch)]) ++over;
      if (!tol.ambiguous.back()[i]) {
        const double r = ev.values.back()[4 * i + size_t(ch)];
        max_vs_ref = std::max(max_vs_ref, std::abs(g - r) / st.abs[size_t(ch)]);
        ff_vs_ref = std::max(ff_vs_ref, std::abs(w - r) / st.abs[size_t(ch)]);
      }
    }
  EXPECT_EQ(over, 0u) << "max |state program - ff-osmesa-llvmpipe| = " << max_vs_ff;
  // Against the reference too, unless the evaluator itself departs from it (a known Mesa
  // deviation such as colour material on GL_BACK alone): then the program must share it.
  if (ff_vs_ref <= 1.0) {
    EXPECT_LE(max_vs_ref, 1.0) << "state program against the reference, in tolerances";
  } else {
    EXPECT_GT(max_vs_ref, 1.0) << "the evaluator departs from the reference but the state program does not";
  }
  RecordProperty("max_abs_vs_ff", std::to_string(max_vs_ff));
}

INSTANTIATE_TEST_SUITE_P(
    Scenes, StateUnderOsmesa,
    testing::Values(std::pair{"default", "blinn-23"}, std::pair{"default", "blinn-6.94"},
                    std::pair{"spot_cutoff_15.json", ""}, std::pair{"attenuation_quadratic.json", ""},
                    std::pair{"two_side_hemisphere.json", ""}, std::pair{"color_material_diffuse.json", ""},
                    std::pair{"color_material_back_only.json", ""}, std::pair{"separate_specular.json", ""},
                    std::pair{"local_viewer.json", ""}, std::pair{"light_modelview.json", ""},
                    std::pair{"normals_rescale_uniform_long.json", ""}, std::pair{"colors_unclamped.json", ""},
                    std::pair{"eight_lights.json", ""}, std::pair{"emission.json", ""}),
    [](const auto& info) {
      std::string n = std::string(info.param.first) + "_" + info.param.second;
      for (char& ch : n)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      return n;
    });

}  // namespace
}  // namespace glp::teach
