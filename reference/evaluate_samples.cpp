// The kernel's loops have run-time trip counts (the last block is short): -O2's
// "very cheap" cost model would leave them scalar.
#pragma GCC optimize("vect-cost-model=dynamic")
#include "reference/evaluate_samples.hpp"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include <algorithm>
#include <functional>
#include <thread>

#include "reference/evaluate_samples_detail.hpp"
#include "reference/evaluate_samples_pool.hpp"

namespace glp::ref {

namespace {

// ---- the output, and where each term's values go ---------------------------------

template <class T> SampleEvaluation<T> allocateOutput(const LightingState& state, const Plan<T>& plan, size_t n) {
  SampleEvaluation<T> out;
  out.terms = activeTerms(state);
  out.values.assign(out.terms.size(), std::vector<T>(4 * n, T(0)));
  for (const auto& L : plan.lights) out.lights.push_back(L.index);
  out.n_dot_vp.assign(plan.lights.size(), std::vector<T>(n));
  out.n_dot_h.assign(plan.lights.size(), std::vector<T>(n));
  out.spot_cos.assign(plan.lights.size(), std::vector<T>(n));
  return out;
}

// ---- the blocked kernel ------------------------------------------------------------
//
// Every expression below is one of evaluate()'s (reference/lighting_impl.hpp, with
// glm's operations written out in glm's order: a dot product is (x·x' + y·y') + z·z',
// a 4x4 matrix times a vector (m0·x + m1·y) + (m2·z + m3·w), glm::max(x, y) is
// x < y ? y : x, glm::min(x, y) y < x ? y : x, std::clamp(v, lo, hi)
// v < lo ? lo : hi < v ? hi : v). Do not "simplify": x + 0 and x·0 are not x for
// -0, NaN and Inf.

constexpr size_t B = kEvaluateBlock;

template <class T> struct LightConst {
  bool positional = false, cutoff180 = true;
  bool has_ambient = false, has_diffuse = false, has_specular = false;
  T lx = 0, ly = 0, lz = 0;  // directional: normalizeVec(P.xyz); positional: P.xyz / P.w
  T sdx = 0, sdy = 0, sdz = 0, cos_cutoff = 0, spot_exponent = 0;
  T k0 = 1, k1 = 0, k2 = 0;
  T ax = 0, ay = 0, az = 0, dx = 0, dy = 0, dz = 0, sx = 0, sy = 0, sz = 0;
  int t_ambient = -1, t_diffuse = -1, t_specular = -1;  // index into out.terms
};

template <class T> struct KernelInput {
  const Plan<T>* plan = nullptr;
  const SampleSet* s = nullptr;
  SampleEvaluation<T>* out = nullptr;
  T m[4][4]{};        // eyeFromObject, [column][row]
  T inv[3][3]{};      // eyeFromObjectInv, [column][row]
  T rescale_factor = 1;
  bool do_rescale = false, do_normalize = false;
  std::vector<LightConst<T>> lights;  // plan.lights order
  int t_emission = -1, t_scene_ambient = -1, t_sum = -1;
  std::vector<int> t_zero;  // terms nothing produces (written (0, 0, 0, alpha))
};

template <class T> KernelInput<T> makeKernelInput(const Plan<T>& plan, const SampleSet& s, SampleEvaluation<T>& out) {
  KernelInput<T> k;
  k.plan = &plan;
  k.s = &s;
  k.out = &out;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) k.m[c][r] = plan.eyeFromObject[c][r];
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) k.inv[c][r] = plan.eyeFromObjectInv[c][r];
  k.do_rescale = plan.rescale && !plan.normalize;
  k.do_normalize = plan.normalize;
  if (k.do_rescale) {
    const T m31 = plan.eyeFromObjectInv[0][2], m32 = plan.eyeFromObjectInv[1][2], m33 = plan.eyeFromObjectInv[2][2];
    k.rescale_factor = T(1) / std::sqrt(m31 * m31 + m32 * m32 + m33 * m33);
  }
  std::vector<bool> produced(out.terms.size(), false);
  auto find = [&](TermKind kind, int light) {
    for (size_t t = 0; t < out.terms.size(); ++t)
      if (out.terms[t].kind == kind && out.terms[t].light == light) {
        produced[t] = true;
        return int(t);
      }
    return -1;
  };
  if (plan.has_emission) k.t_emission = find(TermKind::Emission, -1);
  if (plan.has_scene_ambient) k.t_scene_ambient = find(TermKind::SceneAmbient, -1);
  k.t_sum = find(TermKind::Sum, -1);
  for (const LightPlan<T>& L : plan.lights) {
    LightConst<T> c;
    c.positional = L.positional;
    c.cutoff180 = L.cutoff180;
    c.has_ambient = L.has_ambient;
    c.has_diffuse = L.has_diffuse;
    c.has_specular = L.has_specular;
    if (L.position_eye.w == T(0)) {
      const vec3<T> vp = normalizeVec(vec3<T>(L.position_eye));
      c.lx = vp.x, c.ly = vp.y, c.lz = vp.z;
    } else {
      const vec3<T> p = vec3<T>(L.position_eye) / L.position_eye.w;
      c.lx = p.x, c.ly = p.y, c.lz = p.z;
    }
    c.sdx = L.spot_dir_eye.x, c.sdy = L.spot_dir_eye.y, c.sdz = L.spot_dir_eye.z;
    c.cos_cutoff = L.cos_cutoff;
    c.spot_exponent = L.spot_exponent;
    c.k0 = L.k0, c.k1 = L.k1, c.k2 = L.k2;
    c.ax = L.ambient.x, c.ay = L.ambient.y, c.az = L.ambient.z;
    c.dx = L.diffuse.x, c.dy = L.diffuse.y, c.dz = L.diffuse.z;
    c.sx = L.specular.x, c.sy = L.specular.y, c.sz = L.specular.z;
    if (L.has_ambient) c.t_ambient = find(TermKind::Ambient, L.index);
    if (L.has_diffuse) c.t_diffuse = find(TermKind::Diffuse, L.index);
    if (L.has_specular) c.t_specular = find(TermKind::Specular, L.index);
    k.lights.push_back(c);
  }
  for (size_t t = 0; t < out.terms.size(); ++t)
    if (!produced[t]) k.t_zero.push_back(int(t));
  return k;
}

