// Built-in meshes and vertex normals.
#include "reference/mesh.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace glp {

namespace {
const glm::vec4 kWhite{1, 1, 1, 1};
}

Mesh makeSphere(int level) {
  // The upper bound keeps every index below in int range (level 4096: 1.3e8 vertices).
  if (level < 1 || level > 4096) throw std::invalid_argument("makeSphere: level must be in [1, 4096]");
  const int slices = 4 * level, stacks = 2 * level;
  const int ring = slices + 1;  // the seam column is duplicated so the grid is regular
  Mesh m;
  m.positions.reserve(size_t(stacks + 1) * ring);
  for (int i = 0; i <= stacks; ++i) {
    // theta from the north pole (+y) to the south pole (-y); computed in double and
    // rounded once, and the poles set exactly so they are not smeared by sin(pi).
    const double theta = std::numbers::pi * i / stacks;
    for (int j = 0; j <= slices; ++j) {
      const double phi = 2 * std::numbers::pi * (j % slices) / slices;
      glm::dvec3 p(std::sin(theta) * std::sin(phi), std::cos(theta), std::sin(theta) * std::cos(phi));
      if (i == 0) p = {0, 1, 0};
      if (i == stacks) p = {0, -1, 0};
      m.positions.emplace_back(p);
      m.normals.emplace_back(glm::normalize(p));  // analytic: the unit sphere's normal is p
    }
  }
  for (int i = 0; i < stacks; ++i) {
    for (int j = 0; j < slices; ++j) {
      const unsigned a = unsigned(i * ring + j), b = a + ring, c = a + 1, d = b + 1;
      // dp/dtheta x dp/dphi points outward, so (a, b, c) with b one stack down and c one
      // slice along is counter-clockwise seen from outside. Pole triangles whose two
      // corners coincide are dropped.
      if (i != 0) m.triangles.emplace_back(a, b, c);
      if (i != stacks - 1) m.triangles.emplace_back(b, d, c);
    }
  }
  m.colors.assign(m.positions.size(), kWhite);
  return m;
}

Mesh makePlane(int level) {
  if (level < 1 || level > 4096) throw std::invalid_argument("makePlane: level must be in [1, 4096]");
  const int n = level + 1;
  Mesh m;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      m.positions.emplace_back(float(-1.0 + 2.0 * j / level), float(-1.0 + 2.0 * i / level), 0.0f);
      m.normals.emplace_back(0, 0, 1);
    }
  }
  for (int i = 0; i < level; ++i) {
    for (int j = 0; j < level; ++j) {
      const unsigned a = unsigned(i * n + j), b = a + 1, c = a + n + 1, d = a + n;
      m.triangles.emplace_back(a, b, c);  // counter-clockwise seen from +z
      m.triangles.emplace_back(a, c, d);
    }
  }
  m.colors.assign(m.positions.size(), kWhite);
  return m;
}

void computeVertexNormals(Mesh& mesh) {
  // The cross product of two edges is twice the triangle's area times its unit
  // normal, so summing raw cross products weights each face by its area.
  std::vector<glm::dvec3> sum(mesh.positions.size(), glm::dvec3(0));
  for (const glm::uvec3& t : mesh.triangles) {
    const glm::dvec3 a(mesh.positions[t.x]), b(mesh.positions[t.y]), c(mesh.positions[t.z]);
    const glm::dvec3 n = glm::cross(b - a, c - a);
    sum[t.x] += n;
    sum[t.y] += n;
    sum[t.z] += n;
  }
  mesh.normals.resize(mesh.positions.size());
  for (size_t i = 0; i < sum.size(); ++i) {
    const double len = glm::length(sum[i]);
    // A vertex touched only by degenerate triangles (or none) has no defined normal;
    // +z keeps it finite rather than feeding NaN to every evaluator.
    mesh.normals[i] = len > 0 ? glm::vec3(sum[i] / len) : glm::vec3(0, 0, 1);
  }
}

}  // namespace glp
