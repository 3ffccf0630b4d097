// The aligned samples: one per covered pixel, at the documented window point,
// with the tiny triangle's corners where samples.hpp says.
#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include "reference/samples.hpp"

namespace glp {
namespace {

Mesh quad(float z, bool ccw, glm::vec3 normal = {0, 0, 1}) {
  Mesh m;
  m.positions = {{-1, -1, z}, {1, -1, z}, {1, 1, z}, {-1, 1, z}};
  m.normals.assign(4, normal);
  m.colors = {{1, 0, 0, 1}, {0, 1, 0, 1}, {0, 0, 1, 1}, {1, 1, 1, 1}};
  if (ccw) m.triangles = {{0, 1, 2}, {0, 2, 3}};
  else m.triangles = {{0, 2, 1}, {0, 3, 2}};
  return m;
}

glm::dvec3 toWindow(const glm::dmat4& clipFromObject, glm::dvec3 p, int w, int h) {
  const glm::dvec4 c = clipFromObject * glm::dvec4(p, 1);
  return {(c.x / c.w + 1) * 0.5 * w, (c.y / c.w + 1) * 0.5 * h, c.z / c.w};
}

TEST(Raster, SamplesSitAtTheDocumentedWindowPoints) {
  const int w = 32, h = 24;
  const glm::dmat4 proj = glm::perspective(glm::radians(60.0), double(w) / h, 0.5, 10.0);
  const glm::dmat4 view = glm::translate(glm::dmat4(1), glm::dvec3(0.1, -0.05, 0));
  const SampleSet s = rasterizeSamples(quad(-2, true), view, proj, w, h);
  ASSERT_GT(s.size(), 200u);
  const glm::dmat4 clipFromObject = proj * view;
  for (size_t i = 0; i < s.size(); ++i) {
    const glm::dvec3 p(s.pos_obj[0][i], s.pos_obj[1][i], s.pos_obj[2][i]);
    const glm::dvec3 win = toWindow(clipFromObject, p, w, h);
    // float rounding of the object position moves it by far less than a pixel
    EXPECT_NEAR(win.x, s.px[i] + kSampleOffset, 1e-3);
    EXPECT_NEAR(win.y, s.py[i] + kSampleOffset, 1e-3);
    const glm::dvec3 a = toWindow(clipFromObject, {s.tri_a_obj[0][i], s.tri_a_obj[1][i], s.tri_a_obj[2][i]}, w, h);
    const glm::dvec3 b = toWindow(clipFromObject, {s.tri_b_obj[0][i], s.tri_b_obj[1][i], s.tri_b_obj[2][i]}, w, h);
    EXPECT_NEAR(a.x, s.px[i] + kSampleOffset, 1e-3);
    EXPECT_NEAR(a.y, s.py[i] + kCornerNear, 1e-3);
    EXPECT_NEAR(b.x, s.px[i] + kCornerNear, 1e-3);
    EXPECT_NEAR(b.y, s.py[i] + kSampleOffset, 1e-3);
    EXPECT_NEAR(a.z, win.z, 1e-5);
    EXPECT_EQ(s.front_facing[i], 1);
    EXPECT_FLOAT_EQ(s.nrm_obj[2][i], 1.0f);
    EXPECT_NEAR(s.pos_obj[2][i], -2.0f, 1e-6);
  }
}

TEST(Raster, InterpolationIsPerspectiveCorrect) {
  // A quad slanted in depth: the sample is the ray/plane intersection, so its
  // projection is the sample point (checked above) and it lies on the plane.
  Mesh m;
  m.positions = {{-1, -1, -1}, {1, -1, -3}, {1, 1, -3}, {-1, 1, -1}};
  m.normals.assign(4, glm::normalize(glm::vec3(1, 0, 1)));
  m.colors.assign(4, glm::vec4(1));
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  const glm::dmat4 proj = glm::perspective(glm::radians(90.0), 1.0, 0.1, 10.0);
  const SampleSet s = rasterizeSamples(m, glm::dmat4(1), proj, 16, 16);
  ASSERT_GT(s.size(), 50u);
  for (size_t i = 0; i < s.size(); ++i) {
    // plane x + z = −2
    EXPECT_NEAR(s.pos_obj[0][i] + s.pos_obj[2][i], -2.0, 1e-5);
    EXPECT_NEAR(glm::length(glm::vec3(s.nrm_obj[0][i], s.nrm_obj[1][i], s.nrm_obj[2][i])), 1.0, 1e-6);
  }
}

TEST(Raster, NearerSurfaceWinsAndClockwiseIsBack) {
  Mesh far_ccw = quad(-3, true), near_cw = quad(-2, false, {0, 0, -1});
  Mesh both = far_ccw;
  const uint32_t base = static_cast<uint32_t>(both.positions.size());
  for (auto p : near_cw.positions) both.positions.push_back(p);
  for (auto n : near_cw.normals) both.normals.push_back(n);
  for (auto c : near_cw.colors) both.colors.push_back(c);
  for (auto t : near_cw.triangles) both.triangles.push_back(t + glm::uvec3(base));
  const glm::dmat4 proj = glm::perspective(glm::radians(60.0), 1.0, 0.5, 10.0);
  const SampleSet s = rasterizeSamples(both, glm::dmat4(1), proj, 16, 16);
  ASSERT_GT(s.size(), 0u);
  for (size_t i = 0; i < s.size(); ++i) {
    EXPECT_NEAR(s.pos_obj[2][i], -2.0f, 1e-6);  // the nearer quad
    EXPECT_EQ(s.front_facing[i], 0);             // wound clockwise in window space
    EXPECT_FLOAT_EQ(s.nrm_obj[2][i], -1.0f);
  }
}

TEST(Raster, NonUnitNormalsKeepTheirLength) {
  Mesh m = quad(-2, true, {0, 0, 2.5f});
  const glm::dmat4 proj = glm::perspective(glm::radians(60.0), 1.0, 0.5, 10.0);
  const SampleSet s = rasterizeSamples(m, glm::dmat4(1), proj, 8, 8);
  ASSERT_GT(s.size(), 0u);
  for (size_t i = 0; i < s.size(); ++i) EXPECT_FLOAT_EQ(s.nrm_obj[2][i], 2.5f);
}

}  // namespace
}  // namespace glp