/// x[j] = sqrt(x[j]) for j < m (x has room for kEvaluateBlock). std::sqrt keeps a
/// scalar libm call for errno unless the whole program is built with -fno-math-errno,
/// which stops GCC from vectorizing any loop containing it; SSE's sqrtpd/sqrtps are
/// the same correctly rounded IEEE square root without errno.
template <class T> [[gnu::always_inline]] inline void sqrtInPlace(T* x, size_t m) {
  for (size_t j = 0; j < m; ++j) x[j] = std::sqrt(x[j]);
}
#if defined(__x86_64__)
template <> [[gnu::always_inline]] inline void sqrtInPlace<double>(double* x, size_t m) {
  for (size_t j = 0; j < m; j += 2) _mm_store_pd(x + j, _mm_sqrt_pd(_mm_load_pd(x + j)));
}
template <> [[gnu::always_inline]] inline void sqrtInPlace<float>(float* x, size_t m) {
  for (size_t j = 0; j < m; j += 4) _mm_store_ps(x + j, _mm_sqrt_ps(_mm_load_ps(x + j)));
}
#endif

/// Stores one RGB term and the alpha for the block.
template <class T>
[[gnu::always_inline]] inline void storeTerm(T* __restrict dst, size_t m, const T* r, const T* g, const T* b,
                                            const T* a) {
  for (size_t j = 0; j < m; ++j) {
    dst[4 * j + 0] = r[j];
    dst[4 * j + 1] = g[j];
    dst[4 * j + 2] = b[j];
    dst[4 * j + 3] = a[j];
  }
}

