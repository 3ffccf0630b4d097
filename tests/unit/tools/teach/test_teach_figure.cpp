// `glparity figure`: the contact sheet is written, holds the fitted Blinn panel beside
// the article's, and draws a row per GL evaluator.
#include <sys/wait.h>
#include <unistd.h>


#include <array>
#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>

#include "cli_run.hpp"

#include "core/errors.hpp"
#include "core/scene.hpp"
#include "gl_skip.hpp"
#include "gl/selection.hpp"
#include "tools/teach/teach_canvas.hpp"
#include "tools/teach/teach_figure.hpp"

namespace glp::teach {
namespace {

namespace fs = std::filesystem;

std::string defaultScene() { return std::string(GLP_SOURCE_DIR) + "/scenes/default.json"; }

class TeachFiles : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("glparity-teach-" + std::to_string(::getpid()) + "-" +
                                        testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

int run(const std::string& args, std::string* out = nullptr) {
  const test::CliRun r = test::glparity(args);
  if (out) *out = r.out;
  return r.code;
}

// The figure is titled from its scene and shows the file's name, never its folder, and
// where each light is.
TEST(FigureText, TitledFromTheSceneWithTheFileNameAndTheLightPosition) {
  const std::vector<Scene> def = loadSceneFile(defaultScene());
  EXPECT_NE(figureTitle(def.front()).find("Figure 2"), std::string::npos) << figureTitle(def.front());
  const std::string spot_path = std::string(GLP_SOURCE_DIR) + "/tests/scenes/spot_cutoff_15.json";
  const std::vector<Scene> spot = loadSceneFile(spot_path);
  const std::string title = figureTitle(spot.front());
  EXPECT_NE(title.find("spot_cutoff_15"), std::string::npos) << title;
  EXPECT_EQ(title.find("Figure 2"), std::string::npos) << "any other scene is only itself: " << title;
  for (const Scene& s : {def.front(), spot.front()}) {
    const std::string sub = figureSubtitle(s, 100);
    EXPECT_EQ(sub.find(GLP_SOURCE_DIR), std::string::npos) << "no folder of this machine: " << sub;
    EXPECT_NE(sub.find("scene " + fs::path(s.source_path).filename().string()), std::string::npos) << sub;
  }
  EXPECT_NE(figureSubtitle(def.front(), 100).find("Light 0: directional from (-1, 1, 1)"), std::string::npos)
      << figureSubtitle(def.front(), 100);
  EXPECT_NE(figureSubtitle(spot.front(), 100).find("Light 0: positional at ("), std::string::npos)
      << figureSubtitle(spot.front(), 100);
}

TEST(Canvas, LabelsAreSpelledInAscii) {
  EXPECT_EQ(asciiLabel("GL 2.1 §2.14.1: 3 × 4 ≈ 12, a − b ≥ 0"), "GL 2.1 sec. 2.14.1: 3 x 4 ~ 12, a - b >= 0");
  EXPECT_EQ(asciiLabel("n·ĥ"), "n.h");
}

TEST_F(TeachFiles, FigureReferenceRowsAndTheFittedPanel) {
  const std::vector<Scene> scenes = loadSceneFile(defaultScene());
  const FigureResult r = writeFigure(scenes, {}, dir_.string());
  ASSERT_TRUE(fs::is_regular_file(r.png_path));
  ASSERT_TRUE(r.fit.has_value());
  ASSERT_EQ(r.columns.size(), 4u);
  EXPECT_EQ(r.columns[0], "Phong 23");
  EXPECT_EQ(r.columns[1], "Blinn 6.94");
  EXPECT_NE(r.columns[2].find("fitted"), std::string::npos) << "the fitted panel sits beside the article's";
  EXPECT_EQ(r.columns[3], "Blinn 23");
  const imageio::ImageData img = imageio::readImage(r.png_path);
  ASSERT_EQ(img.channels, 3);
  EXPECT_GE(img.width, 6 * 256);
  EXPECT_GE(img.height, 2 * 256);
  // Not blank: somewhere the bunny's diffuse blue shows.
  bool blue = false;
  for (int y = 0; y < img.height && !blue; y += 4)
    for (int x = 0; x < img.width && !blue; x += 4) {
      const float* px = &img.pixels[3 * (size_t(y) * size_t(img.width) + size_t(x))];
      blue = px[2] > 0.5f && px[0] < 0.3f;
    }
  EXPECT_TRUE(blue);
}

TEST_F(TeachFiles, FigureHasARowPerGlEvaluator) {
  auto sel = selectBackends("ff-osmesa-llvmpipe,glsl-vertex-llvmpipe");
  for (auto& b : sel.backends)
    if (auto why = b->unavailableReason()) GLP_SKIP_WITHOUT_GL(b->id() << ": " << *why);
  std::vector<Backend*> bs;
  for (auto& b : sel.backends) bs.push_back(b.get());
  auto ref = selectBackends("reference-float");
  bs.push_back(ref.backends[0].get());  // not a GL evaluator: no row
  const FigureResult with = writeFigure(loadSceneFile(defaultScene()), bs, (dir_ / "a").string());
  ASSERT_EQ(with.evaluators.size(), 2u);
  EXPECT_EQ(with.evaluators[0], "ff-osmesa-llvmpipe");
  const FigureResult without = writeFigure(loadSceneFile(defaultScene()), {}, (dir_ / "b").string());
  const imageio::ImageData a = imageio::readImage(with.png_path), b = imageio::readImage(without.png_path);
  EXPECT_GT(a.height, b.height + 2 * 256);
}

TEST_F(TeachFiles, FigureCliAndMissingFont) {
  std::string out;
  ASSERT_EQ(run("figure --no-evaluators --out '" + dir_.string() + "'", &out), 0) << out;
  EXPECT_TRUE(fs::is_regular_file(dir_ / "figure2.png"));
  EXPECT_NE(out.find("fit-blinn: Phong 23"), std::string::npos) << out;
  EXPECT_EQ(run("figure --no-evaluators --out '" + (dir_ / "x").string() + "'", &out), 0);
  const std::string cmd = "GLP_FONT=/nonexistent/font.ttf '" + std::string(GLP_CLI_PATH) + "' figure --no-evaluators --out '" +
                          (dir_ / "y").string() + "' >/dev/null 2>&1";
  const int st = std::system(cmd.c_str());
  EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 2);
}

}  // namespace
}  // namespace glp::teach
