// Mesh mode: what users see. The GL evaluators draw the scene's REAL triangles
// (Backend::renderMesh): fixed function and glsl-vertex light per vertex and
// interpolate the colours (Gouraud), glsl-fragment lights every fragment with the
// interpolated position, normal and colour. The reference side:
//
//  * pixels: reference/raster.cpp at the pixel centres (x + 0.5, y + 0.5), where GL
//    rasterizes and interpolates: per covered pixel the nearest triangle and the
//    perspective-correct barycentrics, position, normal (interpolated direction with
//    the interpolated vertex-normal length) and colour.
//  * per-pixel reference ("ideal"): the double lighting equation at those samples —
//    what per-fragment lighting should give.
//  * Gouraud reference: every vertex lit in double (front and, when two-sided, back),
//    the colours interpolated at the pixel's barycentrics, perspective-correctly, as
//    GL's smooth shading does. The Sum follows GL's colour path: vertex clamp of the
//    primary and the secondary colour apart, interpolation, colour sum, fragment clamp.
//
// Each evaluator is JUDGED against the reference of its own kind (Gouraud for
// per-vertex, per-pixel for per-fragment) and the difference to the other is
// REPORTED: for a per-vertex evaluator that is the interpolation error users see.
// Coverage is counted apart: pixels covered by only one side.
//
// Tolerance of pixel i, term t, channel c (u = 2^-24):
//   Gouraud:   T_vertex[t][c]         the samples-mode tolerance (tolerance.hpp) derived at
//                                     the mesh's vertices: every lit vertex colour is within
//                                     it, and a convex combination cannot leave it
//            + R_i                    float interpolation: GL interpolates c/w and 1/w with
//                                     plane equations a0 + ax·x + ay·y solved in float and
//                                     evaluated from the window origin, then divides; each
//                                     plane is charged kInterpUnits·u of its magnitude
//                                     |a0| + |ax·x| + |ay·y| + Σ|f_k|·lever (the lever carries
//                                     the coefficients' own rounding to the pixel), the
//                                     division 2.5 ULP (the Sum: primary and secondary apart)
//            + Δ_i
//   per-pixel: F_i·T_pixel[t][c]      the samples-mode tolerance at the pixel samples, scaled
//                                     by F_i = 1 + ε_i / (kTransform + kNormRadial): the
//                                     model charges the lighting inputs 12u of error, and the
//                                     fragment stage's inputs carry ε_i more (the same plane
//                                     bound for the interpolated position, relative to the
//                                     eye distance, and normal, relative to its length)
//            + Δ_i
//   Δ_i = max(|r(+δx) − r|, |r(−δx) − r|) + max(|r(+δy) − r|, |r(−δy) − r|), the
//   reference of the same kind re-rasterized with the sample point moved by
//   δ = kPositionPx along each axis. Moving the three vertices by at most δ each changes
//   the barycentrics at a point, to first order, as moving the point by Σ b_k δ_k, so
//   by at most δ: Δ_i bounds it (L1 ≥ L2 norm of the gradient).
//
// Ambiguous pixels (counted apart, not judged):
//  * near an edge (kMeshNearEdge): a moved sample point leaves the coverage, lands on a
//    triangle of the other facing, or on a triangle sharing no vertex (same position,
//    normal and colour) with the pixel's own (silhouettes, creases, overlaps): the GL,
//    with its fill rules and snapped vertices, may legally show the other side there.
//  * the lighting steps of tolerance.hpp (n·VP = 0, the cone edge, ill-conditioned
//    geometry): per-pixel at the pixel's sample; Gouraud where any of the triangle's
//    vertices is ambiguous.
// A coverage difference is "unexplained" when the pixel's coverage does not change under
// the moved sample points; unexplained differences fail the evaluator's coverage.
#pragma once
#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>
#include "core/backend.hpp"
#include "judge/compare.hpp"
#include "reference/evaluate_samples.hpp"
#include "judge/tolerance.hpp"

