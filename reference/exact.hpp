// Decisions that the inputs make exactly in every float implementation
// (docs/tolerance.md, "Exactly decided samples").
//
// A float product with a zero factor is zero, and a sum of zeros is zero, whatever the
// rounding of the other operations. So a component of M·x whose row has, at every k, a
// zero entry or a zero x_k is exactly 0 in any float implementation; the error bound
// of a float dot product, proportional to Σ|x_i·y_i|, is 0 where every product has a
// zero factor. An axis-aligned normal and light under an identity or axis-permuting
// modelview give n·VP = 0 with no rounding at all, and f_i = 0 there for everyone.
#pragma once
#include <cstdint>
#include <glm/glm.hpp>
#include "reference/gl_state.hpp"

namespace glp::ref {

/// Bit j set where component j (x, y, z) of m·x is exactly 0 in any float
/// implementation: every product m_jk·x_k of its row has a zero factor.
inline uint8_t exactZeros(const dmat4& m, const dvec4& x) {
  uint8_t out = 0;
  for (int j = 0; j < 3; ++j) {
    bool zero = true;
    for (int k = 0; k < 4; ++k) zero = zero && (m[k][j] == 0 || x[k] == 0);
    if (zero) out |= uint8_t(1u << j);
  }
  return out;
}

/// Whether the upper 3x3 of `m` has exactly one non-zero entry in every row and every
/// column (an axis permutation times a diagonal scale, signs included). Its inverse has
/// its zeros at the transposed places, exactly, in any float implementation: every
/// cofactor (or elimination step) off that pattern is built from products holding a zero.
inline bool isAxisPermuting(const dmat4& m) {
  for (int j = 0; j < 3; ++j) {
    int row = 0, col = 0;
    for (int k = 0; k < 3; ++k) {
      row += m[k][j] != 0;
      col += m[j][k] != 0;
    }
    if (row != 1 || col != 1) return false;
  }
  return true;
}

/// Bit j set where component j of the eye-space normal of `n_obj` is exactly 0 in any
/// float implementation: the modelview is axis-permuting and the component it maps
/// there is 0 (GL_RESCALE_NORMAL and GL_NORMALIZE scale every component alike).
inline uint8_t exactNormalZeros(const dmat4& eyeFromObject, const dvec3& n_obj) {
  if (!isAxisPermuting(eyeFromObject)) return 0;
  uint8_t out = 0;
  for (int j = 0; j < 3; ++j) {
    bool zero = true;
    for (int k = 0; k < 3; ++k) zero = zero && (eyeFromObject[k][j] == 0 || n_obj[k] == 0);
    if (zero) out |= uint8_t(1u << j);
  }
  return out;
}

/// Bit j set where component j of VP (before its normalization, which keeps zeros) is
/// exactly 0 in any float implementation, for a light whose eye-space position is
/// eyeFromLight·P lighting the vertex eyeFromObject·(p, 1): a directional light's P_eye
/// component; a positional light's where P_eye's and the (affine) vertex's are both
/// exactly 0 (0/w − 0 = 0).
inline uint8_t exactLightVectorZeros(const dmat4& eyeFromLight, const dvec4& P, const dmat4& eyeFromObject,
                                     const dvec3& p) {
  const uint8_t light = exactZeros(eyeFromLight, P);
  const bool directional = (eyeFromLight * P).w == 0;
  if (directional) return light;
  const bool affine = eyeFromObject[0][3] == 0 && eyeFromObject[1][3] == 0 && eyeFromObject[2][3] == 0 &&
                      eyeFromObject[3][3] == 1;
  if (!affine) return 0;
  return uint8_t(light & exactZeros(eyeFromObject, dvec4(p, 1)));
}

}  // namespace glp::ref
