// The robust variant of lighting.glsl (GlslOptions::robust), for `glparity stability`.
// A block here replaces the lighting.glsl block of the same name; blocks whose names
// lighting.glsl lacks are helpers and are emitted first. (ASCII only.)
//
// What changes, and why (docs/lighting-facts.md §7):
//  * Norms are scaled: v is divided by its largest |component| m before v.v is formed,
//    so |v|^2 neither overflows in float (|v| > ~1.8e19) nor flushes to zero
//    (|v| < ~1e-19); |v| = m * |v/m|.
//  * A zero vector (vertex on the light, h = 0 when the light is opposite the viewer,
//    a zero normal under GL_NORMALIZE) normalizes to the zero vector instead of NaN.
//    GL leaves these results unspecified (section 2.1.1); zero keeps them finite.
//  * pow is guarded: x^0 = 1 (0^0 = 1 as GL demands, section 2.1.1) and 0^e = 0 for
//    e > 0, where GLSL's pow(x, y) is undefined for x = 0, y <= 0.
// Everything else (the order of the operations, the spot test) is lighting.glsl's.

//@ maxAbs3
/// The largest |component| of v: the scale of the scaled norms below.
float maxAbs3(vec3 v) {
  vec3 a = abs(v);
  return max(max(a.x, a.y), a.z);
}

//@ normalizeVec
/// v / |v| with a scaled norm (no overflow or flush of v.v); the zero vector (or one
/// whose components all flushed to zero) gives the zero vector, not NaN.
vec3 normalizeVec(vec3 v) {
  float m = maxAbs3(v);
  if (!(m > 0.0)) return vec3(0.0);
  vec3 s = v / m;
  return s * inversesqrt(dot(s, s));
}

//@ eyeNormal
/// Eye-space normal (section 2.11.3) as in lighting.glsl, with GL_RESCALE_NORMAL's
/// 1/sqrt(m31^2+m32^2+m33^2) taken as a scaled norm and the robust normalizeVec.
vec3 eyeNormal(mat3 eyeFromObjectInv, vec3 n_obj, bool rescale, bool do_normalize) {
  vec3 n = n_obj * eyeFromObjectInv;
  if (rescale && !do_normalize) {
    vec3 r = vec3(eyeFromObjectInv[0][2], eyeFromObjectInv[1][2], eyeFromObjectInv[2][2]);
    float m = maxAbs3(r);
    n *= 1.0 / (m * length(r / m));
  }
  if (do_normalize) n = normalizeVec(n);
  return n;
}

//@ lightVector
/// VP_i and d (section 2.14.1) with a scaled norm: d = m |v/m|, VP = (v/m) / |v/m|.
/// A vertex exactly on a positional light gives d = 0 and VP = 0 (unspecified in GL).
vec3 lightVector(vec4 light_eye, vec3 vertex_eye, out float dist) {
  if (light_eye.w == 0.0) {
    dist = 0.0;
    return normalizeVec(light_eye.xyz);
  }
  vec3 to_light = light_eye.xyz / light_eye.w - vertex_eye;
  float m = maxAbs3(to_light);
  if (!(m > 0.0)) {
    dist = 0.0;
    return vec3(0.0);
  }
  vec3 s = to_light / m;
  float len = sqrt(dot(s, s));
  dist = m * len;
  return s / len;
}

//@ spotFactor
/// spot_i as in lighting.glsl with a guarded pow: e = 0 gives 1 (0^0 = 1), a base of 0
/// gives 0 for e > 0 (GLSL's pow(0, e) is undefined).
float spotFactor(float minus_vp_dot_sd, float cos_cutoff, float exponent, bool cutoff180) {
  if (cutoff180) return 1.0;
  if (minus_vp_dot_sd < cos_cutoff) return 0.0;
  if (exponent == 0.0) return 1.0;
  float x = max(minus_vp_dot_sd, 0.0);
  if (!(x > 0.0)) return 0.0;
  return pow(x, exponent);
}

//@ specularFactor
/// f_i (n (.) x)^s with a guarded pow: s = 0 gives 1 wherever n.VP > 0 (0^0 = 1), a base
/// of 0 (or NaN from an unspecified half vector) gives 0 for s > 0.
float specularFactor(float n_dot_vp, float n_dot_x_clamped, float shininess) {
  if (!(n_dot_vp > 0.0)) return 0.0;
  if (shininess == 0.0) return 1.0;
  if (!(n_dot_x_clamped > 0.0)) return 0.0;
  return pow(n_dot_x_clamped, shininess);
}
