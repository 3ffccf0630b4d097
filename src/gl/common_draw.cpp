#include "gl/common_draw.hpp"

#include <GL/gl.h>

#include <algorithm>
#include <atomic>
#include <stdexcept>
#include <string>

namespace glp::gl {
namespace {

/// Calls emit(sample, corner) for the 3 vertices of every sample, in draw order.
/// corner 0 = A, 1 = B, 2 = C (the sample, last); for Points, C alone.
template <class Emit> void forEachVertex(const SampleSet& s, SampleShape shape, Emit&& emit) {
  if (shape == SampleShape::MeshPoints) {
    // One vertex per point, the first sample of each, in the points' order (a later point
    // covers an earlier one, as rasterizePoints has it).
    std::vector<size_t> first;
    std::vector<uint8_t> seen;
    for (size_t i = 0; i < s.size(); ++i) {
      const uint32_t p = s.triangle[i];
      if (p >= seen.size()) seen.resize(size_t(p) + 1, 0);
      if (!seen[p]) {
        seen[p] = 1;
        first.push_back(i);
      }
    }
    std::sort(first.begin(), first.end(), [&](size_t a, size_t b) { return s.triangle[a] < s.triangle[b]; });
    for (size_t i : first) emit(i, 2);
    return;
  }
  for (size_t i = 0; i < s.size(); ++i) {
    if (shape == SampleShape::Points) {
      emit(i, 2);
      continue;
    }
    // B, A, C turns counter-clockwise in window space, A, B, C clockwise; the front
    // ones turn as glFrontFace says (SampleSet::front_face_cw).
    const bool ccw = (s.front_facing[i] != 0) != s.front_face_cw;
    emit(i, ccw ? 1 : 0);
    emit(i, ccw ? 0 : 1);
    emit(i, 2);
  }
}

size_t vertexCountOf(const SampleSet& s, SampleShape shape) {
  size_t n = 0;
  forEachVertex(s, shape, [&](size_t, int) { ++n; });
  return n;
}

void corner(const SampleSet& s, size_t i, int c, float* p) {
  const auto& src = c == 0 ? s.tri_a_obj : c == 1 ? s.tri_b_obj : s.pos_obj;
  for (int k = 0; k < 3; ++k) p[k] = src[k][i];
}

}  // namespace

namespace {
std::atomic<int> g_forced_shape{-1};  // -1: none, else int(SampleShape)
}  // namespace

void forceSampleShape(std::optional<SampleShape> shape) { g_forced_shape = shape ? int(*shape) : -1; }

SampleShape sampleShapeFor(const Scene& scene) {
  if (const int forced = g_forced_shape; forced >= 0) return SampleShape(forced);
  return scene.state.model.two_side ? SampleShape::Triangles : SampleShape::Points;
}

SampleShape sampleShapeFor(const Scene& scene, const SampleSet& samples) {
  return samples.point_size > 0 ? SampleShape::MeshPoints : sampleShapeFor(scene);
}

unsigned sampleDrawMode(SampleShape shape) { return shape == SampleShape::Triangles ? GL_TRIANGLES : GL_POINTS; }

SampleTriangles buildSampleTriangles(const SampleSet& s, bool zero_vertex_color, SampleShape shape) {
  SampleTriangles t;
  const size_t n = vertexCountOf(s, shape);
  t.position.resize(n * 3);
  t.normal.resize(n * 3);
  t.color.resize(n * 4);
  // A pass that needs black vertex colours sends float zeros: a signed integer 0 is not 0
  // under GL 2.1's conversion.
  const bool int_normals = s.normal_type != AttribType::Float && s.nrm_int[0].size() == s.size();
  const bool int_colors = !zero_vertex_color && s.color_type != AttribType::Float && s.color_int[0].size() == s.size();
  std::vector<int32_t> ni(int_normals ? n * 3 : 0), ci(int_colors ? n * 4 : 0);
  size_t v = 0;
  forEachVertex(s, shape, [&](size_t i, int c) {
    corner(s, i, c, &t.position[v * 3]);
    for (int k = 0; k < 3; ++k) t.normal[v * 3 + k] = s.nrm_obj[k][i];
    for (int k = 0; k < 4; ++k) t.color[v * 4 + k] = zero_vertex_color ? 0.0f : s.color[k][i];
    if (int_normals)
      for (int k = 0; k < 3; ++k) ni[v * 3 + k] = s.nrm_int[k][i];
    if (int_colors)
      for (int k = 0; k < 4; ++k) ci[v * 4 + k] = s.color_int[k][i];
    ++v;
  });
  if (int_normals) {
    t.normal_type = s.normal_type;
    t.normal_packed = packComponents(s.normal_type, ni);
  }
  if (int_colors) {
    t.color_type = s.color_type;
    t.color_packed = packComponents(s.color_type, ci);
  }
  return t;
}

std::vector<unsigned char> packComponents(AttribType t, const std::vector<int32_t>& values) {
  std::vector<unsigned char> out;
  auto put = [&](auto x) {
    const auto* p = reinterpret_cast<const unsigned char*>(&x);
    out.insert(out.end(), p, p + sizeof x);
  };
  for (int32_t c : values) {
    switch (t) {
      case AttribType::Byte: put(int8_t(c)); break;
      case AttribType::UnsignedByte: put(uint8_t(c)); break;
      case AttribType::Short: put(int16_t(c)); break;
      case AttribType::Int:
      case AttribType::Fixed: put(int32_t(c)); break;
      case AttribType::Float: put(float(c)); break;
    }
  }
  return out;
}

glm::dmat4 sampleDrawProjection(const Scene& scene, const SampleSet& samples) {
  return shiftedProjection(scene.clipFromEye, scene.width, scene.height, samples.drawShiftX(), samples.drawShiftY());
}

unsigned sampleFrontFace(const SampleSet& samples) { return samples.front_face_cw ? GL_CW : GL_CCW; }

std::vector<float> buildInterleavedSampleTriangles(const SampleSet& s, bool zero_vertex_color, SampleShape shape) {
  std::vector<float> out(vertexCountOf(s, shape) * kInterleavedStride);
  float* p = out.data();
  forEachVertex(s, shape, [&](size_t i, int c) {
    corner(s, i, c, p);
    for (int k = 0; k < 3; ++k) p[kInterleavedNormalOffset + k] = s.nrm_obj[k][i];
    for (int k = 0; k < 4; ++k) p[kInterleavedColorOffset + k] = zero_vertex_color ? 0.0f : s.color[k][i];
    p += kInterleavedStride;
  });
  return out;
}

void extractSamples(const float* rgba, size_t rgba_count, int width, int height,
                    const SampleSet& s, float* out) {
  if (width <= 0 || height <= 0 || rgba_count < size_t(width) * size_t(height) * 4)
    throw std::invalid_argument("readback of " + std::to_string(rgba_count) + " floats is smaller than " +
                                std::to_string(width) + "x" + std::to_string(height) + " RGBA");
  for (size_t i = 0; i < s.size(); ++i) {
    const int x = s.px[i], y = s.py[i];
    if (x < 0 || y < 0 || x >= width || y >= height)
      throw std::invalid_argument("sample " + std::to_string(i) + " at pixel (" + std::to_string(x) + ", " +
                                  std::to_string(y) + ") lies outside the " + std::to_string(width) + "x" +
                                  std::to_string(height) + " image");
    const float* px = rgba + (size_t(y) * size_t(width) + size_t(x)) * 4;
    for (int k = 0; k < 4; ++k) out[i * 4 + k] = px[k];
  }
}

std::vector<float> extractSamples(const std::vector<float>& rgba, int width, int height,
                                  const SampleSet& s) {
  std::vector<float> out(s.size() * 4);
  extractSamples(rgba.data(), rgba.size(), width, height, s, out.data());
  return out;
}

RenderOutput sampleOutputFrom(const IsolatedResult& r, size_t pass_count, size_t sample_count) {
  RenderOutput out;
  static_cast<RenderStats&>(out) = r;
  const size_t per_pass = sample_count * 4;
  out.passes.resize(pass_count);
  for (size_t k = 0; k < pass_count; ++k)
    out.passes[k].assign(r.data.begin() + std::ptrdiff_t(k * per_pass), r.data.begin() + std::ptrdiff_t((k + 1) * per_pass));
  return out;
}

}  // namespace glp::gl
