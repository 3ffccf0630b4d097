// Aligned lighting samples: one per covered pixel, shared by every evaluator.
//
// The reference rasterizer intersects the ray through window point
// (x + 0.75, y + 0.75) of pixel (x, y) with the nearest mesh triangle and
// interpolates object-space position, normal and colour there (perspective-correct
// barycentrics = exact ray/triangle intersection). The GL evaluators draw, for each
// sample, a tiny flat-shaded triangle whose provoking (last) vertex IS the sample and
// whose other two corners lie at window offsets (0.75,0.10) and (0.10,0.75) of the
// pixel at the same depth, so the pixel centre (x+0.5, y+0.5) lies strictly inside
// and no other pixel centre does. The triangle is wound counter-clockwise in window
// space when the source triangle faces front, clockwise otherwise, so two-sided
// lighting picks the same face in every evaluator. Every evaluator therefore lights
// exactly the same float inputs; the measured error is lighting error only.
#pragma once
#include <array>
#include <cstdint>
#include <vector>
#include <glm/glm.hpp>
#include "reference/mesh.hpp"
#include "reference/vertex_input.hpp"

namespace glp {

/// Sample window offset inside the pixel, and the tiny triangle's other corners.
inline constexpr float kSampleOffset = 0.75f;
inline constexpr float kCornerNear = 0.10f;
/// Mesh mode samples the pixel centre, where GL rasterizes and interpolates.
inline constexpr double kPixelCentre = 0.5;

/// Structure of arrays (vectorizable). All vectors have size().
struct SampleSet {
  int width = 0, height = 0;
  std::vector<int32_t> px, py;                 // pixel of the sample
  std::array<std::vector<float>, 3> pos_obj;   // object-space position (w = 1)
  std::array<std::vector<float>, 3> nrm_obj;   // object-space normal (glNormal)
  std::array<std::vector<float>, 4> color;     // glColor (per-vertex colour)
  std::vector<uint8_t> front_facing;           // the source triangle faces front (under glFrontFace)
  std::array<std::vector<float>, 3> tri_a_obj; // object-space corner at window offset (0, -0.65) from the sample
  std::array<std::vector<float>, 3> tri_b_obj; // object-space corner at window offset (-0.65, 0) from the sample
  /// The integers GL receives when the scene gives normals / colours in an integer type
  /// (LightingState::normal_type / color_type; empty for float). nrm_obj / color then
  /// hold their GL 2.1 conversions (reference/vertex_input.hpp), rounded to float.
  std::array<std::vector<int32_t>, 3> nrm_int;
  std::array<std::vector<int32_t>, 4> color_int;
  AttribType normal_type = AttribType::Float, color_type = AttribType::Float;
  /// glFrontFace(GL_CW) was in force: front_facing[i] is then set for samples whose
  /// triangle turns clockwise in window space, and the tiny triangles keep that turn.
  bool front_face_cw = false;
  /// > 0: the samples are the pixels that the points of a points mesh cover
  /// (rasterizePoints): `triangle` then holds the index of each sample's point and the GL
  /// evaluators draw the points themselves, this size, in index order.
  int point_size = 0;
  // Where the sample came from (mesh mode: the Gouraud reference and the edge tests):
  std::vector<uint32_t> triangle;              // index into Mesh::triangles
  std::array<std::vector<double>, 3> bary;     // perspective-correct barycentrics of its corners
  /// Window offset of the sample point inside its pixel: (kSampleOffset, kSampleOffset)
  /// for the aligned samples by default, (kPixelCentre, kPixelCentre) for the scene's
  /// "sample_at": "center" and for mesh mode. The GL evaluators draw the samples with the
  /// projection moved by drawShift() in window space (lighting, done in eye space, never
  /// sees it), so that every sample lands at +kSampleOffset inside its pixel and its tiny
  /// triangle at the corners above.
  double offset_x = kSampleOffset, offset_y = kSampleOffset;
  double drawShiftX() const { return kSampleOffset - offset_x; }
  double drawShiftY() const { return kSampleOffset - offset_y; }
  size_t size() const { return px.size(); }
  void resize(size_t n);
  /// The set of the one sample `i`, every per-sample field and every set-wide one (the
  /// image, the offsets, the input types and their integers, glFrontFace, the point
  /// size) copied: what an evaluator renders to show that sample alone.
  SampleSet cutOut(size_t i) const;
};

/// Rasterizes `mesh` (depth-tested, no culling) into one sample per covered pixel,
/// GL viewport convention (0,0) = lower-left, window x = (ndc_x + 1) * width / 2.
SampleSet rasterizeSamples(const Mesh& mesh, const glm::dmat4& eyeFromObject,
                           const glm::dmat4& clipFromEye, int width, int height);

/// Same, with the sample point of pixel (x, y) at window (x + offset_x, y + offset_y)
/// (mesh mode: the pixel centre, and points a fraction of a pixel away from it).
/// Coverage is inclusive (a point exactly on an edge counts for every triangle
/// sharing it; the nearest depth wins), unlike GL's fill rules.
/// `front_face_cw`: glFrontFace(GL_CW), clockwise triangles face front.
SampleSet rasterizeSamplesAt(const Mesh& mesh, const glm::dmat4& eyeFromObject,
                             const glm::dmat4& clipFromEye, int width, int height,
                             double offset_x, double offset_y, bool front_face_cw = false);

/// The pixels the vertices of `mesh` cover when drawn as non-antialiased GL_POINTS of
/// `size` pixels in vertex order without depth test (GL 2.1 §3.4: the size's square,
/// centred on the pixel holding the point for odd sizes, on the nearest pixel corner for
/// even ones; a later point overwrites an earlier one): one sample per covered pixel, lit
/// with its point's vertex, always front facing (§2.14.1: points take the front colour).
/// Points that GL could clip, or place one pixel over, for a float rounding (within 1e-3 px
/// of a rounding boundary, or near the clip volume's faces) are left out, drawn by nobody.
SampleSet rasterizePoints(const Mesh& mesh, const glm::dmat4& eyeFromObject, const glm::dmat4& clipFromEye,
                          int width, int height, int size);

/// `clipFromEye` moved by (dx, dy) pixels in window space for a width x height viewport:
/// the projection the GL evaluators draw samples with (SampleSet::drawShiftX/Y).
glm::dmat4 shiftedProjection(const glm::dmat4& clipFromEye, int width, int height, double dx, double dy);

}  // namespace glp
