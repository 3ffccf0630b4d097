// The OpenGL ES 1.1 16.16 fixed-point values (GLfixed) the fixed-point evaluators
// (ff-gles1-fixed-*) hand GL, and the rule that makes them from the scene's floats
// (docs/gles1.md, "The fixed-point rule"):
//
//   k  = round-to-nearest(v · 65536), a tie away from zero, then clamped to the GLfixed
//        range [−2^31, 2^31 − 1];
//   v' = fl(k / 65536): the value the reference lights for the fixed evaluator. For
//        |v| < 256 (|k| < 2^24) that is k / 65536 exactly; above, it is the float nearest
//        to it, which is what a float implementation holds after converting the GLfixed
//        (Mesa: (GLfloat) k / 65536.0f, the same float).
//
// v' is a multiple of 2^-16, so converting it again gives k' = v' · 65536 exactly and
// fl(k' / 65536) = v': the rule is idempotent, and a scene converted once (the
// reference's inputs) is sent to GL as the same GLfixed values as the original.
//
// A value whose k falls outside the GLfixed range (v ≥ 32768 − 2^-17, or v < −32768 − 2^-17)
// cannot be sent: the fixed evaluators are n/a on such a scene, naming the value
// (fixedRangeProblem). The clamp of toFixed() is the saturation a caller gets anyway.
#pragma once
#include <cstdint>
#include <optional>
#include <string>

#include "core/scene.hpp"
#include "reference/samples.hpp"

namespace glp::gl {

/// One unit of the last place of a GLfixed: 2^-16.
inline constexpr double kFixedOne = 65536.0;

/// Whether round(v · 65536) lies in the GLfixed range (a NaN does not).
bool fitsFixed(double v);
/// round-to-nearest(v · 65536), a tie away from zero, clamped to [−2^31, 2^31 − 1]; a NaN gives 0.
int32_t toFixed(double v);
/// fl(k / 65536): the float GL lights for the GLfixed k, as a double.
double fromFixed(int32_t k);
/// fromFixed(toFixed(v)).
double throughFixed(double v);

/// The first scene value (light, material, light model, matrix entry; then, with `samples`,
/// a vertex position, normal or colour) outside the GLfixed range, as
/// "light 0 GL_POSITION x = 1e+06 (|v| ≥ 32768 has no 16.16 value)"; nullopt when every value fits.
std::optional<std::string> fixedRangeProblem(const Scene& scene, const SampleSet* samples = nullptr);

/// Replaces every value the fixed evaluators send as GLfixed by throughFixed(value): the lights,
/// the materials, the light model's ambient, the three matrices (projection, light-time and
/// draw-time modelview), and the samples' positions, triangle corners, normals and colours.
/// The mesh is left alone (samples mode draws the samples, not the mesh).
void convertToFixed(Scene& scene, SampleSet& samples);
void convertToFixed(LightingState& state);

}  // namespace glp::gl
