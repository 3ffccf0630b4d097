// Geometry and readback shared by the GL evaluators (fixed function and GLSL).
//
// Each sample becomes one tiny triangle (see samples.hpp): corner A (tri_a_obj,
// window offset (0.75,0.10)), corner B (tri_b_obj, offset (0.10,0.75)) and the
// sample itself C LAST, so that it is the provoking vertex of a flat-shaded
// triangle (GL_LAST_VERTEX_CONVENTION, the default). In window space A→B→C turns
// clockwise, so a front-facing sample is emitted B, A, C (counter-clockwise) and a
// back-facing one A, B, C (clockwise). All three vertices carry the sample's own
// normal and colour, so whichever vertex a driver lights, it lights the sample.
//
// Where the face does not matter (one-sided lighting: every sample is lit with the front
// material whichever way it faces), a sample is drawn as one GL_POINT of size 1 at the
// sample itself instead: it covers exactly the sample's pixel (the sample sits at
// +0.75 px, inside the pixel, so the point's square holds that pixel's centre and no
// other), and one vertex is lit instead of three. The lit value is the same vertex's
// either way (tests/unit/gl: TrianglesAndPoints).
#pragma once
#include <cstddef>
#include <optional>
#include <vector>
#include "core/backend.hpp"
#include "core/scene.hpp"
#include "gl/common_isolate.hpp"
#include "reference/samples.hpp"

namespace glp::gl {

/// How the samples are drawn: a tiny triangle each, or a point each; or, for a points
/// mesh (SampleSet::point_size), its points themselves, each once, in index order, of the
/// mesh's point size.
enum class SampleShape { Triangles, Points, MeshPoints };

/// Points where the lighting does not depend on the face (two-sided lighting off),
/// triangles where it does.
SampleShape sampleShapeFor(const Scene& scene);
/// Same, MeshPoints for the samples of a points mesh.
SampleShape sampleShapeFor(const Scene& scene, const SampleSet& samples);

/// Draws the samples as `shape` whatever the scene (nullopt: sampleShapeFor's choice
/// again). Process-wide, read in the rendering child: set it before the renders (for the
/// tests that compare the two shapes).
void forceSampleShape(std::optional<SampleShape> shape);

/// GL_TRIANGLES or GL_POINTS.
unsigned sampleDrawMode(SampleShape shape);

/// Separate arrays, 3 vertices per sample (1 for Points), in SampleSet order.
struct SampleTriangles {
  std::vector<float> position;  // 3 floats per vertex (object space)
  std::vector<float> normal;    // 3 floats per vertex (object space)
  std::vector<float> color;     // 4 floats per vertex (RGBA)
  /// Normals and colours as GL receives them when the scene gives them in an integer
  /// type (SampleSet::nrm_int / color_int): packed in that type, tightly; `normal` /
  /// `color` still hold the floats (their conversions).
  AttribType normal_type = AttribType::Float, color_type = AttribType::Float;
  std::vector<unsigned char> normal_packed, color_packed;
  size_t vertexCount() const { return position.size() / 3; }
  /// The type to give glNormalPointer / glColorPointer (or glVertexAttribPointer).
  unsigned normalGlType() const { return attribTypeGlEnum(normal_type); }
  unsigned colorGlType() const { return attribTypeGlEnum(color_type); }
};

/// `values` (integers of type t) packed as GL reads an array of t: 1, 2 or 4 bytes each,
/// native byte order.
std::vector<unsigned char> packComponents(AttribType t, const std::vector<int32_t>& values);

/// The projection the samples are drawn with: the scene's, moved so that each sample lies
/// at +0.75 inside its pixel (SampleSet::drawShiftX/Y; the scene's own for the default
/// sample offset).
glm::dmat4 sampleDrawProjection(const Scene& scene, const SampleSet& samples);

/// glFrontFace's argument for the samples (GL_CW or GL_CCW).
unsigned sampleFrontFace(const SampleSet& samples);

/// Builds the tiny triangles; `zero_vertex_color` gives every vertex colour
/// (0,0,0,0) (Pass::zero_vertex_color).
SampleTriangles buildSampleTriangles(const SampleSet& samples, bool zero_vertex_color,
                                     SampleShape shape = SampleShape::Triangles);

/// Floats per vertex in the interleaved layout: position(3) normal(3) colour(4).
inline constexpr size_t kInterleavedStride = 10;
inline constexpr size_t kInterleavedNormalOffset = 3;
inline constexpr size_t kInterleavedColorOffset = 6;

/// Same vertices interleaved, kInterleavedStride floats per vertex.
std::vector<float> buildInterleavedSampleTriangles(const SampleSet& samples, bool zero_vertex_color,
                                                   SampleShape shape = SampleShape::Triangles);

/// Picks the RGBA at each sample's pixel (px, py) out of a width x height GL_RGBA
/// GL_FLOAT readback (row 0 = bottom). Returns 4 floats per sample, in SampleSet
/// order. Throws std::invalid_argument when a sample lies outside the image or
/// `rgba` is smaller than width*height*4.
std::vector<float> extractSamples(const std::vector<float>& rgba, int width, int height,
                                  const SampleSet& samples);
/// Same, writing into `out` (4 * samples.size() floats).
void extractSamples(const float* rgba, size_t rgba_count, int width, int height,
                    const SampleSet& samples, float* out);

/// Unpacks an isolated samples render: `pass_count` blocks of 4 * `sample_count`
/// floats, and the render's stats.
RenderOutput sampleOutputFrom(const IsolatedResult& r, size_t pass_count, size_t sample_count);

}  // namespace glp::gl
