#include "gl/common_mesh.hpp"

#include <cstdio>
#include <string>

#include "gl/common_context.hpp"
#include "gl/common_draw.hpp"
#include "core/errors.hpp"

namespace glp::gl {

namespace {
constexpr GLenum kDepth32f = 0x8CAC;  // GL_DEPTH_COMPONENT32F
}

MeshArrays buildMeshArrays(const Mesh& mesh, bool zero_vertex_color) {
  MeshArrays a;
  const size_t n = mesh.positions.size();
  const bool has_normals = mesh.normals.size() == n;
  const bool has_colors = mesh.colors.size() == n;
  a.position.resize(n * 3);
  a.normal.assign(n * 3, 0.0f);
  a.color.assign(n * 4, zero_vertex_color ? 0.0f : 1.0f);
  for (size_t v = 0; v < n; ++v) {
    for (int k = 0; k < 3; ++k) a.position[v * 3 + k] = mesh.positions[v][k];
    if (has_normals)
      for (int k = 0; k < 3; ++k) a.normal[v * 3 + k] = mesh.normals[v][k];
    if (has_colors && !zero_vertex_color)
      for (int k = 0; k < 4; ++k) a.color[v * 4 + k] = mesh.colors[v][k];
  }
  a.indices.reserve(mesh.triangles.size() * 3);
  for (const glm::uvec3& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) a.indices.push_back(t[k]);
  return a;
}

std::vector<float> interleave(const MeshArrays& a) {
  const size_t n = a.vertexCount();
  std::vector<float> out(n * kInterleavedStride);
  for (size_t v = 0; v < n; ++v) {
    float* p = &out[v * kInterleavedStride];
    for (int k = 0; k < 3; ++k) p[k] = a.position[v * 3 + k];
    for (int k = 0; k < 3; ++k) p[kInterleavedNormalOffset + k] = a.normal[v * 3 + k];
    for (int k = 0; k < 4; ++k) p[kInterleavedColorOffset + k] = a.color[v * 4 + k];
  }
  return out;
}

MeshFramebuffer::MeshFramebuffer(const Api& g, int width, int height, const std::string& backend)
    : g_(g), width_(width), height_(height) {
  g.GetIntegerv(GL_FRAMEBUFFER_BINDING, &previous_fbo_);
  g.GenFramebuffers(1, &fbo_);
  g.GenRenderbuffers(1, &color_);
  g.GenRenderbuffers(1, &depth_);
  g.BindRenderbuffer(GL_RENDERBUFFER, color_);
  g.RenderbufferStorage(GL_RENDERBUFFER, kRgba32f, width, height);
  g.BindRenderbuffer(GL_RENDERBUFFER, depth_);
  g.RenderbufferStorage(GL_RENDERBUFFER, kDepth32f, width, height);
  g.BindFramebuffer(GL_FRAMEBUFFER, fbo_);
  g.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_);
  g.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_);
  const GLenum status = g.CheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    throw BackendUnavailable(backend, "mesh mode RGBA32F + DEPTH32F framebuffer incomplete: status " + enumHex(status));
  }
  const GLenum draw = GL_COLOR_ATTACHMENT0;
  g.DrawBuffers(1, &draw);
  g.ReadBuffer(GL_COLOR_ATTACHMENT0);
  g.Viewport(0, 0, width, height);
  if (const GLenum e = g.GetError(); e != GL_NO_ERROR)
    throw BackendUnavailable(backend, "mesh mode framebuffer setup: " + errorName(e));
}

MeshFramebuffer::~MeshFramebuffer() {
  g_.BindFramebuffer(GL_FRAMEBUFFER, GLuint(previous_fbo_));
  g_.DeleteFramebuffers(1, &fbo_);
  g_.DeleteRenderbuffers(1, &color_);
  g_.DeleteRenderbuffers(1, &depth_);
}

void MeshFramebuffer::readColor(float* rgba) const {
  g_.ReadPixels(0, 0, width_, height_, GL_RGBA, GL_FLOAT, rgba);
}

void MeshFramebuffer::readCoverage(float* coverage) const {
  g_.ReadPixels(0, 0, width_, height_, GL_DEPTH_COMPONENT, GL_FLOAT, coverage);
  const size_t n = size_t(width_) * size_t(height_);
  for (size_t i = 0; i < n; ++i) coverage[i] = coverage[i] < 1.0f ? 1.0f : 0.0f;
}

MeshRenderOutput meshOutputFrom(const IsolatedResult& r, size_t pass_count, int width, int height,
                                bool per_fragment) {
  const size_t npx = size_t(width) * size_t(height);
  MeshRenderOutput out;
  out.width = width;
  out.height = height;
  out.per_fragment = per_fragment;
  out.passes.resize(pass_count);
  for (size_t k = 0; k < pass_count; ++k)
    out.passes[k].assign(r.data.begin() + std::ptrdiff_t(k * npx * 4),
                         r.data.begin() + std::ptrdiff_t((k + 1) * npx * 4));
  out.coverage.resize(npx);
  const float* cov = r.data.data() + pass_count * npx * 4;
  for (size_t i = 0; i < npx; ++i) out.coverage[i] = cov[i] != 0.0f ? 1 : 0;
  static_cast<RenderStats&>(out) = r;
  return out;
}

}  // namespace glp::gl