template <class T> struct alignas(64) BlockData {
  T vx[B], vy[B], vz[B];          // eye-space position
  T nx[B], ny[B], nz[B];          // eye-space normal after the face flip
  T cr[B], cg[B], cb[B], ca[B];   // vertex colour
  T back[B];                      // 1: two-sided lighting chose the back face
  T acx[B], acy[B], acz[B], dcx[B], dcy[B], dcz[B], scx[B], scy[B], scz[B];
  T alpha[B], shin[B];
  T tex[B], tey[B], tez[B];       // the unit vector to the eye (or (0, 0, 1))
  T prx[B], pry[B], prz[B], sex[B], sey[B], sez[B];  // c_pri, c_sec
  T tr[B], tg[B], tb[B];          // one term
  T vpx[B], vpy[B], vpz[B], att[B], mvs[B], spot[B], ndv[B], ndh[B], fac[B];
  T hx[B], hy[B], hz[B];
  T len[B];                       // the argument of a square root, then the root
};

template <class T>
[[gnu::always_inline]] inline void kernelBlock(const KernelInput<T>& in, BlockData<T>& d, size_t i0, size_t m) {
  const Plan<T>& plan = *in.plan;
  const SampleSet& s = *in.s;
  SampleEvaluation<T>& out = *in.out;
  const auto& M = in.m;
  const auto& I = in.inv;

  // Eye-space position V = (M·(p, 1)).xyz / w and normal n (eyeNormal, then the face flip).
  {
    const float* __restrict p0 = s.pos_obj[0].data() + i0;
    const float* __restrict p1 = s.pos_obj[1].data() + i0;
    const float* __restrict p2 = s.pos_obj[2].data() + i0;
    const float* __restrict q0 = s.nrm_obj[0].data() + i0;
    const float* __restrict q1 = s.nrm_obj[1].data() + i0;
    const float* __restrict q2 = s.nrm_obj[2].data() + i0;
    const uint8_t* __restrict ff = s.front_facing.data() + i0;
    for (size_t j = 0; j < m; ++j) {
      const T x = T(p0[j]), y = T(p1[j]), z = T(p2[j]), w = T(1);
      const T ex = (M[0][0] * x + M[1][0] * y) + (M[2][0] * z + M[3][0] * w);
      const T ey = (M[0][1] * x + M[1][1] * y) + (M[2][1] * z + M[3][1] * w);
      const T ez = (M[0][2] * x + M[1][2] * y) + (M[2][2] * z + M[3][2] * w);
      const T ew = (M[0][3] * x + M[1][3] * y) + (M[2][3] * z + M[3][3] * w);
      d.vx[j] = ex / ew;
      d.vy[j] = ey / ew;
      d.vz[j] = ez / ew;
      const T ox = T(q0[j]), oy = T(q1[j]), oz = T(q2[j]);
      d.nx[j] = I[0][0] * ox + I[0][1] * oy + I[0][2] * oz;
      d.ny[j] = I[1][0] * ox + I[1][1] * oy + I[1][2] * oz;
      d.nz[j] = I[2][0] * ox + I[2][1] * oy + I[2][2] * oz;
    }
    if (in.do_rescale) {
      const T rf = in.rescale_factor;
      for (size_t j = 0; j < m; ++j) {
        d.nx[j] = d.nx[j] * rf;
        d.ny[j] = d.ny[j] * rf;
        d.nz[j] = d.nz[j] * rf;
      }
    }
    if (in.do_normalize) {
      for (size_t j = 0; j < m; ++j) d.len[j] = d.nx[j] * d.nx[j] + d.ny[j] * d.ny[j] + d.nz[j] * d.nz[j];
      sqrtInPlace(d.len, m);
      for (size_t j = 0; j < m; ++j) {
        d.nx[j] = d.nx[j] / d.len[j];
        d.ny[j] = d.ny[j] / d.len[j];
        d.nz[j] = d.nz[j] / d.len[j];
      }
    }
    if (plan.two_side) {
      for (size_t j = 0; j < m; ++j) {
        const bool back = ff[j] == 0;
        d.back[j] = back ? T(1) : T(0);
        d.nx[j] = back ? -d.nx[j] : d.nx[j];
        d.ny[j] = back ? -d.ny[j] : d.ny[j];
        d.nz[j] = back ? -d.nz[j] : d.nz[j];
      }
    } else {
      for (size_t j = 0; j < m; ++j) d.back[j] = T(0);
    }
  }

  // Colour material: a_cm, d_cm, s_cm, e_cm, alpha and the shininess of the face lit.
  {
    const float* __restrict c0 = s.color[0].data() + i0;
    const float* __restrict c1 = s.color[1].data() + i0;
    const float* __restrict c2 = s.color[2].data() + i0;
    const float* __restrict c3 = s.color[3].data() + i0;
    for (size_t j = 0; j < m; ++j) {
      d.cr[j] = T(c0[j]), d.cg[j] = T(c1[j]), d.cb[j] = T(c2[j]), d.ca[j] = T(c3[j]);
    }
    // pick(dst, front tracks?, front value, back tracks?, back value, colour channel):
    // the back face's when two-sided lighting chose it, else the front's.
    auto pick = [&](T* __restrict dst, bool ft, T fv, bool bt, T bv, const T* __restrict col) {
      const T* __restrict bk = d.back;
      if (ft && bt) {
        for (size_t j = 0; j < m; ++j) dst[j] = col[j];
      } else if (ft) {
        for (size_t j = 0; j < m; ++j) {
          const T c = col[j];
          dst[j] = bk[j] != T(0) ? bv : c;
        }
      } else if (bt) {
        for (size_t j = 0; j < m; ++j) {
          const T c = col[j];
          dst[j] = bk[j] != T(0) ? c : fv;
        }
      } else {
        for (size_t j = 0; j < m; ++j) dst[j] = bk[j] != T(0) ? bv : fv;
      }
    };
    const FaceMaterial<T>& F = plan.front;
    const FaceMaterial<T>& K = plan.back;
    pick(d.acx, F.track_ambient, F.ambient.x, K.track_ambient, K.ambient.x, d.cr);
    pick(d.acy, F.track_ambient, F.ambient.y, K.track_ambient, K.ambient.y, d.cg);
    pick(d.acz, F.track_ambient, F.ambient.z, K.track_ambient, K.ambient.z, d.cb);
    pick(d.dcx, F.track_diffuse, F.diffuse.x, K.track_diffuse, K.diffuse.x, d.cr);
    pick(d.dcy, F.track_diffuse, F.diffuse.y, K.track_diffuse, K.diffuse.y, d.cg);
    pick(d.dcz, F.track_diffuse, F.diffuse.z, K.track_diffuse, K.diffuse.z, d.cb);
    pick(d.scx, F.track_specular, F.specular.x, K.track_specular, K.specular.x, d.cr);
    pick(d.scy, F.track_specular, F.specular.y, K.track_specular, K.specular.y, d.cg);
    pick(d.scz, F.track_specular, F.specular.z, K.track_specular, K.specular.z, d.cb);
    pick(d.alpha, F.track_diffuse, F.diffuse.w, K.track_diffuse, K.diffuse.w, d.ca);
    pick(d.shin, false, F.shininess, false, K.shininess, d.ca);
    // e_cm goes to tr/tg/tb (the emission term) below.
    pick(d.tr, F.track_emission, F.emission.x, K.track_emission, K.emission.x, d.cr);
    pick(d.tg, F.track_emission, F.emission.y, K.track_emission, K.emission.y, d.cg);
    pick(d.tb, F.track_emission, F.emission.z, K.track_emission, K.emission.z, d.cb);
  }

  // Emission and scene ambient start c_pri; c_sec starts at 0.
  {
    // tr/tg/tb: the emission term; hx/hy/hz: the scene-ambient term.
    if (!plan.has_emission)
      for (size_t j = 0; j < m; ++j) d.tr[j] = T(0), d.tg[j] = T(0), d.tb[j] = T(0);
    if (plan.has_scene_ambient) {
      const T sax = plan.scene_ambient.x, say = plan.scene_ambient.y, saz = plan.scene_ambient.z;
      for (size_t j = 0; j < m; ++j) d.hx[j] = d.acx[j] * sax, d.hy[j] = d.acy[j] * say, d.hz[j] = d.acz[j] * saz;
    } else {
      for (size_t j = 0; j < m; ++j) d.hx[j] = T(0), d.hy[j] = T(0), d.hz[j] = T(0);
    }
    for (size_t j = 0; j < m; ++j) {
      d.prx[j] = d.tr[j] + d.hx[j];
      d.pry[j] = d.tg[j] + d.hy[j];
      d.prz[j] = d.tb[j] + d.hz[j];
      d.sex[j] = T(0), d.sey[j] = T(0), d.sez[j] = T(0);
    }
    if (in.t_emission >= 0) storeTerm(&out.values[size_t(in.t_emission)][4 * i0], m, d.tr, d.tg, d.tb, d.alpha);
    if (in.t_scene_ambient >= 0)
      storeTerm(&out.values[size_t(in.t_scene_ambient)][4 * i0], m, d.hx, d.hy, d.hz, d.alpha);
  }

  // The unit vector to the eye: normalizeVec(−V) for a local viewer, else (0, 0, 1).
  if (plan.local_viewer) {
    for (size_t j = 0; j < m; ++j) {
      const T x = -d.vx[j], y = -d.vy[j], z = -d.vz[j];
      d.len[j] = x * x + y * y + z * z;
    }
    sqrtInPlace(d.len, m);
    for (size_t j = 0; j < m; ++j) {
      d.tex[j] = -d.vx[j] / d.len[j];
      d.tey[j] = -d.vy[j] / d.len[j];
      d.tez[j] = -d.vz[j] / d.len[j];
    }
  } else {
    for (size_t j = 0; j < m; ++j) d.tex[j] = T(0), d.tey[j] = T(0), d.tez[j] = T(1);
  }

  for (size_t l = 0; l < in.lights.size(); ++l) {
    const LightConst<T>& L = in.lights[l];
    // VP, the attenuation, −VP·ŝ and n·VP.
    {
      const T lx = L.lx, ly = L.ly, lz = L.lz, sdx = L.sdx, sdy = L.sdy, sdz = L.sdz;
      const T k0 = L.k0, k1 = L.k1, k2 = L.k2;
      if (L.positional) {
        for (size_t j = 0; j < m; ++j) {
          const T tx = lx - d.vx[j], ty = ly - d.vy[j], tz = lz - d.vz[j];
          d.vpx[j] = tx, d.vpy[j] = ty, d.vpz[j] = tz;
          d.len[j] = tx * tx + ty * ty + tz * tz;
        }
        sqrtInPlace(d.len, m);
        for (size_t j = 0; j < m; ++j) {
          const T dist = d.len[j];
          d.vpx[j] = d.vpx[j] / dist;
          d.vpy[j] = d.vpy[j] / dist;
          d.vpz[j] = d.vpz[j] / dist;
          d.att[j] = T(1) / (k0 + k1 * dist + k2 * dist * dist);
        }
      } else {
        for (size_t j = 0; j < m; ++j) d.vpx[j] = lx, d.vpy[j] = ly, d.vpz[j] = lz, d.att[j] = T(1);
      }
      for (size_t j = 0; j < m; ++j) {
        const T vpx = d.vpx[j], vpy = d.vpy[j], vpz = d.vpz[j];
        d.mvs[j] = (-vpx) * sdx + (-vpy) * sdy + (-vpz) * sdz;
        d.ndv[j] = d.nx[j] * vpx + d.ny[j] * vpy + d.nz[j] * vpz;
      }
    }
    // spot_i (pow stays a scalar libm call, as in evaluate()).
    if (L.cutoff180) {
      for (size_t j = 0; j < m; ++j) d.spot[j] = T(1);
    } else {
      const T cc = L.cos_cutoff, e = L.spot_exponent;
      for (size_t j = 0; j < m; ++j) {
        const T c = d.mvs[j];
        d.spot[j] = c < cc ? T(0) : std::pow(c < T(0) ? T(0) : c, e);
      }
    }
    const size_t ll = l;
    {
      T* __restrict a = out.n_dot_vp[ll].data() + i0;
      T* __restrict c = out.spot_cos[ll].data() + i0;
      for (size_t j = 0; j < m; ++j) {
        a[j] = d.ndv[j];
        c[j] = d.mvs[j];
        d.att[j] = d.att[j] * d.spot[j];  // att_i · spot_i from here on
      }
    }
    // Ambient: att·spot · (a_cm ⊙ a_cli).
    if (L.has_ambient) {
      for (size_t j = 0; j < m; ++j) {
        const T as = d.att[j];
        d.tr[j] = as * (d.acx[j] * L.ax);
        d.tg[j] = as * (d.acy[j] * L.ay);
        d.tb[j] = as * (d.acz[j] * L.az);
      }
      if (L.t_ambient >= 0) storeTerm(&out.values[size_t(L.t_ambient)][4 * i0], m, d.tr, d.tg, d.tb, d.alpha);
    } else {
      for (size_t j = 0; j < m; ++j) d.tr[j] = T(0), d.tg[j] = T(0), d.tb[j] = T(0);
    }
    // Diffuse: att·spot·(n ⊙ VP) · (d_cm ⊙ d_cli), added to c_pri with the ambient.
    if (L.has_diffuse) {
      for (size_t j = 0; j < m; ++j) {
        const T c = d.ndv[j];
        const T f = d.att[j] * (c < T(0) ? T(0) : c);
        d.hx[j] = f * (d.dcx[j] * L.dx);
        d.hy[j] = f * (d.dcy[j] * L.dy);
        d.hz[j] = f * (d.dcz[j] * L.dz);
      }
      if (L.t_diffuse >= 0) storeTerm(&out.values[size_t(L.t_diffuse)][4 * i0], m, d.hx, d.hy, d.hz, d.alpha);
    } else {
      for (size_t j = 0; j < m; ++j) d.hx[j] = T(0), d.hy[j] = T(0), d.hz[j] = T(0);
    }
    for (size_t j = 0; j < m; ++j) {
      d.prx[j] = d.prx[j] + (d.tr[j] + d.hx[j]);
      d.pry[j] = d.pry[j] + (d.tg[j] + d.hy[j]);
      d.prz[j] = d.prz[j] + (d.tb[j] + d.hz[j]);
    }
    // n·ĥ (Blinn) or R·VP_e (Phong), computed for every light (a diagnostic).
    if (plan.phong) {
      for (size_t j = 0; j < m; ++j) {
        const T t2 = T(2) * d.ndv[j];
        const T rx = t2 * d.nx[j] - d.vpx[j], ry = t2 * d.ny[j] - d.vpy[j], rz = t2 * d.nz[j] - d.vpz[j];
        d.ndh[j] = rx * d.tex[j] + ry * d.tey[j] + rz * d.tez[j];
      }
    } else {
      for (size_t j = 0; j < m; ++j) {
        const T x = d.vpx[j] + d.tex[j], y = d.vpy[j] + d.tey[j], z = d.vpz[j] + d.tez[j];
        d.hx[j] = x, d.hy[j] = y, d.hz[j] = z;
        d.len[j] = x * x + y * y + z * z;
      }
      sqrtInPlace(d.len, m);
      for (size_t j = 0; j < m; ++j) {
        const T hx = d.hx[j] / d.len[j], hy = d.hy[j] / d.len[j], hz = d.hz[j] / d.len[j];
        d.ndh[j] = d.nx[j] * hx + d.ny[j] * hy + d.nz[j] * hz;
      }
    }
    {
      T* __restrict h = out.n_dot_h[ll].data() + i0;
      for (size_t j = 0; j < m; ++j) h[j] = d.ndh[j];
    }
    // Specular: att·spot · f_i (n ⊙ ĥ)^s · (s_cm ⊙ s_cli), into c_sec or c_pri.
    if (L.has_specular) {
      for (size_t j = 0; j < m; ++j) {
        const T c = d.ndh[j];
        d.fac[j] = d.ndv[j] > T(0) ? std::pow(c < T(0) ? T(0) : c, d.shin[j]) : T(0);
      }
      for (size_t j = 0; j < m; ++j) {
        const T f = d.att[j] * d.fac[j];
        d.tr[j] = f * (d.scx[j] * L.sx);
        d.tg[j] = f * (d.scy[j] * L.sy);
        d.tb[j] = f * (d.scz[j] * L.sz);
      }
      if (L.t_specular >= 0) storeTerm(&out.values[size_t(L.t_specular)][4 * i0], m, d.tr, d.tg, d.tb, d.alpha);
    } else {
      for (size_t j = 0; j < m; ++j) d.tr[j] = T(0), d.tg[j] = T(0), d.tb[j] = T(0);
    }
    if (plan.separate_specular) {
      for (size_t j = 0; j < m; ++j) {
        d.sex[j] = d.sex[j] + d.tr[j];
        d.sey[j] = d.sey[j] + d.tg[j];
        d.sez[j] = d.sez[j] + d.tb[j];
      }
    } else {
      for (size_t j = 0; j < m; ++j) {
        d.prx[j] = d.prx[j] + d.tr[j];
        d.pry[j] = d.pry[j] + d.tg[j];
        d.prz[j] = d.prz[j] + d.tb[j];
      }
    }
  }

  // The Sum: clamp(clamp(c_pri) + clamp(c_sec)) with the clamped alpha, or unclamped.
  if (plan.clamp) {
    auto c01 = [](T v) {
      const T lo = v < T(0) ? T(0) : v;  // glm::max(v, 0)
      return T(1) < lo ? T(1) : lo;       // glm::min(., 1)
    };
    for (size_t j = 0; j < m; ++j) {
      d.tr[j] = c01(c01(d.prx[j]) + c01(d.sex[j]));
      d.tg[j] = c01(c01(d.pry[j]) + c01(d.sey[j]));
      d.tb[j] = c01(c01(d.prz[j]) + c01(d.sez[j]));
      const T a = d.alpha[j];
      d.fac[j] = a < T(0) ? T(0) : (T(1) < a ? T(1) : a);  // std::clamp
    }
  } else {
    for (size_t j = 0; j < m; ++j) {
      d.tr[j] = d.prx[j] + d.sex[j];
      d.tg[j] = d.pry[j] + d.sey[j];
      d.tb[j] = d.prz[j] + d.sez[j];
      d.fac[j] = d.alpha[j];
    }
  }
  if (in.t_sum >= 0) storeTerm(&out.values[size_t(in.t_sum)][4 * i0], m, d.tr, d.tg, d.tb, d.fac);
  for (int t : in.t_zero) {
    T* __restrict dst = &out.values[size_t(t)][4 * i0];
    for (size_t j = 0; j < m; ++j) dst[4 * j + 3] = d.alpha[j];
  }
}

