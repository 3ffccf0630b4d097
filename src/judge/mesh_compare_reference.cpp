// Mesh mode, the reference side (mesh_compare.hpp): the pixels, the per-pixel and the
// Gouraud reference and their tolerances. The comparison is mesh_compare.cpp.
#include "judge/mesh_compare.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>

#include "judge/evaluate.hpp"
#include "reference/lighting.hpp"
#include "reference/samples.hpp"

namespace glp {

namespace {

using namespace mesh_tolerance_constants;
using nlohmann::json;
constexpr double u = kUnitRoundoff;

/// Whether a term's values ([4*sample]) are one value everywhere, up to the last bits a
/// double interpolation of equal corner values leaves.
bool constantOverMesh(const std::vector<double>& v) {
  for (size_t c = 0; c < 4 && c < v.size(); ++c)
    for (size_t i = c; i < v.size(); i += 4)
      if (!(std::abs(v[i] - v[c]) <= 1e-12 * std::max(1.0, std::abs(v[c])))) return false;
  return true;
}

/// Canonical id per mesh vertex: vertices with the same position, normal and colour
/// light the same, so triangles sharing such a vertex join without a colour step.
std::vector<uint32_t> weldVertices(const Mesh& m) {
  const size_t n = m.positions.size();
  const bool has_normals = m.normals.size() == n, has_colors = m.colors.size() == n;
  std::map<std::array<float, 10>, uint32_t> seen;
  std::vector<uint32_t> id(n);
  for (size_t v = 0; v < n; ++v) {
    std::array<float, 10> key{};
    for (int k = 0; k < 3; ++k) key[k] = m.positions[v][k];
    for (int k = 0; k < 3; ++k) key[3 + k] = has_normals ? m.normals[v][k] : 0.0f;
    for (int k = 0; k < 4; ++k) key[6 + k] = has_colors ? m.colors[v][k] : 1.0f;
    id[v] = seen.emplace(key, uint32_t(v)).first->second;
  }
  return id;
}

bool shareVertex(const Mesh& m, const std::vector<uint32_t>& weld, uint32_t t1, uint32_t t2) {
  if (t1 == t2) return true;
  const glm::uvec3 a = m.triangles[t1], b = m.triangles[t2];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (weld[a[i]] == weld[b[j]]) return true;
  return false;
}

/// Every mesh vertex lit in double, front (and back when two-sided).
struct VertexLighting {
  size_t nv = 0;
  bool two = false;
  SampleSet set;
  ref::SampleEvaluation<double> ev;
  std::vector<glm::dvec4> P;  // primary (rgb, lit alpha) as the Sum interpolates it
  std::vector<glm::dvec3> S;  // secondary
  size_t index(uint32_t v, bool front) const { return two && !front ? v + nv : v; }
};

VertexLighting lightVertices(const Scene& sc, const ref::Plan<double>& plan) {
  VertexLighting vl;
  const Mesh& m = sc.mesh;
  vl.nv = m.positions.size();
  vl.two = plan.two_side;
  const size_t count = vl.two ? 2 * vl.nv : vl.nv;
  const bool has_normals = m.normals.size() == vl.nv, has_colors = m.colors.size() == vl.nv;
  SampleSet& s = vl.set;
  s.width = sc.width;
  s.height = sc.height;
  s.resize(count);
  for (size_t i = 0; i < count; ++i) {
    const size_t v = i % std::max<size_t>(vl.nv, 1);
    s.px[i] = s.py[i] = 0;
    for (int k = 0; k < 3; ++k) {
      s.pos_obj[k][i] = s.tri_a_obj[k][i] = s.tri_b_obj[k][i] = m.positions[v][k];
      s.nrm_obj[k][i] = has_normals ? m.normals[v][k] : 0.0f;
    }
    for (int k = 0; k < 4; ++k) s.color[k][i] = has_colors ? m.colors[v][k] : 1.0f;
    s.front_facing[i] = i < vl.nv ? 1 : 0;
    s.triangle[i] = 0;
    for (int k = 0; k < 3; ++k) s.bary[k][i] = k == 0 ? 1.0 : 0.0;
  }
  vl.ev = ref::evaluateSamples<double>(sc.state, sc.eyeFromObject, s);
  vl.P.resize(count);
  vl.S.resize(count);
  for (size_t i = 0; i < count; ++i) {
    const glm::dvec3 p(s.pos_obj[0][i], s.pos_obj[1][i], s.pos_obj[2][i]);
    const glm::dvec3 n(s.nrm_obj[0][i], s.nrm_obj[1][i], s.nrm_obj[2][i]);
    const glm::dvec4 c(s.color[0][i], s.color[1][i], s.color[2][i], s.color[3][i]);
    const ref::Lit<double> lit = ref::evaluate(plan, p, n, c, s.front_facing[i] != 0);
    if (plan.clamp) {
      // GL_CLAMP_VERTEX_COLOR: primary and secondary are clamped apart at the vertex.
      vl.P[i] = glm::clamp(lit.primary, 0.0, 1.0);
      vl.S[i] = glm::clamp(lit.secondary, 0.0, 1.0);
    } else {
      vl.P[i] = lit.primary;
      vl.S[i] = lit.secondary;
    }
  }
  return vl;
}

/// The Gouraud reference at the samples `ps` ([term][4*sample]); `vmax` (optional)
/// gets max_k |vertex value| per term and channel.
std::vector<std::vector<double>> gouraudAt(const SampleSet& ps, const Mesh& m, const VertexLighting& vl,
                                           const std::vector<TermId>& terms, bool clamp) {
  const size_t n = ps.size();
  std::vector<std::vector<double>> g(terms.size(), std::vector<double>(4 * n, 0.0));
  for (size_t i = 0; i < n; ++i) {
    const glm::uvec3 tri = m.triangles[ps.triangle[i]];
    const bool front = ps.front_facing[i] != 0;
    size_t idx[3];
    for (int k = 0; k < 3; ++k) idx[k] = vl.index(tri[k], front);
    const double b[3] = {ps.bary[0][i], ps.bary[1][i], ps.bary[2][i]};
    for (size_t t = 0; t < terms.size(); ++t) {
      double* dst = &g[t][4 * i];
      if (terms[t].kind != TermKind::Sum) {
        const std::vector<double>& v = vl.ev.values[t];
        for (int c = 0; c < 4; ++c) {
          double acc = 0;
          for (int k = 0; k < 3; ++k) acc += b[k] * v[4 * idx[k] + c];
          dst[c] = acc;
        }
        continue;
      }
      // GL's colour path: interpolate primary and secondary, add, fragment clamp.
      glm::dvec4 P(0);
      glm::dvec3 S(0);
      for (int k = 0; k < 3; ++k) {
        P += b[k] * vl.P[idx[k]];
        S += b[k] * vl.S[idx[k]];
      }
      glm::dvec3 rgb = glm::dvec3(P) + S;
      if (clamp) rgb = glm::clamp(rgb, 0.0, 1.0);
      dst[0] = rgb.x;
      dst[1] = rgb.y;
      dst[2] = rgb.z;
      dst[3] = P.w;
    }
  }
  return g;
}

/// Window position and 1/w of every mesh vertex, as GL's viewport transform gives them.
struct WindowVertex {
  double x = 0, y = 0, q = 0;
};

/// Forward-error bound of a float plane-equation interpolator at window point (x, y):
/// the plane through (X_k, Y_k, f_k) evaluated as a0 + fx·x + fy·y with its origin at
/// window (0, 0), where a0, fx, fy were solved in float from the vertices. Returns
/// the magnitude M with |error| ≤ kInterpUnits·u·M: |a0| + |fx·x| + |fy·y| (the
/// evaluation) plus Σ|f_k| times the lever of the coefficients' own error,
/// (|x−X0|(|e1y|+|e2y|) + |y−Y0|(|e1x|+|e2x|)) / |area|.
struct PlaneBound {
  double X0, Y0, e1x, e1y, e2x, e2y, area, lever, x, y;
  PlaneBound(const WindowVertex* v, double px, double py)
      : X0(v[0].x), Y0(v[0].y), e1x(v[1].x - v[0].x), e1y(v[1].y - v[0].y), e2x(v[2].x - v[0].x),
        e2y(v[2].y - v[0].y), area(e1x * e2y - e2x * e1y), x(px), y(py) {
    lever = (std::abs(x - X0) * (std::abs(e1y) + std::abs(e2y)) + std::abs(y - Y0) * (std::abs(e1x) + std::abs(e2x))) /
            std::abs(area);
  }
  double magnitude(double f0, double f1, double f2) const {
    const double fx = ((f1 - f0) * e2y - (f2 - f0) * e1y) / area;
    const double fy = ((f2 - f0) * e1x - (f1 - f0) * e2x) / area;
    const double a0 = f0 - fx * X0 - fy * Y0;
    return std::abs(a0) + std::abs(fx * x) + std::abs(fy * y) + (std::abs(f0) + std::abs(f1) + std::abs(f2)) * lever;
  }
};

/// Samples-mode input error, in u, that the samples-mode tolerance model charges the
/// lighting inputs (transform + normalize, tolerance_constants).
constexpr double kSamplesInputUnits = tolerance_constants::kTransform + tolerance_constants::kNormRadial;

/// Perspective-correct interpolation c = (c/w)(x,y) / (1/w)(x,y) in float: both planes
/// round by PlaneBound, the division by 2.5 ULP:
///   |δc| ≤ kInterpUnits·u·(M(c/w) + |c|·M(1/w)) / (1/w) + 5u·|c|.
/// `rounding` gets that bound for the Gouraud colours ([term][4*sample]; the Sum adds the
/// primary's and the secondary's); `input_factor` the per-fragment lighting factor
/// 1 + ε/kSamplesInputUnits, ε (in u) the larger relative bound of the interpolated
/// eye-space position and normal.
void interpolationRounding(const Scene& sc, const SampleSet& ps, const VertexLighting& vl,
                           const std::vector<TermId>& terms, std::vector<std::vector<float>>& rounding,
                           std::vector<float>& input_factor) {
  const Mesh& m = sc.mesh;
  const size_t n = ps.size();
  const glm::dmat4 clipFromObject = sc.clipFromEye * sc.eyeFromObject;
  std::vector<WindowVertex> wv(m.positions.size());
  for (size_t v = 0; v < wv.size(); ++v) {
    const glm::dvec4 c = clipFromObject * glm::dvec4(glm::dvec3(m.positions[v]), 1.0);
    wv[v] = {(c.x / c.w + 1) * 0.5 * sc.width, (c.y / c.w + 1) * 0.5 * sc.height, 1.0 / c.w};
  }
  const glm::dmat3 m3(sc.eyeFromObject);
  const double m3norm = std::sqrt(glm::dot(m3[0], m3[0]) + glm::dot(m3[1], m3[1]) + glm::dot(m3[2], m3[2]));
  const bool has_normals = m.normals.size() == m.positions.size();
  rounding.assign(terms.size(), std::vector<float>(4 * n, 0.0f));
  input_factor.assign(n, 1.0f);
  for (size_t i = 0; i < n; ++i) {
    const glm::uvec3 tri = m.triangles[ps.triangle[i]];
    const WindowVertex v[3] = {wv[tri[0]], wv[tri[1]], wv[tri[2]]};
    const PlaneBound pb(v, ps.px[i] + ps.offset_x, ps.py[i] + ps.offset_y);
    const double b[3] = {ps.bary[0][i], ps.bary[1][i], ps.bary[2][i]};
    // 1/w at the pixel from the perspective-correct barycentrics: q = 1 / Σ b_k w_k.
    const double q = 1.0 / (b[0] / v[0].q + b[1] / v[1].q + b[2] / v[2].q);
    const double Mq = pb.magnitude(v[0].q, v[1].q, v[2].q);
    auto bound = [&](double f0, double f1, double f2) {
      const double c = b[0] * f0 + b[1] * f1 + b[2] * f2;
      const double Mp = pb.magnitude(f0 * v[0].q, f1 * v[1].q, f2 * v[2].q);
      return kInterpUnits * u * (Mp + std::abs(c) * Mq) / q + 5 * u * std::abs(c);
    };
    const bool front = ps.front_facing[i] != 0;
    size_t idx[3];
    for (int k = 0; k < 3; ++k) idx[k] = vl.index(tri[k], front);
    for (size_t t = 0; t < terms.size(); ++t) {
      float* dst = &rounding[t][4 * i];
      if (terms[t].kind != TermKind::Sum) {
        const std::vector<double>& val = vl.ev.values[t];
        for (int c = 0; c < 4; ++c)
          dst[c] = float(bound(val[4 * idx[0] + c], val[4 * idx[1] + c], val[4 * idx[2] + c]));
        continue;
      }
      for (int c = 0; c < 3; ++c)
        dst[c] = float(bound(vl.P[idx[0]][c], vl.P[idx[1]][c], vl.P[idx[2]][c]) +
                       bound(vl.S[idx[0]][c], vl.S[idx[1]][c], vl.S[idx[2]][c]));
      dst[3] = float(bound(vl.P[idx[0]].w, vl.P[idx[1]].w, vl.P[idx[2]].w));
    }
    // Per fragment: the interpolated object-space position and normal.
    double dp = 0, dn = 0;
    glm::dvec3 p(0), nn(0);
    for (int c = 0; c < 3; ++c) {
      const double p0 = m.positions[tri[0]][c], p1 = m.positions[tri[1]][c], p2 = m.positions[tri[2]][c];
      dp += bound(p0, p1, p2);
      p[c] = b[0] * p0 + b[1] * p1 + b[2] * p2;
      if (has_normals) {
        const double n0 = m.normals[tri[0]][c], n1 = m.normals[tri[1]][c], n2 = m.normals[tri[2]][c];
        dn += bound(n0, n1, n2);
        nn[c] = b[0] * n0 + b[1] * n1 + b[2] * n2;
      }
    }
    const double veye = glm::length(glm::dvec3(sc.eyeFromObject * glm::dvec4(p, 1.0)));
    const double eps_p = veye > 0 ? m3norm * dp / veye : 0;
    const double nl = glm::length(nn);
    const double eps_n = nl > 0 ? dn / nl : 0;
    input_factor[i] = float(1 + std::max(eps_p, eps_n) / (kSamplesInputUnits * u));
  }
}

std::vector<int32_t> pixelMap(const SampleSet& s) {
  std::vector<int32_t> m(size_t(s.width) * size_t(s.height), -1);
  for (size_t i = 0; i < s.size(); ++i) m[size_t(s.py[i]) * size_t(s.width) + size_t(s.px[i])] = int32_t(i);
  return m;
}

}  // namespace

MeshReference buildMeshReference(const Scene& scene) {
  const auto t0 = std::chrono::steady_clock::now();
  MeshReference r;
  const Mesh& mesh = scene.mesh;
  r.width = scene.width;
  r.height = scene.height;
  r.vertices = mesh.positions.size();
  r.triangles = mesh.triangles.size();
  r.pixels = rasterizeSamplesAt(mesh, scene.eyeFromObject, scene.clipFromEye, scene.width, scene.height,
                                kPixelCentre, kPixelCentre, scene.state.front_face_cw);
  r.sample_of_pixel = pixelMap(r.pixels);
  r.terms = activeTerms(scene.state);
  r.per_pixel = ref::evaluateSamples<double>(scene.state, scene.eyeFromObject, r.pixels);
  const ref::Plan<double> plan = ref::makePlan<double>(scene.state, scene.eyeFromObject);
  const VertexLighting vl = lightVertices(scene, plan);
  r.lit_vertices = vl.set.size();
  r.gouraud = gouraudAt(r.pixels, mesh, vl, r.terms, plan.clamp);
  interpolationRounding(scene, r.pixels, vl, r.terms, r.rounding_gouraud, r.per_fragment_factor);
  r.pixel_tolerance = deriveTolerances(scene, r.pixels, r.per_pixel);
  r.vertex_tolerance = deriveTolerances(scene, vl.set, vl.ev);
  const std::vector<uint32_t> weld = weldVertices(mesh);

  const size_t n = r.pixels.size(), nt = r.terms.size();
  // Δ_i: the largest move along x and along y, per kind.
  std::vector<std::vector<float>> dx_pp(nt, std::vector<float>(4 * n, 0.0f)), dy_pp = dx_pp, dx_g = dx_pp,
                                                                               dy_g = dx_pp;
  r.near_edge.assign(n, 0);
  r.coverage_ambiguous.assign(r.sample_of_pixel.size(), 0);
  const double d = kPositionPx;
  const std::array<std::array<double, 2>, 4> moves{{{d, 0}, {-d, 0}, {0, d}, {0, -d}}};
  for (const auto& mv : moves) {
    const SampleSet ps = rasterizeSamplesAt(mesh, scene.eyeFromObject, scene.clipFromEye, scene.width,
                                            scene.height, kPixelCentre + mv[0], kPixelCentre + mv[1],
                                            scene.state.front_face_cw);
    const std::vector<int32_t> map = pixelMap(ps);
    const ref::SampleEvaluation<double> ev = ref::evaluateSamples<double>(scene.state, scene.eyeFromObject, ps);
    const std::vector<std::vector<double>> g = gouraudAt(ps, mesh, vl, r.terms, plan.clamp);
    auto& acc_pp = mv[0] != 0 ? dx_pp : dy_pp;
    auto& acc_g = mv[0] != 0 ? dx_g : dy_g;
    for (size_t p = 0; p < map.size(); ++p) {
      const int32_t i = r.sample_of_pixel[p], j = map[p];
      if ((i >= 0) != (j >= 0)) r.coverage_ambiguous[p] = 1;
      if (i < 0) continue;
      if (j < 0 || r.pixels.front_facing[size_t(i)] != ps.front_facing[size_t(j)] ||
          !shareVertex(mesh, weld, r.pixels.triangle[size_t(i)], ps.triangle[size_t(j)])) {
        r.near_edge[size_t(i)] = 1;
        continue;
      }
      for (size_t t = 0; t < nt; ++t) {
        for (int c = 0; c < 4; ++c) {
          const size_t a = 4 * size_t(i) + size_t(c), b = 4 * size_t(j) + size_t(c);
          const double e_pp = std::abs(ev.values[t][b] - r.per_pixel.values[t][a]);
          const double e_g = std::abs(g[t][b] - r.gouraud[t][a]);
          if (e_pp > acc_pp[t][a]) acc_pp[t][a] = float(e_pp);
          if (e_g > acc_g[t][a]) acc_g[t][a] = float(e_g);
        }
      }
    }
  }

  r.shift_per_pixel.assign(nt, std::vector<float>(4 * n, 0.0f));
  r.shift_gouraud = r.shift_per_pixel;
  r.tol_per_pixel = r.shift_per_pixel;
  r.tol_gouraud = r.shift_per_pixel;
  r.amb_per_pixel.assign(nt, std::vector<uint8_t>(n, 0));
  r.amb_gouraud = r.amb_per_pixel;
  for (size_t t = 0; t < nt; ++t) {
    const ToleranceInfo& tp = r.pixel_tolerance.terms[t];
    const ToleranceInfo& tv = r.vertex_tolerance.terms[t];
    // Near an edge GL may show another triangle's value; where the term has one value
    // over the whole mesh, every triangle shows it and the pixel is judged.
    const bool varies = !constantOverMesh(r.per_pixel.values[t]) || !constantOverMesh(r.gouraud[t]);
    for (size_t i = 0; i < n; ++i) {
      const glm::uvec3 tri = mesh.triangles[r.pixels.triangle[i]];
      const bool front = r.pixels.front_facing[i] != 0;
      uint8_t amb_v = 0;
      for (int k = 0; k < 3; ++k) amb_v |= r.vertex_tolerance.ambiguous[t][vl.index(tri[k], front)];
      const uint8_t edge = r.near_edge[i] && varies ? kMeshNearEdge : uint8_t(0);
      r.amb_per_pixel[t][i] = r.pixel_tolerance.ambiguous[t][i] | edge;
      r.amb_gouraud[t][i] = amb_v | edge;
      for (int c = 0; c < 4; ++c) {
        const size_t a = 4 * i + size_t(c);
        r.shift_per_pixel[t][a] = dx_pp[t][a] + dy_pp[t][a];
        r.shift_gouraud[t][a] = dx_g[t][a] + dy_g[t][a];
        r.tol_per_pixel[t][a] = float(r.per_fragment_factor[i] * tp.abs[size_t(c)] + r.shift_per_pixel[t][a]);
        r.tol_gouraud[t][a] = float(tv.abs[size_t(c)] + r.rounding_gouraud[t][a] + r.shift_gouraud[t][a]);
      }
    }
  }
  r.reference_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace glp