namespace glp {

namespace mesh_tolerance_constants {
/// Window-space uncertainty of the point GL evaluates a pixel at, in pixels. llvmpipe
/// snaps vertices to 1/256 px (8 sub-pixel bits; rounding moves each coordinate by
/// ≤ 1/512, ≤ √2/512 ≈ 0.0028 px in all) and the float transform moves them by about
/// 5u·|window coordinate| ≈ 3e-4 px at 1024 px; 1/256 px bounds both.
inline constexpr double kPositionPx = 1.0 / 256;
/// Float plane-equation interpolation, charged in u of the plane's magnitude: the
/// evaluation a0 + ax·x + ay·y (2 products, 2 sums: 4u), the products f_k/w_k (1u), the
/// coefficients (differences, 2 products, a difference, the division: ≤ 3u at the lever).
inline constexpr double kInterpUnits = 8;
/// Unexplained coverage differences allowed, as a fraction of the reference's covered
/// pixels (0: every one fails).
inline constexpr double kMaxUnexplainedCoverage = 0;
}  // namespace mesh_tolerance_constants

/// Mesh-mode ambiguity bit (beside tolerance.hpp's AmbiguityBits, distinct from all of
/// them): near an edge. Set on a term only where the term's value varies over the mesh:
/// a term with one value everywhere (emission without colour material, the scene
/// ambient, a directional light's ambient) is decided whichever triangle GL shows.
inline constexpr uint8_t kMeshNearEdge = 64;
static_assert((kMeshNearEdge & (kNearSpecularStep | kNearSpotCutoff | kIllConditioned | kFloatRange | kFloatUnderflow)) == 0,
              "the mesh-mode bit must not alias a lighting ambiguity bit");

/// The reference side of mesh mode (see the file comment). Sample-indexed arrays
/// follow `pixels` order.
struct MeshReference {
  int width = 0, height = 0;
  SampleSet pixels;                           // raster at the pixel centres
  std::vector<int32_t> sample_of_pixel;       // width*height: index into pixels, or -1
  std::vector<TermId> terms;                  // activeTerms: ..., Sum last
  ref::SampleEvaluation<double> per_pixel;    // the double reference at `pixels`
  std::vector<std::vector<double>> gouraud;   // [term][4*sample]
  CaseTolerance pixel_tolerance;              // samples-mode tolerances at `pixels`
  CaseTolerance vertex_tolerance;             // ... at the lit vertices
  std::vector<std::vector<float>> tol_per_pixel, tol_gouraud;   // [term][4*sample], total
  std::vector<std::vector<float>> shift_per_pixel, shift_gouraud;  // [term][4*sample]: Δ_i
  std::vector<std::vector<float>> rounding_gouraud;  // [term][4*sample]: R_i
  std::vector<float> per_fragment_factor;            // [sample]: F_i
  std::vector<std::vector<uint8_t>> amb_per_pixel, amb_gouraud;    // [term][sample]: 0 = judged
  std::vector<uint8_t> near_edge;             // [sample]
  std::vector<uint8_t> coverage_ambiguous;    // width*height: coverage changes under the moves
  size_t vertices = 0, triangles = 0;         // mesh size
  size_t lit_vertices = 0;                    // vertex evaluations (×2 when two-sided)
  double reference_ms = 0;                    // building all of it
};

/// Builds the mesh-mode reference of `scene` (five rasterizations: the pixel centres
/// and the four moved sample points). A mesh out of view gives empty `pixels`.
MeshReference buildMeshReference(const Scene& scene);

/// Error statistics over the judged pixels against one reference.
struct MeshErrorStats {
  double max_abs = 0, rms = 0;   // over judged pixels and the term's channels
  size_t counted = 0;            // pixel×channel values that took part
  size_t over = 0;               // |err| > tolerance (judged kind only)
  size_t nan_count = 0, inf_count = 0;  // where the reference is finite
  double max_ratio = 0;          // max |err| / tolerance (judged kind only)
  // the largest error (or the first NaN/Inf):
  bool worst_valid = false;
  int worst_x = -1, worst_y = -1, worst_channel = -1;
  double worst_value = 0, worst_reference = 0, worst_tolerance = 0;
};

/// One term × one evaluator in mesh mode.
struct MeshTermComparison {
  TermId term;
  Status status = Outcome::Pass;
  std::string reason;
  int channel_count = 3;          // 3 for terms, 4 (RGBA) for the Sum
  size_t judged = 0;              // pixels covered by both and not ambiguous
  size_t ambiguous_edge = 0;      // covered by both, near an edge
  size_t ambiguous_lighting = 0;  // covered by both, near a lighting step (not near an edge)
  MeshErrorStats judged_error;    // against the reference of the evaluator's kind
  MeshErrorStats other_error;     // against the other reference (reported, not judged)
  double tolerance_lighting = 0;  // largest lighting + rounding part (tolerance − Δ_i) over judged pixels
  double tolerance_shift_max = 0; // largest Δ_i over judged pixels
  double tolerance_max = 0;       // largest total tolerance over judged pixels
};

/// One evaluator in mesh mode.
struct MeshComparison {
  std::string backend, description, renderer, version;
  Status status = Outcome::Pass;   // fail if any term or the coverage fails
  std::string reason;             // why fail / skip / n/a at the evaluator level
  bool per_fragment = false;      // judged against per-pixel (else Gouraud)
  std::string judged_against;     // "gouraud" | "per_pixel"
  // Coverage (pixels):
  size_t ref_covered = 0, gl_covered = 0, both = 0, only_gl = 0, only_ref = 0;
  size_t unexplained = 0;         // of only_gl + only_ref: not near an edge
  double mismatch_fraction = 0;   // (only_gl + only_ref) / ref_covered
  Status coverage_status = Outcome::Pass;
  double setup_ms = 0, render_ms = 0, readback_ms = 0;
  std::vector<MeshTermComparison> terms;  // MeshReference::terms order (empty unless rendered)
};

/// Gouraud reference against the per-pixel reference for one term: the interpolation
/// error of a correct per-vertex implementation (over covered pixels not near an edge).
struct MeshInterpolationError {
  TermId term;
  double max_abs = 0, rms = 0;
  size_t counted = 0;
  int worst_x = -1, worst_y = -1;
};

/// One scene in mesh mode.
struct MeshCaseResult {
  std::string scene_name, scene_path;
  int width = 0, height = 0;
  size_t pixels = 0, vertices = 0, triangles = 0, near_edge = 0;
  double reference_ms = 0;
  std::vector<MeshInterpolationError> interpolation;  // per term
  std::vector<MeshComparison> evaluators;             // in backends order
};

/// Compares one mesh render with `ref`. A render with the wrong number or size of
/// passes or coverage fails every term, with the reason.
MeshComparison compareMesh(const MeshReference& ref, const MeshRenderOutput& out,
                           const std::string& backend_id);

/// The Gouraud-vs-per-pixel error of the reference itself, per term.
std::vector<MeshInterpolationError> referenceInterpolationError(const MeshReference& ref);

/// Raw data for tests and tools.
struct MeshCheckData {
  MeshReference reference;
  std::vector<std::pair<std::string, MeshRenderOutput>> outputs;  // evaluator id -> output
};

/// Checks `scene` in mesh mode against `backends` (in order), each through
/// attemptRender (judge/evaluate.hpp): n/a when the backend cannot express the scene,
/// skip when unavailable or without a mesh mode, fail / crash / timeout when rendering
/// throws BackendError. Never prints.
MeshCaseResult checkSceneMesh(const Scene& scene, const std::vector<Backend*>& backends,
                              MeshCheckData* data = nullptr);

/// "fail" if any evaluator fails, else "pass" if any passes, else "skip".
Outcome meshOverallOutcome(const std::vector<MeshCaseResult>& cases);
std::string meshOverallStatusName(const std::vector<MeshCaseResult>& cases);

/// One paragraph: how mesh mode derives its tolerances and ambiguity.
std::string meshToleranceModelSummary();

}  // namespace glp
