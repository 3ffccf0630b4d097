// Planted bugs (GlslBug) that need their own functions; emitted only when a program
// calls them. Each is the lighting.glsl twin with exactly one thing changed. (ASCII only.)

//@ specularFactorUnguarded
/// GlslBug::UnguardedPow: specularFactor without the shininess == 0 guard. GLSL's
/// pow(0, 0) is undefined; llvmpipe's pow(0, y) is 0 for every y, so 0^0 gives 0
/// where GL demands 1 (n.VP > 0, n.h <= 0, shininess 0).
float specularFactorUnguarded(float n_dot_vp, float n_dot_x_clamped, float shininess) {
  if (!(n_dot_vp > 0.0)) return 0.0;
  return pow(n_dot_x_clamped, shininess);
}

//@ spotFactorUnguarded
/// GlslBug::UnguardedPow: spotFactor without the exponent == 0 guard.
float spotFactorUnguarded(float minus_vp_dot_sd, float cos_cutoff, float exponent, bool cutoff180) {
  if (cutoff180) return 1.0;
  if (minus_vp_dot_sd < cos_cutoff) return 0.0;
  return pow(max(minus_vp_dot_sd, 0.0), exponent);
}