template <class T>
[[gnu::always_inline]] inline void kernelRangeT(const KernelInput<T>& in, size_t begin, size_t end) {
  BlockData<T> d{};  // zeroed once: sqrtInPlace may read past m in a short block
  for (size_t i = begin; i < end; i += B) kernelBlock(in, d, i, std::min(B, end - i));
}

// The double and float kernels twice: AVX2 (4 doubles, 8 floats per instruction) and
// the x86-64 baseline, chosen when the program loads. AVX2 implies no FMA, so no
// multiply-add is fused and the results are the baseline's, bit for bit.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define GLP_KERNEL_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define GLP_KERNEL_CLONES
#endif

GLP_KERNEL_CLONES void kernelRange(const KernelInput<double>& in, size_t begin, size_t end) {
  kernelRangeT(in, begin, end);
}
GLP_KERNEL_CLONES void kernelRange(const KernelInput<float>& in, size_t begin, size_t end) {
  kernelRangeT(in, begin, end);
}
void kernelRange(const KernelInput<long double>& in, size_t begin, size_t end) { kernelRangeT(in, begin, end); }

}  // namespace

const char* evaluateKernelIsa() {
#if defined(__x86_64__) && defined(__GNUC__)
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2") ? "avx2" : "sse2";
#else
  return "generic";
#endif
}

