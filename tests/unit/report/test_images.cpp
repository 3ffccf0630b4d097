// The images of a case: written where images.hpp says, upright, exact in the EXR,
// masked, heat-coloured on the tolerance scale, and atomically (no temp files left).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <unistd.h>

#include "report/heat_map.hpp"
#include "report/image_module.hpp"
#include "report/images.hpp"
#include "report/report.hpp"

namespace glp {
namespace {

namespace fs = std::filesystem;

struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() /
           ("glparity_images_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

struct Image {
  int width = 0, height = 0, channels = 0;
  std::vector<std::string> names;
  std::vector<float> pixels;  // float, channel-interleaved, top row first
  std::string description;
  float at(int x, int row, int c) const {
    return pixels[(static_cast<size_t>(row) * width + x) * channels + c];
  }
  int channel(const std::string& n) const {
    auto it = std::find(names.begin(), names.end(), n);
    return it == names.end() ? -1 : static_cast<int>(it - names.begin());
  }
};

/// Reads an image as float (8-bit values come back as v/255), alpha as stored, through
/// the image module the writer uses.
Image readImage(const std::string& path) {
  Image im;
  imageio::ImageData d;
  const std::string err = imageio::imageModule().read(path, d);
  EXPECT_EQ(err, "") << path;
  if (!err.empty()) return im;
  im.width = d.width;
  im.height = d.height;
  im.channels = d.channels;
  im.names = d.names;
  im.description = d.description;
  im.pixels = std::move(d.pixels);
  return im;
}

/// The 8-bit code of a value read back from a PNG.
int code8(float v) { return static_cast<int>(std::lround(v * 255)); }

/// A 4×3 image with three samples; terms: emission and the Sum.
struct Case {
  Scene scene;
  SampleSet samples;
  ref::SampleEvaluation<double> ev;
  CaseTolerance tol;
  Case() {
    scene.name = "synthetic/variant a";
    scene.width = 4;
    scene.height = 3;
    samples.width = 4;
    samples.height = 3;
    samples.px = {0, 3, 1};
    samples.py = {0, 2, 1};  // sample 0 at the bottom-left, sample 1 at the top-right
    ev.terms = {TermId{TermKind::Emission, -1}, TermId{TermKind::Sum, -1}};
    // Values that are not exact in float (0.1) and out of [0,1] (1.5, -0.25).
    ev.values = {
        {0.1, 0.5, 1.5, 1.0, /**/ 0.25, -0.25, 0.75, 0.5, /**/ 1.0 / 3, 0.0, 2.0, 0.125},
        {0.2, 0.6, 1.0, 1.0, /**/ 0.5, 0.0, 0.875, 0.5, /**/ 0.75, 0.25, 1.0, 0.125},
    };
    tol.terms.resize(2);
    for (auto& t : tol.terms) t.abs = {0.01, 0.01, 0.01, 0.01};
    tol.terms[1].channel_count = 4;
    tol.ambiguous.assign(2, std::vector<uint8_t>(3, 0));
  }
};

std::set<std::string> allFiles(const fs::path& dir) {
  std::set<std::string> r;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) r.insert(e.path().string());
  return r;
}

TEST(Images, SanitizeAndCaseDir) {
  EXPECT_EQ(sanitizeName("a/b c:d.e-f_9"), "a_b_c_d.e-f_9");
  EXPECT_EQ(sanitizeName(".."), "__");
  EXPECT_EQ(sanitizeName(""), "_");
  Scene s;
  s.name = "spot/variant 1";
  EXPECT_EQ(caseImageDir("/tmp/out", s), "/tmp/out/spot_variant_1");
}

/// Rec. 709 luminance.
float luminance(std::array<float, 3> c) { return 0.2126f * c[0] + 0.7152f * c[1] + 0.0722f * c[2]; }

TEST(Images, HeatColourScaleIsLogarithmicAndPerceptual) {
  // The axis: log10 from 0.001 to 100, the tolerance at 3/5.
  EXPECT_EQ(heatScalePosition(0), 0);
  EXPECT_EQ(heatScalePosition(-1), 0);
  EXPECT_EQ(heatScalePosition(1e-3), 0);
  EXPECT_NEAR(heatScalePosition(1e-2), 0.2, 1e-12);
  EXPECT_NEAR(heatScalePosition(1), 0.6, 1e-12);
  EXPECT_NEAR(heatScalePosition(10), 0.8, 1e-12);
  EXPECT_EQ(heatScalePosition(100), 1);
  EXPECT_EQ(heatScalePosition(std::numeric_limits<double>::infinity()), 1);
  EXPECT_TRUE(std::isnan(heatScalePosition(std::nan(""))));
  // magma: near black at the bottom, brighter with every step up, pale at the top.
  const std::vector<double> steps = {0, 1e-3, 1e-2, 0.1, 1, 10, 100, 1e6};
  const std::vector<std::array<float, 3>> c = heatColors(steps);
  ASSERT_EQ(c.size(), steps.size());
  EXPECT_LT(luminance(c[0]), 0.02f);
  EXPECT_EQ(c[0], c[1]);
  for (size_t i = 2; i + 1 < steps.size(); ++i) EXPECT_GT(luminance(c[i]), luminance(c[i - 1])) << steps[i];
  EXPECT_EQ(c[6], c[7]);
  EXPECT_GT(luminance(c[6]), 0.8f);
  EXPECT_EQ(heatColor(1), c[4]);
  // The colours outside the scale are not on it.
  EXPECT_EQ(heatColor(std::nan("")), kHeatNonFinite);
  for (const auto& v : heatColors(std::vector<double>(64, 0.0)))
    EXPECT_EQ(v, c[0]);
  for (double e = 1e-3; e <= 100; e *= 1.2) {
    const auto v = heatColor(e);
    for (const auto& special : {kHeatNonFinite, kHeatExcluded, kHeatNoSample}) {
      float d = 0;
      for (int k = 0; k < 3; ++k) d += std::abs(v[size_t(k)] - special[size_t(k)]);
      EXPECT_GT(d, 0.3f) << e;
    }
  }
}

TEST(Images, HeatMapLayoutEnlargesSmallMapsByAnIntegerFactor) {
  const HeatMapLayout small = heatMapLayout(64, 64);
  EXPECT_EQ(small.scale, 4);
  EXPECT_GE(small.width, 256);
  EXPECT_GE(small.bar_y, small.image_y + 256);
  EXPECT_GT(small.height, small.bar_y);
  EXPECT_EQ(heatMapLayout(4, 3).scale, 64);
  EXPECT_EQ(heatMapLayout(512, 384).scale, 1);
  EXPECT_EQ(heatMapLayout(200, 100).scale, 2);
}

TEST(Images, ReferenceImagesAreUprightMaskedAndExact) {
  TempDir tmp;
  Case k;
  const auto written = writeReferenceImages(tmp.path.string(), k.scene, k.samples, k.ev);
  const fs::path base = tmp.path / "synthetic_variant_a" / "reference";
  const std::set<std::string> expect = {(base / "emission.png").string(), (base / "emission.exr").string(),
                                        (base / "sum.png").string(), (base / "sum.exr").string()};
  EXPECT_EQ(std::set<std::string>(written.begin(), written.end()), expect);
  EXPECT_EQ(allFiles(tmp.path), expect);  // no temporary files left

  // PNG: 8-bit, clamped, upright (GL row 0 is the last image row), alpha = coverage.
  const Image png = readImage((base / "emission.png").string());
  ASSERT_EQ(png.width, 4);
  ASSERT_EQ(png.height, 3);
  ASSERT_EQ(png.channels, 4);
  // Sample 0: GL (0,0) -> image (0, row 2).
  EXPECT_EQ(code8(png.at(0, 2, 0)), 26);   // 0.1·255 = 25.5 -> 26
  EXPECT_EQ(code8(png.at(0, 2, 1)), 128);  // 0.5
  EXPECT_EQ(code8(png.at(0, 2, 2)), 255);  // 1.5 clamped
  EXPECT_EQ(code8(png.at(0, 2, 3)), 255);
  // Sample 1: GL (3,2) -> image (3, row 0).
  EXPECT_EQ(code8(png.at(3, 0, 0)), 64);   // 0.25
  EXPECT_EQ(code8(png.at(3, 0, 1)), 0);    // -0.25 clamped
  EXPECT_EQ(code8(png.at(3, 0, 2)), 191);  // 0.75
  EXPECT_EQ(code8(png.at(3, 0, 3)), 255);
  // Sample 2: GL (1,1) -> image (1, row 1).
  EXPECT_EQ(code8(png.at(1, 1, 0)), 85);   // 1/3
  EXPECT_EQ(code8(png.at(1, 1, 2)), 255);
  // No sample: transparent black (e.g. GL (0,2) = image (0,0), GL (3,0) = image (3,2)).
  for (int c = 0; c < 4; ++c) {
    EXPECT_EQ(png.at(0, 0, c), 0.f);
    EXPECT_EQ(png.at(3, 2, c), 0.f);
  }

  // EXR: R, G, B, A (lit alpha) and mask, float, unclamped, exact.
  const Image exr = readImage((base / "emission.exr").string());
  ASSERT_EQ(exr.width, 4);
  ASSERT_EQ(exr.height, 3);
  ASSERT_EQ(exr.channels, 5);
  const int R = exr.channel("R"), G = exr.channel("G"), B = exr.channel("B"), A = exr.channel("A"),
            M = exr.channel("mask");
  ASSERT_TRUE(R >= 0 && G >= 0 && B >= 0 && A >= 0 && M >= 0);
  EXPECT_EQ(exr.at(0, 2, R), 0.1f);
  EXPECT_EQ(exr.at(0, 2, G), 0.5f);
  EXPECT_EQ(exr.at(0, 2, B), 1.5f);
  EXPECT_EQ(exr.at(0, 2, A), 1.0f);
  EXPECT_EQ(exr.at(3, 0, G), -0.25f);
  EXPECT_EQ(exr.at(3, 0, A), 0.5f);
  EXPECT_EQ(exr.at(1, 1, R), static_cast<float>(1.0 / 3));
  EXPECT_EQ(exr.at(1, 1, B), 2.0f);
  EXPECT_EQ(exr.at(1, 1, A), 0.125f);
  int mask_count = 0;
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 4; ++x) {
      const float m = exr.at(x, y, M);
      EXPECT_TRUE(m == 0.f || m == 1.f);
      mask_count += m == 1.f;
      if (m == 0.f) {
        for (int c : {R, G, B, A}) EXPECT_EQ(exr.at(x, y, c), 0.f);
      }
    }
  EXPECT_EQ(mask_count, 3);
  EXPECT_EQ(exr.at(0, 2, M), 1.f);
  EXPECT_EQ(exr.at(3, 0, M), 1.f);
  EXPECT_EQ(exr.at(1, 1, M), 1.f);
}

TEST(Images, EvaluatorImagesAndHeatMaps) {
  TempDir tmp;
  Case k;
  RenderOutput out;
  // Emission: sample 0 exact (e = 0), sample 1 off by the tolerance in G (e = 1),
  // sample 2 off by 10× the tolerance in B (e = 10).
  out.passes.resize(2);
  for (size_t t = 0; t < 2; ++t)
    for (double v : k.ev.values[t]) out.passes[t].push_back(static_cast<float>(v));
  // Tolerances that make the float errors exact: 2^-7 on every channel.
  for (auto& t : k.tol.terms) t.abs = {0x1p-7, 0x1p-7, 0x1p-7, 0x1p-7};
  out.passes[0][0] = 0.125f;  // reference 0.1 is not a float: make it exact instead
  k.ev.values[0][0] = 0.125;
  out.passes[0][4 + 1] = -0.25f + 0x1p-7f;        // e = 1
  out.passes[0][8 + 2] = 2.0f - 10 * 0x1p-7f;     // e = 10
  // Sum: sample 0 NaN, sample 1 ambiguous (huge error), sample 2 e = sqrt(10).
  out.passes[1][0] = std::numeric_limits<float>::quiet_NaN();
  out.passes[1][4] = 100.f;
  k.tol.ambiguous[1][1] = kNearSpecularStep;
  out.passes[1][8] = static_cast<float>(0.75 + std::sqrt(10.0) * 0x1p-7);

  const auto written =
      writeEvaluatorImages(tmp.path.string(), k.scene, k.samples, k.ev, k.tol, out, "glsl-vertex-llvmpipe+bug-x");
  const fs::path base = tmp.path / "synthetic_variant_a" / "glsl-vertex-llvmpipe_bug-x";
  std::set<std::string> expect;
  for (const char* t : {"emission", "sum"})
    for (const char* ext : {".png", ".exr", ".error.png", ".error.exr"})
      expect.insert((base / (std::string(t) + ext)).string());
  EXPECT_EQ(std::set<std::string>(written.begin(), written.end()), expect);
  EXPECT_EQ(allFiles(tmp.path), expect);

  // The evaluator's values, exact in the EXR.
  const Image vexr = readImage((base / "emission.exr").string());
  ASSERT_EQ(vexr.channels, 5);
  EXPECT_EQ(vexr.at(3, 0, vexr.channel("G")), -0.25f + 0x1p-7f);
  EXPECT_EQ(vexr.at(1, 1, vexr.channel("B")), 2.0f - 10 * 0x1p-7f);

  // Heat map: the 4x3 map enlarged 64x on an opaque background, each pixel's colour
  // from the scale; the colour bar below it.
  const Image heat = readImage((base / "emission.error.png").string());
  const HeatMapLayout l = heatMapLayout(4, 3);
  ASSERT_EQ(heat.width, l.width);
  ASSERT_EQ(heat.height, l.height);
  ASSERT_EQ(heat.channels, 3);
  EXPECT_EQ(heat.description, errorScaleDescription());
  auto rgb = [&](const Image& im, int x, int row, int dx = 0, int dy = 0) {
    const int px = l.image_x + x * l.scale + l.scale / 2 + dx, py = l.image_y + row * l.scale + l.scale / 2 + dy;
    return std::array<int, 3>{code8(im.at(px, py, 0)), code8(im.at(px, py, 1)), code8(im.at(px, py, 2))};
  };
  auto codes = [](std::array<float, 3> c) {
    return std::array<int, 3>{code8(c[0]), code8(c[1]), code8(c[2])};
  };
  EXPECT_EQ(rgb(heat, 0, 2), codes(heatColor(0)));   // GL (0,0): e = 0
  EXPECT_EQ(rgb(heat, 3, 0), codes(heatColor(1)));   // GL (3,2): e = 1
  EXPECT_EQ(rgb(heat, 1, 1), codes(heatColor(10)));  // GL (1,1): e = 10
  EXPECT_EQ(rgb(heat, 1, 1, -l.scale / 2, -l.scale / 2), codes(heatColor(10)));  // nearest neighbour:
  EXPECT_EQ(rgb(heat, 1, 1, l.scale / 2 - 1, l.scale / 2 - 1), codes(heatColor(10)));  // the whole block
  EXPECT_EQ(rgb(heat, 0, 0), codes(kHeatNoSample));  // no sample
  EXPECT_EQ(code8(heat.at(0, 0, 0)), 255);           // the opaque white margin
  // The bar: brighter from left to right, as the scale.
  const int bar_row = l.bar_top + l.bar_height / 2;
  float last = -1;
  for (int x = l.image_y + 2; x < l.width - l.image_y - 2; x += 16) {
    const float lum = luminance({heat.at(x, bar_row, 0), heat.at(x, bar_row, 1), heat.at(x, bar_row, 2)});
    EXPECT_GE(lum, last) << x;
    last = lum;
  }
  EXPECT_GT(last, 0.8f);

  // The Sum: NaN, the ambiguous sample, and e = sqrt(10).
  const Image sheat = readImage((base / "sum.error.png").string());
  EXPECT_EQ(rgb(sheat, 0, 2), codes(kHeatNonFinite));
  EXPECT_EQ(rgb(sheat, 3, 0), codes(kHeatExcluded));
  EXPECT_EQ(rgb(sheat, 1, 1), codes(heatColor(std::sqrt(10.0))));

  // Error EXR: float |value − reference| per RGB, and the mask.
  const Image eexr = readImage((base / "emission.error.exr").string());
  const int R = eexr.channel("R"), G = eexr.channel("G"), B = eexr.channel("B"), M = eexr.channel("mask");
  ASSERT_TRUE(R >= 0 && G >= 0 && B >= 0 && M >= 0);
  EXPECT_EQ(eexr.at(0, 2, R), 0.f);
  EXPECT_EQ(eexr.at(3, 0, G), 0x1p-7f);
  EXPECT_EQ(eexr.at(1, 1, B), 10 * 0x1p-7f);
  EXPECT_EQ(eexr.at(1, 1, M), 1.f);
  EXPECT_EQ(eexr.at(0, 0, M), 0.f);
}

TEST(Images, MismatchedPassesAreSkipped) {
  TempDir tmp;
  Case k;
  RenderOutput out;
  out.passes.resize(2);
  for (double v : k.ev.values[1]) out.passes[1].push_back(static_cast<float>(v));
  out.passes[0].resize(3);  // wrong size: skipped
  const auto written = writeEvaluatorImages(tmp.path.string(), k.scene, k.samples, k.ev, k.tol, out, "b");
  EXPECT_EQ(written.size(), 4u);
  for (const auto& p : written) EXPECT_NE(p.find("sum"), std::string::npos) << p;
  out.passes.pop_back();  // wrong pass count: nothing matches
  EXPECT_TRUE(writeEvaluatorImages(tmp.path.string(), k.scene, k.samples, k.ev, k.tol, out, "c").empty());
}

TEST(Images, AnImageThatCannotBeReadIsAnInputErrorNamingThePath) {
  TempDir tmp;
  const fs::path junk = tmp.path / "junk.png";
  std::ofstream(junk) << "not a PNG";
  for (const fs::path& p : {tmp.path / "missing.exr", junk}) {
    try {
      imageio::readImage(p.string());
      FAIL() << "expected InputError for " << p;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file, p.string()) << e.what();
      EXPECT_NE(e.reason.find("cannot read image"), std::string::npos) << e.what();
    }
  }
  EXPECT_TRUE(imageio::imageModuleLoaded());
}

TEST(Images, UnwritableDirectoryThrowsInputErrorNamingThePath) {
  TempDir tmp;
  Case k;
  const fs::path blocker = tmp.path / "file";
  std::ofstream(blocker) << "not a directory";
  try {
    writeReferenceImages(blocker.string(), k.scene, k.samples, k.ev);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(e.file.find(blocker.string()), std::string::npos) << e.what();
  }
  // An existing directory in the place of the output file.
  const fs::path dir = tmp.path / "out";
  fs::create_directories(dir / "synthetic_variant_a" / "reference" / "emission.png" / "x");
  try {
    writeReferenceImages(dir.string(), k.scene, k.samples, k.ev);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(e.file.find("emission.png"), std::string::npos) << e.what();
  }
  // The failed write left no temporary file behind.
  for (const auto& f : allFiles(dir / "synthetic_variant_a" / "reference"))
    EXPECT_EQ(fs::path(f).filename().string().find(".tmp"), std::string::npos) << f;
}

}  // namespace
}  // namespace glp
