// The project's GLSL reimplementation of GL 2.1 §2.14.1 fixed-function lighting.
//
// A program is generated from a scene's lighting STATE (like Mesa's ffvertex_prog.c):
// disabled lights and features produce no code at all, terms whose inputs are zero
// in the state (ref::makePlan's has_* flags) are omitted, and the remaining choices
// (local/infinite viewer, Phong/Blinn, spot, attenuation, two-sided, colour material,
// separate specular, normalize/rescale) are specialised. Values (colours, eye-space
// light positions, matrices) are uniforms, so the per-term passes of makePasses(),
// which differ from the scene state only in zeroed colours, reuse one program and
// change only uniform values. The lighting functions are the twins in lighting.glsl.
#pragma once
#include <array>
#include <string>
#include <vector>
#include "reference/gl_state.hpp"

namespace glp {

/// Planted bug classes, for tests that check the checker. Each changes exactly the
/// one thing its name says, and only where the state exercises it.
enum class GlslBug {
  None,
  SpecularWithoutFacingTest,  // specular even when n·VP <= 0 (f_i dropped)
  AttenuationOffAmbient,      // the light's ambient term is not attenuated
  SpotIgnoredOnDirectional,   // spot factor forced to 1 for directional lights
  BackFaceFrontNormal,        // back faces keep +n (still the back material)
  RescaleAsNormalize,         // GL_RESCALE_NORMAL implemented as GL_NORMALIZE
  HalfVectorWrongViewer,      // local viewer when the state says infinite, and vice versa
  UnguardedPow,               // pow(x, s) without the x^0 = 1 guard (GLSL's pow(0, 0) is undefined;
                              // llvmpipe gives 0): glsl/lighting_bugs.glsl
  DiffuseHalfPercentHigh,     // every diffuse term scaled by 1.005: a 0.5 % error that the strict and
                              // spec tolerance profiles catch and piglit's 0.01 does not
                              // (docs/tolerance-profiles.md)
};

/// "none", "specular-without-facing-test", "attenuation-off-ambient", ...
std::string glslBugName(GlslBug bug);

struct GlslOptions {
  /// PerVertex: lights in the vertex shader, flat colour to the fragment shader (the
  /// parity target: GL lights per vertex). PerFragment: flat eye position, normal and
  /// colour go to the fragment shader, which lights.
  enum class Stage { PerVertex, PerFragment } stage = Stage::PerVertex;
  GlslBug bug = GlslBug::None;
  /// Flat (samples mode: every vertex of a tiny triangle carries the sample, flat
  /// varyings as described above) or Smooth (mesh mode: the real triangles).
  /// Smooth PerVertex interpolates the lit colours perspective-correctly (Gouraud),
  /// the primary and, with separate specular, the secondary colour apart, summed and
  /// clamped in the fragment stage as GL's colour sum is. Smooth PerFragment
  /// interpolates the object-space position, normal and colour; the fragment stage
  /// rebuilds the normal with the interpolated direction and the interpolated vertex
  /// normal length (as reference/raster.cpp does), transforms both to eye space and
  /// lights.
  enum class Interpolation { Flat, Smooth } interpolation = Interpolation::Flat;
  /// The robust variant (glsl/lighting_robust.glsl overrides some twins of
  /// lighting.glsl): scaled norms (no overflow of |v|^2 above ~1.8e19, no flush below
  /// ~1e-19), a zero vector normalizes to zero instead of NaN, pow guarded (x^0 = 1,
  /// 0^e = 0). Used by `glparity stability` to show what robustness repairs and costs.
  bool robust = false;
  /// The uber-shader variant (`glparity timing`, `sweep`'s fastest GLSL): one program
  /// for every state, with every feature behind a uniform (directional or positional,
  /// attenuation, spot, local viewer, Phong or Blinn, two-sided lighting, colour
  /// material per face and property, separate specular, GL_NORMALIZE and
  /// GL_RESCALE_NORMAL), against the specialized program that leaves out what the state
  /// does not use. The lights a pass needs (enabled, some colour non-zero) are packed
  /// into the uniform array u_L[0 .. u_nlights-1] and lit in a loop of that many
  /// iterations, and the back face is shaded in a loop of int(u_two_side) iterations:
  /// llvmpipe runs both sides of an if under a mask, a loop only as often as it turns,
  /// so a term pass lights one light, not eight. Samples mode only
  /// (Interpolation::Flat); planted bugs do not apply.
  bool uber = false;
};

/// A uniform the generated program declares.
struct GlslUniform {
  enum class Type { Bool, Int, Float, Vec3, Vec4, Mat3, Mat4 };
  std::string name;
  Type type = Type::Float;
};

/// A uniform's value for one pass (column-major for matrices; `value.size()` is
/// 1, 1, 1, 3, 4, 9 or 16 by type; Bool is 0 or 1, Int a small whole number).
struct GlslUniformValue {
  std::string name;
  GlslUniform::Type type = GlslUniform::Type::Float;
  std::vector<float> value;
};

/// Vertex attribute locations the program expects (bound before linking).
inline constexpr unsigned kGlslPositionLocation = 0;  // vec3 in_position_obj
inline constexpr unsigned kGlslNormalLocation = 1;    // vec3 in_normal_obj
inline constexpr unsigned kGlslColorLocation = 2;     // vec4 in_color (only with colour material)

struct GlslProgramSource {
  std::string vertex, fragment;  // #version 330 core; fragment output "out_color" at 0
  std::string key;               // GlslStateKey::text(): same key = same sources
  std::vector<GlslUniform> uniforms;  // every uniform declared, in declaration order
  bool uses_color = false;       // declares in_color (colour material tracks a property)
};

/// Everything the generator reads to write a program, and nothing else: the options and
/// the choices the state makes (which lights and terms exist, directional or attenuated,
/// spot or not, viewer, specular model, two-sided, colour material, normal rescaling).
/// Colours, positions and matrices are uniforms and not in it. The key is computed
/// from the state before any source exists, as Mesa's ffvertex_prog.c builds its
/// state_key before it looks up or generates a program: the evaluators look their
/// programs up by key() and generate only on a miss, and two states with the same key
/// get the same program because the generator sees nothing but the key.
struct GlslStateKey {
  struct Light {
    int index = 0;
    bool attenuated = false;  // positional and k != (1, 0, 0)
    bool spot = false;        // a spot factor is computed (cutoff below 180)
    bool ambient = false, diffuse = false, specular = false;  // the terms that exist
    bool operator==(const Light&) const = default;
  };
  /// Which material properties follow the vertex colour, kept only where a term reads
  /// them (so states that differ in an unread property share a key).
  struct Face {
    bool ambient = false, diffuse = false, specular = false, emission = false;
    bool operator==(const Face&) const = default;
  };
  GlslOptions::Stage stage = GlslOptions::Stage::PerVertex;
  GlslOptions::Interpolation interpolation = GlslOptions::Interpolation::Flat;
  GlslBug bug = GlslBug::None;
  bool robust = false, uber = false;
  // The state's choices (all false/empty for the uber variant, which reads none):
  bool normalize = false, rescale = false, local_viewer = false, two_side = false,
       separate_specular = false, phong = false, emission = false, scene_ambient = false,
       color_material = false;
  Face front, back;
  std::vector<Light> lights;  // lights with at least one term, in index order
  bool operator==(const GlslStateKey&) const = default;
  /// Short stable text, e.g. "vertex-flat/L0:ads+att+spot/...": the program's key.
  std::string text() const;
};

/// The key of the program for `state` (the SCENE state; see the file comment).
GlslStateKey glslStateKey(const LightingState& state, const GlslOptions& options);

/// Generates the program a key describes (GlslProgramSource::key is key.text()).
GlslProgramSource generateGlsl(const GlslStateKey& key);

/// generateGlsl(glslStateKey(state, options)).
GlslProgramSource generateGlsl(const LightingState& state, const GlslOptions& options);

/// The values of `program`'s uniforms for one pass: colours from `pass_state`, light
/// positions and spot directions taken to eye space in float from pass_state.eyeFromLight
/// as glLight does, the normal matrix, and `clamp` (Pass::clamp) for the output clamp.
std::vector<GlslUniformValue> glslUniformValues(const GlslProgramSource& program,
                                                const LightingState& pass_state,
                                                const dmat4& eyeFromObject,
                                                const dmat4& clipFromEye, bool clamp);

/// Eye-space light position as glLight(GL_POSITION) stores it: M * p in float.
glm::vec4 lightPositionEye(const Light& light, const dmat4& eyeFromLight);
/// Eye-space unit spot direction as glLight(GL_SPOT_DIRECTION) stores it: the upper 3x3
/// of M times d in float, then normalized in float.
glm::vec3 spotDirectionEye(const Light& light, const dmat4& eyeFromLight);

}  // namespace glp
