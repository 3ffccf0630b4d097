// Integer normals and colours (reference/vertex_input.hpp): GL 2.1 Table 2.9's conversion,
// the quantization a program storing floats in that type does, and what the reference
// lights, worked by hand; glFrontFace and samples at the pixel centres (core/scene.hpp).
#include <gtest/gtest.h>

#include <cmath>

#include "core/errors.hpp"
#include "core/scene.hpp"
#include "reference/evaluate_samples.hpp"
#include "reference/vertex_input.hpp"

namespace glp {
namespace {

TEST(VertexInput, Gl21TableTwoNineByHand) {
  EXPECT_DOUBLE_EQ(convertComponent(AttribType::Byte, 0), 1.0 / 255.0);  // a signed 0 is not 0
  EXPECT_DOUBLE_EQ(convertComponent(AttribType::Byte, 127), 1.0);
  EXPECT_DOUBLE_EQ(convertComponent(AttribType::Byte, -128), -1.0);      // (2 * -128 + 1) / 255
  EXPECT_DOUBLE_EQ(convertComponent(AttribType::Byte, 64), 129.0 / 255.0);
  EXPECT_DOUBLE_EQ(convertComponent(AttribType::Short, 32767), 1.0);
  EXPECT_DOUBLE_EQ(convertComponent(AttribType::Short, 0), 1.0 / 65535.0);
  EXPECT_DOUBLE_EQ(convertComponent(AttribType::Int, 0), 1.0 / 4294967295.0);
  EXPECT_DOUBLE_EQ(convertComponent(AttribType::UnsignedByte, 51), 0.2);
  EXPECT_DOUBLE_EQ(convertComponent(AttribType::Fixed, 32768), 0.5);
  EXPECT_DOUBLE_EQ(convertComponent(AttribType::Fixed, -65536), -1.0);
}

TEST(VertexInput, Gl42RuleByHand) {
  EXPECT_DOUBLE_EQ(convertComponent(AttribType::Byte, 0, SignedRule::Gl42), 0.0);
  EXPECT_DOUBLE_EQ(convertComponent(AttribType::Byte, 64, SignedRule::Gl42), 64.0 / 127.0);
  EXPECT_DOUBLE_EQ(convertComponent(AttribType::Byte, -127, SignedRule::Gl42), -1.0);
  EXPECT_DOUBLE_EQ(convertComponent(AttribType::Byte, -128, SignedRule::Gl42), -1.0);  // clamped, not -1.00787
  EXPECT_DOUBLE_EQ(convertComponent(AttribType::UnsignedByte, 51, SignedRule::Gl42), 0.2);  // unsigned: one rule
}

TEST(VertexInput, QuantizationPicksTheNearestIntegerAndClampsToTheRange) {
  EXPECT_EQ(quantizeComponent(AttribType::Byte, 1.0), 127);
  EXPECT_EQ(quantizeComponent(AttribType::Byte, -1.0), -128);
  EXPECT_EQ(quantizeComponent(AttribType::Byte, 0.0), 0);  // 1/255 is the nearest to 0 there is
  EXPECT_EQ(quantizeComponent(AttribType::Byte, 5.0), 127);
  EXPECT_EQ(quantizeComponent(AttribType::Byte, -5.0), -128);
  EXPECT_EQ(quantizeComponent(AttribType::UnsignedByte, -0.5), 0);
  EXPECT_EQ(quantizeComponent(AttribType::UnsignedByte, 0.2), 51);
  EXPECT_EQ(quantizeComponent(AttribType::Fixed, 0.5), 32768);
  EXPECT_EQ(quantizeComponent(AttribType::Fixed, 1e6), 2147483647);  // 16.16 overflows at 32768
  EXPECT_EQ(quantizeComponent(AttribType::Short, std::nan("")), -32768);
  // Every byte reads back as itself.
  for (int c = -128; c <= 127; ++c)
    EXPECT_EQ(quantizeComponent(AttribType::Byte, convertComponent(AttribType::Byte, c)), c) << c;
}

Scene plane(const std::string& extra, const std::string& mesh = R"({"type": "plane", "level": 1})") {
  return parseScene(R"({"mesh": )" + mesh + R"(, "image": {"width": 8, "height": 8},
      "camera": {"eye": [0, 0, 4]}, "lights": [{"position": [1, 0, 0, 0]}],
      "material": {"ambient": [0, 0, 0], "diffuse": [1, 1, 1]}, "light_model": {"ambient": [0, 0, 0]})" +
                        extra + "}",
                    "plane.json")
      .at(0);
}

TEST(VertexInput, AByteNormalOfAPlaneFacingTheViewerLightsAGrazingLightByHand) {
  // The plane's normal (0, 0, 1) as GL_BYTE is (0, 0, 127), which GL 2.1 reads as
  // (1/255, 1/255, 1): a light along +x, at 90 degrees to the true normal, lights it
  // with n.L = 1/255 (GL_NORMALIZE off), and GL 4.2's rule gives 0.
  const Scene s = plane(R"(, "normal_type": "byte")");
  SampleSet samples = sceneSamples(s);
  ASSERT_GT(samples.size(), 0u);
  ASSERT_EQ(samples.nrm_int[2].size(), samples.size());
  EXPECT_EQ(samples.nrm_int[0][0], 0);
  EXPECT_EQ(samples.nrm_int[2][0], 127);
  EXPECT_FLOAT_EQ(samples.nrm_obj[0][0], float(1.0 / 255.0));
  auto ev = ref::evaluateSamples<double>(s.state, s.eyeFromObject, samples, 1);
  const size_t sum = ev.terms.size() - 1;
  EXPECT_NEAR(ev.values[sum][0], 1.0 / 255.0, 1e-9);
  applyAttribTypes(s.state.normal_type, s.state.color_type, samples, SignedRule::Gl42);
  ev = ref::evaluateSamples<double>(s.state, s.eyeFromObject, samples, 1);
  EXPECT_EQ(ev.values[sum][0], 0.0);
  // Float normals: 0 as well.
  const Scene f = plane("");
  const SampleSet fs = sceneSamples(f);
  EXPECT_TRUE(fs.nrm_int[0].empty());
  EXPECT_EQ(ref::evaluateSamples<double>(f.state, f.eyeFromObject, fs, 1).values[sum][0], 0.0);
}

TEST(VertexInput, UnsignedByteColoursAreCOver255) {
  const Scene s = plane(R"(, "color_type": "ubyte")",
                        R"({"type": "plane", "level": 1, "colors": [0.2, 0.5, 1.2]})");
  const SampleSet samples = sceneSamples(s);
  ASSERT_GT(samples.size(), 0u);
  EXPECT_EQ(samples.color_int[0][0], 51);
  EXPECT_EQ(samples.color_int[1][0], 128);  // 127.5 rounds to even
  EXPECT_EQ(samples.color_int[2][0], 255);  // 1.2 is beyond the range
  EXPECT_FLOAT_EQ(samples.color[1][0], float(128.0 / 255.0));
}

TEST(VertexInput, FrontFaceClockwiseTurnsTheFacingOfEverySample) {
  const SampleSet ccw = sceneSamples(plane(""));
  const SampleSet cw = sceneSamples(plane(R"(, "front_face": "cw")"));
  ASSERT_EQ(ccw.size(), cw.size());
  ASSERT_GT(cw.size(), 0u);
  EXPECT_TRUE(cw.front_face_cw);
  for (size_t i = 0; i < cw.size(); ++i) {
    EXPECT_EQ(ccw.front_facing[i], 1);  // the plane turns counter-clockwise towards the viewer
    EXPECT_EQ(cw.front_facing[i], 0);
  }
}

TEST(VertexInput, CentreSamplesSitAtThePixelCentresAndAreDrawnAQuarterPixelOver) {
  const Scene s = plane(R"(, "sample_at": "center")");
  const SampleSet c = sceneSamples(s);
  EXPECT_EQ(c.offset_x, 0.5);
  EXPECT_EQ(c.drawShiftX(), 0.25);
  const glm::dmat4 shifted = shiftedProjection(s.clipFromEye, s.width, s.height, 0.25, 0.25);
  // A sample's position lands a quarter pixel right and up of its pixel centre, at +0.75.
  const glm::dmat4 clipFromObject = shifted * s.eyeFromObject;
  for (size_t i = 0; i < c.size(); ++i) {
    const glm::dvec4 p = clipFromObject * glm::dvec4(c.pos_obj[0][i], c.pos_obj[1][i], c.pos_obj[2][i], 1);
    EXPECT_NEAR((p.x / p.w + 1) * 0.5 * s.width, c.px[i] + 0.75, 1e-5);
    EXPECT_NEAR((p.y / p.w + 1) * 0.5 * s.height, c.py[i] + 0.75, 1e-5);
  }
}

TEST(VertexInput, BadValuesAreRefusedNamingTheField) {
  EXPECT_THROW(plane(R"(, "normal_type": "ubyte")"), InputError);  // a normal has no unsigned type
  EXPECT_THROW(plane(R"(, "color_type": "double")"), InputError);
  EXPECT_THROW(plane(R"(, "front_face": "clockwise")"), InputError);
  EXPECT_THROW(plane(R"(, "sample_at": "centre")"), InputError);
  try {
    plane(R"(, "front_face": "clockwise")");
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/front_face"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace glp
