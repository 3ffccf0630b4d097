// The reference rasterizer that places the aligned samples (see samples.hpp).
#include <algorithm>
#include <cmath>
#include <limits>

#include "reference/samples.hpp"

namespace glp {

void SampleSet::resize(size_t n) {
  px.resize(n);
  py.resize(n);
  for (auto& v : pos_obj) v.resize(n);
  for (auto& v : nrm_obj) v.resize(n);
  for (auto& v : color) v.resize(n);
  front_facing.resize(n);
  for (auto& v : tri_a_obj) v.resize(n);
  for (auto& v : tri_b_obj) v.resize(n);
  triangle.resize(n);
  for (auto& v : bary) v.resize(n);
  for (auto& v : nrm_int)
    if (!v.empty()) v.resize(n);
  for (auto& v : color_int)
    if (!v.empty()) v.resize(n);
}

SampleSet SampleSet::cutOut(size_t i) const {
  SampleSet o;
  o.width = width;
  o.height = height;
  o.offset_x = offset_x;
  o.offset_y = offset_y;
  o.normal_type = normal_type;
  o.color_type = color_type;
  o.front_face_cw = front_face_cw;
  o.point_size = point_size;
  // nrm_int / color_int stay empty for float inputs: resize() keeps an empty one empty.
  for (size_t k = 0; k < 3; ++k)
    if (!nrm_int[k].empty()) o.nrm_int[k].resize(1);
  for (size_t k = 0; k < 4; ++k)
    if (!color_int[k].empty()) o.color_int[k].resize(1);
  o.resize(1);
  o.px[0] = px[i];
  o.py[0] = py[i];
  for (size_t k = 0; k < 3; ++k) {
    o.pos_obj[k][0] = pos_obj[k][i];
    o.nrm_obj[k][0] = nrm_obj[k][i];
    o.tri_a_obj[k][0] = tri_a_obj[k][i];
    o.tri_b_obj[k][0] = tri_b_obj[k][i];
    if (i < bary[k].size()) o.bary[k][0] = bary[k][i];
    if (!nrm_int[k].empty()) o.nrm_int[k][0] = nrm_int[k][i];
  }
  for (size_t k = 0; k < 4; ++k) {
    o.color[k][0] = color[k][i];
    if (!color_int[k].empty()) o.color_int[k][0] = color_int[k][i];
  }
  o.front_facing[0] = front_facing[i];
  if (i < triangle.size()) o.triangle[0] = triangle[i];
  return o;
}

namespace {

struct Hit {
  double depth = std::numeric_limits<double>::infinity();  // NDC z at the sample point
  uint32_t triangle = 0;
  double b0 = 0, b1 = 0, b2 = 0;  // perspective-correct barycentrics
  bool front = true;
  bool hit = false;
};

}  // namespace

SampleSet rasterizeSamples(const Mesh& mesh, const glm::dmat4& eyeFromObject,
                           const glm::dmat4& clipFromEye, int width, int height) {
  return rasterizeSamplesAt(mesh, eyeFromObject, clipFromEye, width, height, kSampleOffset, kSampleOffset);
}

SampleSet rasterizeSamplesAt(const Mesh& mesh, const glm::dmat4& eyeFromObject,
                             const glm::dmat4& clipFromEye, int width, int height,
                             double offset_x, double offset_y, bool front_face_cw) {
  const glm::dmat4 clipFromObject = clipFromEye * eyeFromObject;
  const glm::dmat4 objectFromClip = glm::inverse(clipFromObject);
  std::vector<Hit> hits(static_cast<size_t>(width) * static_cast<size_t>(height));

  for (uint32_t t = 0; t < mesh.triangles.size(); ++t) {
    const glm::uvec3 tri = mesh.triangles[t];
    glm::dvec4 clip[3];
    glm::dvec3 win[3];  // window x, y and NDC z
    bool behind = false;
    for (int k = 0; k < 3; ++k) {
      clip[k] = clipFromObject * glm::dvec4(glm::dvec3(mesh.positions[tri[k]]), 1.0);
      // No near-plane clipping: a triangle reaching behind the eye is left out
      // (documented limitation; scenes keep meshes in front of the near plane).
      if (!(clip[k].w > 0)) behind = true;
      const glm::dvec3 ndc = glm::dvec3(clip[k]) / clip[k].w;
      win[k] = {(ndc.x + 1.0) * 0.5 * width, (ndc.y + 1.0) * 0.5 * height, ndc.z};
    }
    if (behind) continue;
    // Twice the signed window-space area: > 0 is counter-clockwise = front (glFrontFace CCW).
    const double area = (win[1].x - win[0].x) * (win[2].y - win[0].y) -
                        (win[2].x - win[0].x) * (win[1].y - win[0].y);
    if (area == 0 || !std::isfinite(area)) continue;
    const double xmin = std::min({win[0].x, win[1].x, win[2].x});
    const double xmax = std::max({win[0].x, win[1].x, win[2].x});
    const double ymin = std::min({win[0].y, win[1].y, win[2].y});
    const double ymax = std::max({win[0].y, win[1].y, win[2].y});
    // Clamp in double before converting: huge window coordinates must not overflow int.
    auto ci = [](double v, int lo, int hi) { return v <= lo ? lo : v >= hi ? hi : static_cast<int>(v); };
    const int x0 = ci(std::floor(xmin - offset_x), 0, width);
    const int x1 = ci(std::ceil(xmax - offset_x), -1, width - 1);
    const int y0 = ci(std::floor(ymin - offset_y), 0, height);
    const int y1 = ci(std::ceil(ymax - offset_y), -1, height - 1);
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const double sx = x + offset_x, sy = y + offset_y;
        // Screen-space barycentrics from edge functions.
        const double e0 = (win[2].x - win[1].x) * (sy - win[1].y) - (win[2].y - win[1].y) * (sx - win[1].x);
        const double e1 = (win[0].x - win[2].x) * (sy - win[2].y) - (win[0].y - win[2].y) * (sx - win[2].x);
        const double e2 = (win[1].x - win[0].x) * (sy - win[0].y) - (win[1].y - win[0].y) * (sx - win[0].x);
        const double l0 = e0 / area, l1 = e1 / area, l2 = e2 / area;
        if (l0 < 0 || l1 < 0 || l2 < 0) continue;
        const double z = l0 * win[0].z + l1 * win[1].z + l2 * win[2].z;
        if (z < -1 || z > 1) continue;
        Hit& h = hits[static_cast<size_t>(y) * width + x];
        if (!(z < h.depth)) continue;
        // Perspective-correct barycentrics: the exact ray/triangle intersection.
        const double p0 = l0 / clip[0].w, p1 = l1 / clip[1].w, p2 = l2 / clip[2].w;
        const double sum = p0 + p1 + p2;
        h = {z, t, p0 / sum, p1 / sum, p2 / sum, (area > 0) != front_face_cw, true};
      }
    }
  }

  SampleSet s;
  s.width = width;
  s.height = height;
  s.offset_x = offset_x;
  s.offset_y = offset_y;
  s.front_face_cw = front_face_cw;
  size_t n = 0;
  for (const Hit& h : hits) n += h.hit ? 1 : 0;
  s.resize(n);
  const bool has_normals = mesh.normals.size() == mesh.positions.size();
  const bool has_colors = mesh.colors.size() == mesh.positions.size();
  size_t i = 0;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const Hit& h = hits[static_cast<size_t>(y) * width + x];
      if (!h.hit) continue;
      const glm::uvec3 tri = mesh.triangles[h.triangle];
      const double b[3] = {h.b0, h.b1, h.b2};
      glm::dvec3 p(0), nsum(0);
      glm::dvec4 c(0);
      double nlen = 0;
      for (int k = 0; k < 3; ++k) {
        p += b[k] * glm::dvec3(mesh.positions[tri[k]]);
        if (has_normals) {
          const glm::dvec3 nk(mesh.normals[tri[k]]);
          nsum += b[k] * nk;
          nlen += b[k] * glm::length(nk);
        }
        c += b[k] * (has_colors ? glm::dvec4(mesh.colors[tri[k]]) : glm::dvec4(1.0));
      }
      // The interpolated normal keeps the direction of the interpolation and the
      // (interpolated) length of the vertex normals, so unit-normal meshes give unit
      // sample normals and "normal_length" scenes keep their non-unit length.
      const double nl = glm::length(nsum);
      const glm::dvec3 normal = nl > 0 ? nsum * (nlen / nl) : nsum;
      s.px[i] = x;
      s.py[i] = y;
      for (int k = 0; k < 3; ++k) {
        s.pos_obj[k][i] = static_cast<float>(p[k]);
        s.nrm_obj[k][i] = static_cast<float>(normal[k]);
      }
      for (int k = 0; k < 4; ++k) s.color[k][i] = static_cast<float>(c[k]);
      s.front_facing[i] = h.front ? 1 : 0;
      s.triangle[i] = h.triangle;
      for (int k = 0; k < 3; ++k) s.bary[k][i] = b[k];
      // Corners of the tiny triangle at the sample's depth.
      auto unproject = [&](double wx, double wy) {
        const glm::dvec4 ndc(2.0 * wx / width - 1.0, 2.0 * wy / height - 1.0, h.depth, 1.0);
        const glm::dvec4 o = objectFromClip * ndc;
        return glm::dvec3(o) / o.w;
      };
      // At the default offset (0.75, 0.10) and (0.10, 0.75) of the pixel; elsewhere the
      // same place relative to the sample, where drawShiftX/Y puts them back.
      const double dx = s.drawShiftX(), dy = s.drawShiftY();
      const glm::dvec3 a = unproject(x + kSampleOffset - dx, y + kCornerNear - dy);
      const glm::dvec3 bb = unproject(x + kCornerNear - dx, y + kSampleOffset - dy);
      for (int k = 0; k < 3; ++k) {
        s.tri_a_obj[k][i] = static_cast<float>(a[k]);
        s.tri_b_obj[k][i] = static_cast<float>(bb[k]);
      }
      ++i;
    }
  }
  return s;
}