template <class T>
SampleEvaluation<T> evaluateSamples(const LightingState& state, const dmat4& eyeFromObject,
                                    const SampleSet& s, unsigned threads) {
  const Plan<T> plan = makePlan<T>(state, eyeFromObject);
  const size_t n = s.size();
  SampleEvaluation<T> out = allocateOutput<T>(state, plan, n);
  const KernelInput<T> in = makeKernelInput(plan, s, out);
  // Parts of 32 blocks (2048 samples), taken by whichever thread is free: a thread
  // the scheduler holds back does not hold the others up.
  constexpr size_t kPart = 32 * B;
  const size_t parts = (n + kPart - 1) / kPart;
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  threads = unsigned(std::min<size_t>(threads, std::max<size_t>(1, parts)));
  const std::function<void(size_t)> part = [&](size_t k) {
    kernelRange(in, k * kPart, std::min(n, (k + 1) * kPart));
  };
  if (threads <= 1) {
    for (size_t k = 0; k < parts; ++k) part(k);
  } else {
    detail::runOnPool(threads, parts, part);
  }
  return out;
}

template <class T>
SampleEvaluation<T> evaluateSamplesPerSample(const LightingState& state, const dmat4& eyeFromObject,
                                             const SampleSet& s) {
  const Plan<T> plan = makePlan<T>(state, eyeFromObject);
  const size_t n = s.size();
  SampleEvaluation<T> out = allocateOutput<T>(state, plan, n);
  for (size_t i = 0; i < n; ++i) {
    const vec3<T> p(T(s.pos_obj[0][i]), T(s.pos_obj[1][i]), T(s.pos_obj[2][i]));
    const vec3<T> nn(T(s.nrm_obj[0][i]), T(s.nrm_obj[1][i]), T(s.nrm_obj[2][i]));
    const vec4<T> c(T(s.color[0][i]), T(s.color[1][i]), T(s.color[2][i]), T(s.color[3][i]));
    const Lit<T> lit = evaluate(plan, p, nn, c, s.front_facing[i] != 0);
    for (size_t t = 0; t < out.terms.size(); ++t) {
      const TermId& id = out.terms[t];
      vec3<T> v(0);
      switch (id.kind) {
        case TermKind::Emission: v = lit.emission; break;
        case TermKind::SceneAmbient: v = lit.scene_ambient; break;
        case TermKind::Ambient: v = lit.light[id.light].ambient; break;
        case TermKind::Diffuse: v = lit.light[id.light].diffuse; break;
        case TermKind::Specular: v = lit.light[id.light].specular; break;
        case TermKind::Sum: v = vec3<T>(lit.color); break;
      }
      T* dst = &out.values[t][4 * i];
      dst[0] = v.x; dst[1] = v.y; dst[2] = v.z;
      dst[3] = id.kind == TermKind::Sum ? lit.color.w : lit.primary.w;
    }
    for (size_t l = 0; l < plan.lights.size(); ++l) {
      const LightEval<T>& e = lit.light[plan.lights[l].index];
      out.n_dot_vp[l][i] = e.n_dot_vp;
      out.n_dot_h[l][i] = e.n_dot_h;
      out.spot_cos[l][i] = glm::dot(-e.vp, plan.lights[l].spot_dir_eye);
    }
  }
  return out;
}

template SampleEvaluation<float> evaluateSamples<float>(const LightingState&, const dmat4&, const SampleSet&, unsigned);
template SampleEvaluation<double> evaluateSamples<double>(const LightingState&, const dmat4&, const SampleSet&, unsigned);
template SampleEvaluation<long double> evaluateSamples<long double>(const LightingState&, const dmat4&, const SampleSet&, unsigned);
template SampleEvaluation<float> evaluateSamplesPerSample<float>(const LightingState&, const dmat4&, const SampleSet&);
template SampleEvaluation<double> evaluateSamplesPerSample<double>(const LightingState&, const dmat4&, const SampleSet&);
template SampleEvaluation<long double> evaluateSamplesPerSample<long double>(const LightingState&, const dmat4&, const SampleSet&);

}  // namespace glp::ref
