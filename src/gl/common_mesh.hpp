// Mesh mode geometry and render target shared by the GL evaluators (fixed function
// and GLSL): the scene's real triangles as vertex arrays plus indices, and a float
// framebuffer object with a depth buffer whose readback gives the coverage.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>
#include "core/backend.hpp"
#include "gl/common_isolate.hpp"
#include "gl/gl_api.hpp"
#include "reference/mesh.hpp"

namespace glp::gl {

/// The mesh as separate arrays, one entry per mesh vertex, and 3 indices per triangle.
/// A mesh without normals gets (0,0,0) and one without colours (1,1,1,1), as
/// reference/raster.cpp assumes.
struct MeshArrays {
  std::vector<float> position;     // 3 floats per vertex (object space)
  std::vector<float> normal;       // 3 floats per vertex (object space)
  std::vector<float> color;        // 4 floats per vertex (RGBA)
  std::vector<uint32_t> indices;   // 3 per triangle, Mesh::triangles order
  size_t vertexCount() const { return position.size() / 3; }
};

/// `zero_vertex_color` gives every vertex colour (0,0,0,0) (Pass::zero_vertex_color).
MeshArrays buildMeshArrays(const Mesh& mesh, bool zero_vertex_color);

/// The same vertices interleaved, kInterleavedStride floats per vertex (common_draw.hpp).
std::vector<float> interleave(const MeshArrays& arrays);

/// A width x height framebuffer object with an RGBA32F colour renderbuffer and a
/// DEPTH_COMPONENT32F depth renderbuffer, bound as draw and read framebuffer with the
/// viewport covering it. Unbinds and deletes on destruction. Throws
/// BackendUnavailable (backend `backend`) when it cannot be completed.
class MeshFramebuffer {
 public:
  MeshFramebuffer(const Api& g, int width, int height, const std::string& backend);
  ~MeshFramebuffer();
  MeshFramebuffer(const MeshFramebuffer&) = delete;
  MeshFramebuffer& operator=(const MeshFramebuffer&) = delete;
  /// Reads width*height RGBA floats (row 0 = bottom) into `rgba`.
  void readColor(float* rgba) const;
  /// Reads the depth buffer and writes 1 where it is below the clear value 1 (a
  /// fragment was drawn there), else 0: width*height floats.
  void readCoverage(float* coverage) const;

 private:
  const Api& g_;
  int width_, height_;
  GLuint fbo_ = 0, color_ = 0, depth_ = 0;
  GLint previous_fbo_ = 0;
};

/// Unpacks an isolated mesh render: `pass_count` RGBA images of width x height, then
/// width*height coverage floats (readCoverage).
MeshRenderOutput meshOutputFrom(const IsolatedResult& r, size_t pass_count, int width, int height,
                                bool per_fragment);

}  // namespace glp::gl