SampleSet rasterizePoints(const Mesh& mesh, const glm::dmat4& eyeFromObject, const glm::dmat4& clipFromEye,
                          int width, int height, int size) {
  const glm::dmat4 clipFromObject = clipFromEye * eyeFromObject;
  const int ps = size < 1 ? 1 : size;
  constexpr double kMargin = 1e-3;  // px from a rounding boundary
  // A pixel is a sample when exactly one point may cover it and that point surely does:
  // the rules GL versions and drivers use for a point's square agree on its inside but
  // may differ by a pixel on its edge ring (GL 2.1 §3.4 snaps the square's centre, GL 3.x
  // centres it on the point), and with one point per pixel the draw order never matters.
  std::vector<int32_t> owner(size_t(width) * size_t(height), -1);
  std::vector<uint16_t> may(size_t(width) * size_t(height), 0);
  struct Square { int32_t v; int x0, y0; };
  std::vector<Square> squares;
  auto near_boundary = [&](double v) { return std::abs(v - std::nearbyint(v)) < kMargin; };
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    const glm::dvec4 c = clipFromObject * glm::dvec4(glm::dvec3(mesh.positions[v]), 1.0);
    if (!(c.w > 0)) continue;
    const glm::dvec3 ndc = glm::dvec3(c) / c.w;
    if (!(std::abs(ndc.x) < 1 - 1e-6 && std::abs(ndc.y) < 1 - 1e-6 && std::abs(ndc.z) < 1 - 1e-6)) continue;
    const double xw = (ndc.x + 1.0) * 0.5 * width, yw = (ndc.y + 1.0) * 0.5 * height;
    // Odd sizes: the square around the pixel holding (xw, yw); even: around the nearest corner.
    const double bx = ps % 2 ? xw : xw + 0.5, by = ps % 2 ? yw : yw + 0.5;
    if (near_boundary(bx) || near_boundary(by)) continue;
    const int x0 = int(std::floor(bx)) - (ps % 2 ? (ps - 1) / 2 : ps / 2);
    const int y0 = int(std::floor(by)) - (ps % 2 ? (ps - 1) / 2 : ps / 2);
    squares.push_back({int32_t(v), x0, y0});
    for (int y = y0 - 1; y <= y0 + ps; ++y)
      for (int x = x0 - 1; x <= x0 + ps; ++x)
        if (x >= 0 && y >= 0 && x < width && y < height) {
          uint16_t& m = may[size_t(y) * size_t(width) + size_t(x)];
          if (m < 2) ++m;
        }
  }
  const int ring = ps >= 3 ? 1 : 0;
  for (const Square& q : squares)
    for (int y = q.y0 + ring; y < q.y0 + ps - ring; ++y)
      for (int x = q.x0 + ring; x < q.x0 + ps - ring; ++x)
        if (x >= 0 && y >= 0 && x < width && y < height && may[size_t(y) * size_t(width) + size_t(x)] == 1)
          owner[size_t(y) * size_t(width) + size_t(x)] = q.v;
  SampleSet s;
  s.width = width;
  s.height = height;
  s.point_size = ps;
  size_t n = 0;
  for (int32_t o : owner) n += o >= 0 ? 1 : 0;
  s.resize(n);
  const bool has_normals = mesh.normals.size() == mesh.positions.size();
  const bool has_colors = mesh.colors.size() == mesh.positions.size();
  size_t i = 0;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const int32_t o = owner[size_t(y) * size_t(width) + size_t(x)];
      if (o < 0) continue;
      const size_t v = size_t(o);
      s.px[i] = x;
      s.py[i] = y;
      for (int k = 0; k < 3; ++k) {
        s.pos_obj[k][i] = s.tri_a_obj[k][i] = s.tri_b_obj[k][i] = mesh.positions[v][k];
        s.nrm_obj[k][i] = has_normals ? mesh.normals[v][k] : (k == 2 ? 1.0f : 0.0f);
      }
      for (int k = 0; k < 4; ++k) s.color[k][i] = has_colors ? mesh.colors[v][k] : 1.0f;
      s.front_facing[i] = 1;
      s.triangle[i] = uint32_t(v);
      s.bary[0][i] = 1;
      s.bary[1][i] = s.bary[2][i] = 0;
      ++i;
    }
  return s;
}

glm::dmat4 shiftedProjection(const glm::dmat4& clipFromEye, int width, int height, double dx, double dy) {
  if (dx == 0 && dy == 0) return clipFromEye;
  // window x = (ndc_x + 1) * width / 2: dx pixels are 2 dx / width in NDC, i.e. clip.x += that * clip.w.
  glm::dmat4 t(1.0);
  t[3][0] = 2.0 * dx / width;
  t[3][1] = 2.0 * dy / height;
  return t * clipFromEye;
}

}  // namespace glp
