// GLSL twins of the building blocks in reference/lighting.hpp (GL 2.1 section 2.14.1).
// Each function has the same name, the same parameters and the same comment as its
// C++ twin; keep them in step. (ASCII only: GLSL 3.30 sources are ASCII.)
//
// Every function starts at a line "//@ name" so glsl_generator.cpp can emit only the
// functions a state uses (with the ones they call).

//@ dotClamped
/// a (.) b = max(a.b, 0)  (section 2.14.1, the "(.)" operator).
float dotClamped(vec3 a, vec3 b) {
  return max(dot(a, b), 0.0);
}

//@ normalizeVec
/// v / |v| (division by zero gives an unspecified result, section 2.1.1; here NaN/Inf).
vec3 normalizeVec(vec3 v) {
  return v / sqrt(dot(v, v));
}

//@ eyeNormal
/// Eye-space normal (section 2.11.3): n' = n M^-1 (inverse transpose of the modelview's
/// upper 3x3), then GL_RESCALE_NORMAL's factor 1/sqrt(m31^2+m32^2+m33^2) of M^-1, then
/// GL_NORMALIZE. The generator passes literal bools, so the compiler keeps one path.
vec3 eyeNormal(mat3 eyeFromObjectInv, vec3 n_obj, bool rescale, bool do_normalize) {
  // row vector n times M^-1 = (M^-1)^T n
  vec3 n = n_obj * eyeFromObjectInv;
  if (rescale && !do_normalize) {
    // m31, m32, m33 = the third ROW of M^-1 (GLSL matrices are indexed [column][row])
    float m31 = eyeFromObjectInv[0][2], m32 = eyeFromObjectInv[1][2],
          m33 = eyeFromObjectInv[2][2];
    n *= 1.0 / sqrt(m31 * m31 + m32 * m32 + m33 * m33);
  }
  if (do_normalize) n = normalizeVec(n);
  return n;
}

//@ lightVector
/// VP_i and d (section 2.14.1): unit vector from the vertex to the light and the distance.
/// Directional lights (w = 0): VP = normalize(P.xyz), d unused (attenuation 1).
/// Otherwise P is homogeneous: P.xyz / w.
vec3 lightVector(vec4 light_eye, vec3 vertex_eye, out float dist) {
  if (light_eye.w == 0.0) {
    dist = 0.0;
    return normalizeVec(light_eye.xyz);
  }
  vec3 to_light = light_eye.xyz / light_eye.w - vertex_eye;
  dist = sqrt(dot(to_light, to_light));
  return to_light / dist;
}

//@ attenuationFactor
/// att_i = 1 / (k0 + k1 d + k2 d^2) for positional lights, 1 for directional.
float attenuationFactor(bool positional, float k0, float k1, float k2, float d) {
  if (!positional) return 1.0;
  return 1.0 / (k0 + k1 * d + k2 * d * d);
}

//@ spotFactor
/// spot_i: (-VP (.) s_d)^e inside the cone (-VP.s_d >= cos cutoff), 0 outside, 1 for
/// cutoff 180. Applies to directional lights too. 0^0 = 1 (section 2.1.1): GLSL's pow(0, 0)
/// is undefined, so exponent 0 is answered explicitly.
float spotFactor(float minus_vp_dot_sd, float cos_cutoff, float exponent, bool cutoff180) {
  if (cutoff180) return 1.0;
  if (minus_vp_dot_sd < cos_cutoff) return 0.0;
  if (exponent == 0.0) return 1.0;
  return pow(max(minus_vp_dot_sd, 0.0), exponent);
}

//@ halfVector
/// Blinn: h = VP + VP_e (local viewer) or VP + (0,0,1); h^ = h / |h|.
vec3 halfVector(vec3 vp, vec3 vertex_eye, bool local_viewer) {
  vec3 to_eye = local_viewer ? normalizeVec(-vertex_eye) : vec3(0.0, 0.0, 1.0);
  return normalizeVec(vp + to_eye);
}

//@ reflectVector
/// The article's Phong: R = 2(n.VP)n - VP, compared with the unit vector to the eye.
vec3 reflectVector(vec3 n, vec3 vp) {
  return 2.0 * dot(n, vp) * n - vp;
}

//@ specularFactor
/// f_i (n (.) x)^s: zero when the light is behind the surface (n (.) VP = 0), and
/// 0^0 = 1 (section 2.1.1) otherwise: GLSL's pow(0, 0) is undefined, so shininess 0 is
/// answered explicitly.
float specularFactor(float n_dot_vp, float n_dot_x_clamped, float shininess) {
  if (!(n_dot_vp > 0.0)) return 0.0;
  if (shininess == 0.0) return 1.0;
  return pow(n_dot_x_clamped, shininess);
}
