// fit-blinn: least squares recovers a known exponent from a synthetic Blinn
// highlight, and on the article's scene Blinn needs a higher exponent than Phong.
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "cli_run.hpp"

#include "core/errors.hpp"
#include "tools/teach/teach_fit.hpp"

namespace glp::teach {
namespace {

std::string testScene(const std::string& name) { return std::string(GLP_TEST_DIR) + "/scenes/" + name; }
std::string defaultScene() { return std::string(GLP_SOURCE_DIR) + "/scenes/default.json"; }

struct Loaded {
  Scene scene;
  SampleSet samples;
};
Loaded load(const std::string& path, size_t variant = 0) {
  Loaded l{loadSceneFile(path).at(variant), {}};
  l.samples = rasterizeSamples(l.scene.mesh, l.scene.eyeFromObject, l.scene.clipFromEye, l.scene.width, l.scene.height);
  return l;
}

TEST(FitBlinn, RecoversAnExponentFromAnAnalyticHighlight) {
  // Cosines spread over (0,1) with unit coefficients; the target is exactly x^37.
  std::mt19937 rng(20240611);  // fixed seed: reproducible
  std::uniform_real_distribution<double> u(0.5, 1.0);
  HighlightBasis b;
  b.sample_count = 500;
  std::vector<double> target(3 * b.sample_count);
  for (size_t i = 0; i < b.sample_count; ++i) {
    const double x = u(rng);
    b.sample.push_back(i);
    b.x.push_back(x);
    b.coef.push_back({1, 0.5, 0.25});
    for (int c = 0; c < 3; ++c) target[3 * i + size_t(c)] = b.coef.back()[size_t(c)] * std::pow(x, 37.0);
  }
  const BlinnFit f = fitBlinnExponent(b, target);
  EXPECT_NEAR(f.exponent, 37.0, 1e-6);
  EXPECT_LT(f.rms, 1e-9);
  EXPECT_FALSE(f.at_bound);
  EXPECT_EQ(f.counted, b.sample_count);
}

class FitScene : public testing::TestWithParam<std::pair<const char*, double>> {};

TEST_P(FitScene, RecoversTheExponentOfASyntheticBlinnHighlight) {
  const auto [name, exponent] = GetParam();
  const Loaded l = load(std::string(name) == "default" ? defaultScene() : testScene(name));
  // The target: the reference's own Blinn highlight with a known exponent.
  const std::vector<double> target = specularHighlight(l.scene, l.samples, SpecularModel::Blinn, exponent);
  const HighlightBasis basis = blinnHighlightBasis(l.scene, l.samples);
  ASSERT_FALSE(basis.x.empty());
  const BlinnFit f = fitBlinnExponent(basis, target);
  EXPECT_NEAR(f.exponent, exponent, 1e-6 * exponent) << name;
  EXPECT_LT(f.rms, 1e-9);
  // Any other exponent fits worse.
  EXPECT_GT(blinnResidual(basis, target, exponent * 1.01).rms, f.rms);
  EXPECT_GT(blinnResidual(basis, target, exponent * 0.99).rms, f.rms);
}

INSTANTIATE_TEST_SUITE_P(Scenes, FitScene,
                         testing::Values(std::pair{"default", 37.0}, std::pair{"default", 6.94},
                                         std::pair{"positional.json", 12.5}, std::pair{"local_viewer.json", 90.0},
                                         std::pair{"spot_cutoff_15.json", 3.0}),
                         [](const auto& info) {
                           std::string n = std::string(info.param.first) + "_" + std::to_string(int(info.param.second));
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

TEST(FitBlinn, ArticleSceneNeedsAHigherBlinnExponent) {
  // The article pairs Phong 23 with Blinn 6.94 (its claim: n·ĥ < R·V). Measured on its
  // own scene, Blinn needs a HIGHER exponent (n·ĥ = cos(α/2) ≥ cos α in the plane of
  // incidence: about 4× for small angles), and 6.94 fits far worse than the fit.
  const Loaded l = load(defaultScene());
  const PhongFitReport r = fitBlinnToPhong(l.scene, l.samples, 23);
  EXPECT_GT(r.fit.exponent, 2 * 23.0);
  EXPECT_LT(r.fit.exponent, 5 * 23.0);
  EXPECT_LT(r.fit.rms, r.article.rms / 10);
  EXPECT_LT(r.fit.rms, r.same_exponent.rms / 5);
  EXPECT_GT(r.fit.counted, 1000u);
  const std::string text = formatFitReport(r, l.samples);
  EXPECT_NE(text.find("HIGHER"), std::string::npos) << text;
  EXPECT_NE(text.find("6.94"), std::string::npos) << text;
}

TEST(FitBlinn, RefusesWhatCannotBeFitted) {
  const Loaded l = load(defaultScene());
  EXPECT_THROW(fitBlinnToPhong(l.scene, l.samples, 200), InputError);
  EXPECT_THROW(fitBlinnToPhong(l.scene, l.samples, -1), InputError);
  Scene dark = l.scene;
  for (Light& L : dark.state.lights) L.specular = {0, 0, 0, 1};
  EXPECT_THROW(fitBlinnToPhong(dark, l.samples, 23), InputError);
  HighlightBasis b;
  b.sample_count = 2;
  EXPECT_THROW(fitBlinnExponent(b, std::vector<double>(3)), std::invalid_argument);
}

TEST(FitBlinnCli, PrintsTheFittedExponent) {
  const test::CliRun r = test::glparity("fit-blinn --phong 23");
  const std::string& out = r.out;
  ASSERT_EQ(r.code, 0) << out;
  const size_t at = out.find("best Blinn exponent: s = ");
  ASSERT_NE(at, std::string::npos) << out;
  const double s = std::stod(out.substr(at + 25));
  const Loaded l = load(defaultScene());
  EXPECT_NEAR(s, fitBlinnToPhong(l.scene, l.samples, 23).fit.exponent, 1e-3);
  const std::string bad = "'" + std::string(GLP_CLI_PATH) + "' fit-blinn --phong 500 >/dev/null 2>&1";
  const int st2 = std::system(bad.c_str());
  EXPECT_TRUE(WIFEXITED(st2) && WEXITSTATUS(st2) == 2);
}

}  // namespace
}  // namespace glp::teach
