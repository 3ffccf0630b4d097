// Built-in meshes and vertex normals (reference/mesh.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include "reference/mesh.hpp"

namespace glp {
namespace {

glm::dvec3 faceNormal(const Mesh& m, const glm::uvec3& t) {
  const glm::dvec3 a(m.positions[t.x]), b(m.positions[t.y]), c(m.positions[t.z]);
  return glm::cross(b - a, c - a);
}

TEST(MeshSphere, CountsMatchTheDocumentedTessellation) {
  for (int level : {1, 2, 5}) {
    const Mesh m = makeSphere(level);
    const int slices = 4 * level, stacks = 2 * level;
    EXPECT_EQ(m.positions.size(), size_t((stacks + 1) * (slices + 1)));
    // Two triangles per quad, minus one at each pole per slice.
    EXPECT_EQ(m.triangles.size(), size_t(2 * slices * stacks - 2 * slices));
    EXPECT_EQ(m.normals.size(), m.positions.size());
    EXPECT_EQ(m.colors.size(), m.positions.size());
  }
}

TEST(MeshSphere, NormalsAreUnitOutwardAndOnTheSphere) {
  const Mesh m = makeSphere(6);
  for (size_t i = 0; i < m.positions.size(); ++i) {
    const glm::dvec3 p(m.positions[i]), n(m.normals[i]);
    EXPECT_NEAR(glm::length(p), 1.0, 1e-6) << "vertex " << i;
    EXPECT_NEAR(glm::length(n), 1.0, 1e-6) << "vertex " << i;
    EXPECT_GT(glm::dot(n, p), 0.999999) << "vertex " << i;  // outward: parallel to p
    EXPECT_EQ(m.colors[i], glm::vec4(1, 1, 1, 1));
  }
}

TEST(MeshSphere, TrianglesAreCounterClockwiseSeenFromOutside) {
  const Mesh m = makeSphere(4);
  for (const glm::uvec3& t : m.triangles) {
    const glm::dvec3 n = faceNormal(m, t);
    const glm::dvec3 centroid = (glm::dvec3(m.positions[t.x]) + glm::dvec3(m.positions[t.y]) +
                                 glm::dvec3(m.positions[t.z])) / 3.0;
    EXPECT_GT(glm::length(n), 1e-6) << "degenerate triangle";
    EXPECT_GT(glm::dot(n, centroid), 0);
  }
}

TEST(MeshSphere, PolesAreExactAndLevelZeroIsRefused) {
  const Mesh m = makeSphere(3);
  EXPECT_EQ(m.positions.front(), glm::vec3(0, 1, 0));
  EXPECT_EQ(m.positions.back(), glm::vec3(0, -1, 0));
  EXPECT_THROW(makeSphere(0), std::invalid_argument);
}

TEST(MeshPlane, GridFacingPlusZ) {
  const Mesh m = makePlane(3);
  EXPECT_EQ(m.positions.size(), 16u);
  EXPECT_EQ(m.triangles.size(), 18u);
  EXPECT_EQ(m.positions.front(), glm::vec3(-1, -1, 0));
  EXPECT_EQ(m.positions.back(), glm::vec3(1, 1, 0));
  for (const glm::vec3& n : m.normals) EXPECT_EQ(n, glm::vec3(0, 0, 1));
  double area = 0;
  for (const glm::uvec3& t : m.triangles) {
    const glm::dvec3 n = faceNormal(m, t);
    EXPECT_GT(n.z, 0);  // counter-clockwise seen from +z
    area += 0.5 * n.z;
  }
  EXPECT_NEAR(area, 4.0, 1e-12);  // covers [-1,1]^2 exactly once
  EXPECT_THROW(makePlane(0), std::invalid_argument);
}

TEST(MeshNormals, AreaWeightedAndNormalized) {
  // Two triangles sharing vertex 0: one in the z = 0 plane with area 2, one in the
  // x = 0 plane with area 0.5. The shared normal is (2*(0,0,1) + 0.5*(1,0,0)) normalized.
  Mesh m;
  m.positions = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {0, 1, 0}, {0, 0, 1}, {5, 5, 5}};
  m.triangles = {{0, 1, 2}, {0, 3, 4}};
  computeVertexNormals(m);
  ASSERT_EQ(m.normals.size(), 6u);
  const glm::dvec3 expect = glm::normalize(glm::dvec3(0.5, 0, 2));
  EXPECT_NEAR(m.normals[0].x, expect.x, 1e-7);
  EXPECT_NEAR(m.normals[0].y, expect.y, 1e-7);
  EXPECT_NEAR(m.normals[0].z, expect.z, 1e-7);
  EXPECT_EQ(m.normals[1], glm::vec3(0, 0, 1));
  EXPECT_EQ(m.normals[3], glm::vec3(1, 0, 0));
  EXPECT_EQ(m.normals[5], glm::vec3(0, 0, 1));  // unreferenced: the documented fallback
}

TEST(MeshNormals, SphereFaceNormalsAgreeWithAnalyticOnes) {
  Mesh m = makeSphere(8);
  const std::vector<glm::vec3> analytic = m.normals;
  computeVertexNormals(m);
  std::vector<bool> used(m.positions.size(), false);
  for (const glm::uvec3& t : m.triangles) used[t.x] = used[t.y] = used[t.z] = true;
  for (size_t i = 0; i < analytic.size(); ++i)
    if (used[i]) EXPECT_GT(glm::dot(glm::dvec3(analytic[i]), glm::dvec3(m.normals[i])), 0.98) << "vertex " << i;
}

}  // namespace
}  // namespace glp
