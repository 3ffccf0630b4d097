// SampleSet::cutOut: the one-sample set that explain renders and the deviation models
// evaluate carries every field of the sample and of the set (input types and their
// integers, glFrontFace, the point size), so one pixel is lit as it is in the whole image.
#include <gtest/gtest.h>

#include "core/scene.hpp"
#include "reference/evaluate_samples.hpp"

using namespace glp;

namespace {

Scene typedScene(const char* mesh) {
  return parseScene(std::string(R"({"mesh": )") + mesh + R"(,
      "image": {"width": 64, "height": 64}, "lights": [{"position": [1, 2, 3, 1]}],
      "material": {"specular": [1, 1, 1], "shininess": 10}, "light_model": {"two_side": true},
      "color_material": {}, "normal_type": "byte", "color_type": "ubyte", "front_face": "cw",
      "sample_at": "center"})",
                    "typed.json")
      .at(0);
}

}  // namespace

TEST(SampleCutOut, CarriesEveryFieldAndLightsAsTheWholeSet) {
  for (const char* mesh : {R"({"type": "sphere", "level": 4, "colors": "normal"})",
                           R"({"type": "points", "size": 3, "from": "sphere", "level": 4, "colors": "normal"})"}) {
    SCOPED_TRACE(mesh);
    const Scene scene = typedScene(mesh);
    const SampleSet all = sceneSamples(scene);
    ASSERT_GT(all.size(), 4u);
    ASSERT_FALSE(all.nrm_int[0].empty()) << "byte normals keep their integers";
    ASSERT_FALSE(all.color_int[0].empty()) << "ubyte colours keep their integers";
    if (all.point_size == 0) {
      EXPECT_TRUE(all.front_face_cw) << "the triangles' samples keep glFrontFace";
    }
    const auto whole = ref::evaluateSamples<double>(scene.state, scene.eyeFromObject, all, 1);
    for (size_t i : {size_t(0), all.size() / 2, all.size() - 1}) {
      const SampleSet one = all.cutOut(i);
      ASSERT_EQ(one.size(), 1u);
      EXPECT_EQ(one.width, all.width);
      EXPECT_EQ(one.height, all.height);
      EXPECT_EQ(one.offset_x, all.offset_x);
      EXPECT_EQ(one.offset_y, all.offset_y);
      EXPECT_EQ(one.normal_type, AttribType::Byte);
      EXPECT_EQ(one.color_type, AttribType::UnsignedByte);
      EXPECT_EQ(one.front_face_cw, all.front_face_cw);
      EXPECT_EQ(one.point_size, all.point_size);
      EXPECT_EQ(one.px[0], all.px[i]);
      EXPECT_EQ(one.py[0], all.py[i]);
      EXPECT_EQ(one.front_facing[0], all.front_facing[i]);
      EXPECT_EQ(one.triangle[0], all.triangle[i]);
      for (size_t k = 0; k < 3; ++k) {
        EXPECT_EQ(one.pos_obj[k][0], all.pos_obj[k][i]);
        EXPECT_EQ(one.nrm_obj[k][0], all.nrm_obj[k][i]);
        EXPECT_EQ(one.tri_a_obj[k][0], all.tri_a_obj[k][i]);
        EXPECT_EQ(one.tri_b_obj[k][0], all.tri_b_obj[k][i]);
        EXPECT_EQ(one.bary[k][0], all.bary[k][i]);
        ASSERT_EQ(one.nrm_int[k].size(), 1u);
        EXPECT_EQ(one.nrm_int[k][0], all.nrm_int[k][i]);
      }
      for (size_t k = 0; k < 4; ++k) {
        EXPECT_EQ(one.color[k][0], all.color[k][i]);
        ASSERT_EQ(one.color_int[k].size(), 1u);
        EXPECT_EQ(one.color_int[k][0], all.color_int[k][i]);
      }
      const auto single = ref::evaluateSamples<double>(scene.state, scene.eyeFromObject, one, 1);
      ASSERT_EQ(single.values.size(), whole.values.size());
      for (size_t t = 0; t < whole.values.size(); ++t)
        for (size_t c = 0; c < 4; ++c)
          EXPECT_EQ(single.values[t][c], whole.values[t][4 * i + c]) << "term " << t << " channel " << c;
    }
  }
}

TEST(SampleCutOut, FloatInputsKeepNoIntegers) {
  const Scene s = parseScene(R"({"mesh": {"type": "sphere", "level": 3}, "image": {"width": 16, "height": 16},
      "lights": [{}]})", "f.json").at(0);
  const SampleSet all = sceneSamples(s);
  ASSERT_GT(all.size(), 0u);
  const SampleSet one = all.cutOut(0);
  for (const auto& v : one.nrm_int) EXPECT_TRUE(v.empty());
  for (const auto& v : one.color_int) EXPECT_TRUE(v.empty());
  EXPECT_FALSE(one.front_face_cw);
  EXPECT_EQ(one.point_size, 0);
}
