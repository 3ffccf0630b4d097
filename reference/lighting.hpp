// The GL 2.1 §2.14.1 lighting equation, term by term, templated on the scalar
// type (float, double, long double). double is the truth; float shows what a
// correct float implementation gets.
//
// Each building block below has a same-named twin in glsl/lighting.glsl; both cite
// the same part of §2.14.1. Keep them in step.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>
#include <glm/glm.hpp>
#include "reference/gl_state.hpp"

namespace glp::ref {

template <class T> using vec3 = glm::vec<3, T, glm::defaultp>;
template <class T> using vec4 = glm::vec<4, T, glm::defaultp>;
template <class T> using mat3 = glm::mat<3, 3, T, glm::defaultp>;
template <class T> using mat4 = glm::mat<4, 4, T, glm::defaultp>;

// ---- building blocks (twins of glsl/lighting.glsl) ----------------------------

/// a ⊙ b = max(a·b, 0)  (§2.14.1, the "⊙" operator).
template <class T> T dotClamped(const vec3<T>& a, const vec3<T>& b) {
  return std::max(glm::dot(a, b), T(0));
}

/// v / |v| (division by zero gives an unspecified result, §2.1.1; here NaN/Inf).
template <class T> vec3<T> normalizeVec(const vec3<T>& v) {
  return v / std::sqrt(glm::dot(v, v));
}

/// Eye-space normal (§2.11.3): n' = n M⁻¹ (inverse transpose of the modelview's upper
/// 3x3), then GL_RESCALE_NORMAL's factor 1/sqrt(m31²+m32²+m33²) of M⁻¹, then
/// GL_NORMALIZE.
template <class T>
vec3<T> eyeNormal(const mat3<T>& eyeFromObjectInv, const vec3<T>& n_obj, bool rescale,
                  bool normalize) {
  // row vector n times M⁻¹ = (M⁻¹)ᵀ n
  vec3<T> n = glm::transpose(eyeFromObjectInv) * n_obj;
  if (rescale && !normalize) {
    // the third column of (M⁻¹)ᵀ... spec names m31,m32,m33 = the third ROW of M⁻¹
    const T m31 = eyeFromObjectInv[0][2], m32 = eyeFromObjectInv[1][2],
            m33 = eyeFromObjectInv[2][2];
    n *= T(1) / std::sqrt(m31 * m31 + m32 * m32 + m33 * m33);
  }
  if (normalize) n = normalizeVec(n);
  return n;
}

/// VP_i and d (§2.14.1): unit vector from the vertex to the light and the distance.
/// Directional lights (w = 0): VP = normalize(P.xyz), d unused (attenuation 1).
/// Otherwise P is homogeneous: P.xyz / w.
template <class T>
vec3<T> lightVector(const vec4<T>& light_eye, const vec3<T>& vertex_eye, T* distance) {
  if (light_eye.w == T(0)) {
    *distance = T(0);
    return normalizeVec(vec3<T>(light_eye));
  }
  const vec3<T> to_light = vec3<T>(light_eye) / light_eye.w - vertex_eye;
  *distance = std::sqrt(glm::dot(to_light, to_light));
  return to_light / *distance;
}

/// att_i = 1 / (k0 + k1 d + k2 d²) for positional lights, 1 for directional.
template <class T> T attenuationFactor(bool positional, T k0, T k1, T k2, T d) {
  if (!positional) return T(1);
  return T(1) / (k0 + k1 * d + k2 * d * d);
}

/// cos(cutoff) for a spot cutoff in degrees, as GL 2.1 §2.14.1 means it: the cosine of
/// the value given. cos(x·π/180) carries the rounding of π/180 into the result, which
/// matters exactly where it must not: cos(90°) comes out 6.1e-17 in double and −4.4e-8 in
/// float, moving a vertex on the 90° cone edge (−VP·ŝ = 0) outside or inside. So:
///   * the values that are rational come out exact: by Niven's theorem the cosine of a
///     rational number of degrees in [0°, 90°] is rational only at 0°, 60° and 90°
///     (1, 1/2, 0); 180° (no cone) gives −1;
///   * above 45° it is sin((90 − x)·π/180): 90 − x is exact (Sterbenz), so the result keeps
///     its full relative precision as it approaches 0.
template <class T> T cosDegrees(double degrees) {
  const T pi = T(3.14159265358979323846264338327950288L);
  if (degrees == 0) return T(1);
  if (degrees == 60) return T(0.5);
  if (degrees == 90) return T(0);
  if (degrees == 180) return T(-1);
  if (degrees > 45 && degrees < 135) return std::sin((T(90) - T(degrees)) * pi / T(180));
  return std::cos(T(degrees) * pi / T(180));
}

/// spot_i: (−VP ⊙ ŝ_d)^e inside the cone (−VP·ŝ_d ≥ cos cutoff), 0 outside, 1 for
/// cutoff 180. Applies to directional lights too. 0^0 = 1 (§2.1.1).
template <class T> T spotFactor(T minus_vp_dot_sd, T cos_cutoff, T exponent, bool cutoff180) {
  if (cutoff180) return T(1);
  if (minus_vp_dot_sd < cos_cutoff) return T(0);
  return std::pow(std::max(minus_vp_dot_sd, T(0)), exponent);
}

/// Blinn: h = VP + VP_e (local viewer) or VP + (0,0,1); ĥ = h / |h|.
template <class T> vec3<T> halfVector(const vec3<T>& vp, const vec3<T>& vertex_eye, bool local_viewer) {
  const vec3<T> to_eye = local_viewer ? normalizeVec(-vertex_eye) : vec3<T>(0, 0, 1);
  return normalizeVec(vp + to_eye);
}

/// The article's Phong: R = 2(n·VP)n − VP, compared with the unit vector to the eye.
template <class T> vec3<T> reflectVector(const vec3<T>& n, const vec3<T>& vp) {
  return T(2) * glm::dot(n, vp) * n - vp;
}

/// f_i (n ⊙ x)^s: zero when the light is behind the surface (n ⊙ VP = 0), and
/// 0^0 = 1 (§2.1.1) otherwise.
template <class T> T specularFactor(T n_dot_vp, T n_dot_x_clamped, T shininess) {
  if (!(n_dot_vp > T(0))) return T(0);
  return std::pow(n_dot_x_clamped, shininess);
}

// ---- the plan: what the state needs, resolved once ----------------------------

/// Material of one face after colour material is applied (tracked flags say which
/// properties come from the vertex colour).
template <class T> struct FaceMaterial {
  vec4<T> ambient, diffuse, specular, emission;
  T shininess;
  bool track_ambient = false, track_diffuse = false, track_specular = false,
       track_emission = false;
};

template <class T> struct LightPlan {
  int index = 0;
  vec4<T> position_eye;      // eyeFromLight * position
  vec3<T> spot_dir_eye;      // normalized mat3(eyeFromLight) * spot_direction
  T cos_cutoff = T(-1);
  bool cutoff180 = true;
  bool positional = false;
  T k0 = 1, k1 = 0, k2 = 0, spot_exponent = 0;
  vec3<T> ambient, diffuse, specular;  // light colours (rgb)
  bool has_ambient = false, has_diffuse = false, has_specular = false;
};

/// Everything evaluate() needs, derived once from the state. Disabled lights and
/// terms whose inputs are zero are not in it and cost nothing.
template <class T> struct Plan {
  mat3<T> eyeFromObjectInv;  // inverse of the modelview's upper 3x3
  mat4<T> eyeFromObject;
  bool normalize = false, rescale = false, local_viewer = false, two_side = false,
       separate_specular = false, phong = false, clamp = true;
  vec3<T> scene_ambient;
  bool has_emission = false, has_scene_ambient = false;
  FaceMaterial<T> front, back;
  std::vector<LightPlan<T>> lights;  // enabled lights only, in index order
};

/// Builds the plan for `state` drawn with modelview `eyeFromObject`.
template <class T> Plan<T> makePlan(const LightingState& state, const dmat4& eyeFromObject);

// ---- per-sample evaluation ----------------------------------------------------

/// What the reference knows about one light at one sample (for the report and `explain`).
template <class T> struct LightEval {
  vec3<T> vp;          // VP_i
  T distance = 0;      // d
  vec3<T> h;           // ĥ_i (Blinn) or R (Phong)
  T n_dot_vp = 0;      // n · VP (not clamped)
  T n_dot_h = 0;       // n · ĥ (Blinn) or R · VP_e (Phong), not clamped
  T attenuation = 1, spot = 1, f = 0, spec_factor = 0;
  vec3<T> ambient, diffuse, specular;  // the three terms, att·spot applied
};

template <class T> struct Lit {
  vec3<T> position_eye, normal_eye;    // after the face's normal flip
  bool back = false;                    // two-sided lighting chose the back face
  vec3<T> emission, scene_ambient;
  std::array<LightEval<T>, kMaxLights> light{};  // valid for plan.lights entries
  vec4<T> primary;    // unclamped c_pri (rgb) with alpha = d_cm alpha
  vec3<T> secondary;  // unclamped c_sec (zero unless separate specular)
  vec4<T> color;      // what reaches the framebuffer: clamp(clamp(pri) + clamp(sec)),
                      // or the unclamped sum when the plan does not clamp
};

/// Sides of the equation's decisions that evaluate() can be told to take whatever its
/// inputs say: the alternative values of observable decision coverage
/// (docs/coverage.md). -1 leaves a decision to the inputs. The decisions a state
/// expresses (light type, viewer, colour material, normals, ...) are forced by lighting a
/// changed state instead; these are the ones inside the equation.
struct Forced {
  int light = -1;             // the light index the per-light fields apply to
  int attenuation = -1;       // 0: att = 1; 1: 1/(k0 + k1 d + k2 d²), d = |P.xyz − V| for a directional light
  int spot = -1;              // 0: spot = 1; 1: the cone's factor, cos cutoff = −1 for a cutoff-180 light
  int cone = -1;              // 0: inside (spot = max(−VP·ŝ, 0)^e); 1: outside (spot = 0)
  int diffuse = -1;           // 0: n·VP as it is (not clamped); 1: 0
  int f = -1;                 // the specular switch f_i: 0 or 1
  int base = -1;              // 0: n·ĥ (or R·VP_e) not clamped; 1: 0
  int zero_power = -1;        // where f_i = 1 and the clamped base is 0: 0^s taken as this
  int flip_face = -1;         // 1: the other face is lit (its material and normal)
  /// The clamps' branches, every channel: 0 the upper value 1, 1 the lower 0, 2 the value
  /// unclamped (clamp_sum: 0 the upper value, 1 unclamped). Only with clamping on.
  int clamp_primary = -1, clamp_secondary = -1, clamp_sum = -1, clamp_alpha = -1;
};

/// Lights one vertex: object-space position, normal and colour (glColor), and the
/// facing its triangle has in window space; `force` overrides decisions (default: none).
template <class T>
Lit<T> evaluate(const Plan<T>& plan, const vec3<T>& pos_obj, const vec3<T>& nrm_obj,
                const vec4<T>& color, bool front_facing, const Forced& force = Forced{});

}  // namespace glp::ref

#include "reference/lighting_impl.hpp"
