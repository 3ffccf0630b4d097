// Mesh mode: the reference side and the comparison (mesh_compare.hpp); the text and
// JSON are report/mesh_report.cpp.
#include "judge/mesh_compare.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "core/format.hpp"
#include "judge/evaluate.hpp"
#include "reference/lighting.hpp"
#include "reference/samples.hpp"

namespace glp {

namespace {

using namespace mesh_tolerance_constants;
using nlohmann::json;
constexpr double u = kUnitRoundoff;

int channelCount(const TermId& t) { return t.kind == TermKind::Sum ? 4 : 3; }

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
                                kPixelCentre, kPixelCentre);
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
                                            scene.height, kPixelCentre + mv[0], kPixelCentre + mv[1]);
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

namespace {

void addError(MeshErrorStats& s, double& sum2, double value, double reference, double tol, bool judged,
              int x, int y, int c) {
  if (!std::isfinite(reference)) return;  // unspecified reference: not counted
  if (!std::isfinite(value)) {
    if (std::isnan(value)) ++s.nan_count;
    else ++s.inf_count;
    if (!s.worst_valid || std::isfinite(s.worst_value)) {
      s.worst_valid = true;
      s.worst_x = x, s.worst_y = y, s.worst_channel = c;
      s.worst_value = value, s.worst_reference = reference, s.worst_tolerance = tol;
    }
    return;
  }
  const double err = std::abs(value - reference);
  ++s.counted;
  sum2 += err * err;
  if (judged) {
    if (err > tol) ++s.over;
    if (tol > 0) s.max_ratio = std::max(s.max_ratio, err / tol);
    else if (err > 0) s.max_ratio = INFINITY;
  }
  if (err > s.max_abs || !s.worst_valid) {
    if (s.worst_valid && !std::isfinite(s.worst_value)) {  // keep the first NaN/Inf as the worst
      s.max_abs = std::max(s.max_abs, err);
      return;
    }
    s.max_abs = std::max(s.max_abs, err);
    s.worst_valid = true;
    s.worst_x = x, s.worst_y = y, s.worst_channel = c;
    s.worst_value = value, s.worst_reference = reference, s.worst_tolerance = tol;
  }
}


}  // namespace

MeshComparison compareMesh(const MeshReference& ref, const MeshRenderOutput& out, const std::string& backend_id) {
  MeshComparison mc;
  mc.backend = backend_id;
  mc.renderer = out.renderer;
  mc.version = out.version;
  mc.per_fragment = out.per_fragment;
  mc.judged_against = out.per_fragment ? "per_pixel" : "gouraud";
  mc.setup_ms = out.setup_ms;
  mc.render_ms = out.render_ms;
  mc.readback_ms = out.readback_ms;
  const size_t npx = size_t(ref.width) * size_t(ref.height);

  std::string bad;
  if (out.width != ref.width || out.height != ref.height)
    bad = "render is " + std::to_string(out.width) + "x" + std::to_string(out.height) + ", the scene " +
          std::to_string(ref.width) + "x" + std::to_string(ref.height);
  else if (out.passes.size() != ref.terms.size())
    bad = std::to_string(out.passes.size()) + " passes for " + std::to_string(ref.terms.size()) + " terms";
  else if (out.coverage.size() != npx)
    bad = "coverage of " + std::to_string(out.coverage.size()) + " pixels for " + std::to_string(npx);
  for (size_t k = 0; bad.empty() && k < out.passes.size(); ++k)
    if (out.passes[k].size() != 4 * npx)
      bad = "pass " + std::to_string(k) + " holds " + std::to_string(out.passes[k].size()) + " floats, not " +
            std::to_string(4 * npx);
  if (!bad.empty()) {
    mc.status = Outcome::Fail;
    mc.reason = bad;
    mc.coverage_status = Outcome::Fail;
    for (const TermId& t : ref.terms) {
      MeshTermComparison tc;
      tc.term = t;
      tc.channel_count = channelCount(t);
      tc.status = Outcome::Fail;
      tc.reason = bad;
      mc.terms.push_back(tc);
    }
    return mc;
  }

  // Coverage.
  for (size_t p = 0; p < npx; ++p) {
    const bool rc = ref.sample_of_pixel[p] >= 0, gc = out.coverage[p] != 0;
    mc.ref_covered += rc;
    mc.gl_covered += gc;
    mc.both += rc && gc;
    mc.only_ref += rc && !gc;
    mc.only_gl += gc && !rc;
    if (rc != gc && !ref.coverage_ambiguous[p]) ++mc.unexplained;
  }
  mc.mismatch_fraction = mc.ref_covered ? double(mc.only_gl + mc.only_ref) / double(mc.ref_covered)
                                        : (mc.only_gl ? 1.0 : 0.0);
  if (double(mc.unexplained) > kMaxUnexplainedCoverage * double(mc.ref_covered))
    mc.coverage_status = Outcome::Fail;

  // Terms.
  const size_t n = ref.pixels.size();
  bool any_fail = false;
  for (size_t t = 0; t < ref.terms.size(); ++t) {
    MeshTermComparison tc;
    tc.term = ref.terms[t];
    tc.channel_count = channelCount(tc.term);
    const int cc = tc.channel_count;
    const auto& J = out.per_fragment ? ref.per_pixel.values[t] : ref.gouraud[t];
    const auto& O = out.per_fragment ? ref.gouraud[t] : ref.per_pixel.values[t];
    const auto& tol = out.per_fragment ? ref.tol_per_pixel[t] : ref.tol_gouraud[t];
    const auto& shift = out.per_fragment ? ref.shift_per_pixel[t] : ref.shift_gouraud[t];
    const auto& amb = out.per_fragment ? ref.amb_per_pixel[t] : ref.amb_gouraud[t];
    const std::vector<float>& img = out.passes[t];
    double s2j = 0, s2o = 0;
    for (size_t i = 0; i < n; ++i) {
      const int x = ref.pixels.px[i], y = ref.pixels.py[i];
      const size_t p = size_t(y) * size_t(ref.width) + size_t(x);
      if (!out.coverage[p]) continue;
      if (amb[i]) {
        // Either side of a step, or another triangle, is legal there, but a non-number is
        // not, except where a light factor leaves the float range (GL 2.1 §2.1.1).
        if (!(amb[i] & kFloatRange))
          for (int c = 0; c < cc; ++c) {
            const double v = img[4 * p + size_t(c)];
            if (!std::isfinite(v)) addError(tc.judged_error, s2j, v, J[4 * i + size_t(c)], tol[4 * i + size_t(c)], true, x, y, c);
          }
        if (amb[i] & kMeshNearEdge) ++tc.ambiguous_edge;
        else ++tc.ambiguous_lighting;
        continue;
      }
      ++tc.judged;
      for (int c = 0; c < cc; ++c) {
        const size_t a = 4 * i + size_t(c);
        const double v = img[4 * p + size_t(c)];
        tc.tolerance_max = std::max(tc.tolerance_max, double(tol[a]));
        tc.tolerance_shift_max = std::max(tc.tolerance_shift_max, double(shift[a]));
        tc.tolerance_lighting = std::max(tc.tolerance_lighting, double(tol[a]) - double(shift[a]));
        addError(tc.judged_error, s2j, v, J[a], tol[a], true, x, y, c);
        addError(tc.other_error, s2o, v, O[a], 0, false, x, y, c);
      }
    }
    if (tc.judged_error.counted) tc.judged_error.rms = std::sqrt(s2j / double(tc.judged_error.counted));
    if (tc.other_error.counted) tc.other_error.rms = std::sqrt(s2o / double(tc.other_error.counted));
    const MeshErrorStats& e = tc.judged_error;
    if (n > 0 && mc.both == 0) {
      tc.status = Outcome::Fail;
      tc.reason = "the GL drew none of the reference's " + std::to_string(n) + " pixels";
    } else if (e.nan_count || e.inf_count) {
      tc.status = Outcome::Fail;
      tc.reason = std::to_string(e.nan_count) + " NaN and " + std::to_string(e.inf_count) +
                  " Inf where the " + mc.judged_against + " reference is finite";
    } else if (e.over) {
      tc.status = Outcome::Fail;
      tc.reason = std::to_string(e.over) + " values over tolerance against the " + mc.judged_against +
                  " reference; worst at (" + std::to_string(e.worst_x) + ", " + std::to_string(e.worst_y) + ") " +
                  std::string(1, "RGBA"[e.worst_channel]) + ": " + fmt::formatted(e.worst_value, "%.9g") + " vs " +
                  fmt::formatted(e.worst_reference, "%.9g") + " (tolerance " + fmt::formatted(e.worst_tolerance) + ")";
    }
    any_fail = any_fail || tc.status == Outcome::Fail;
    mc.terms.push_back(std::move(tc));
  }
  if (mc.coverage_status == Outcome::Fail) {
    mc.status = Outcome::Fail;
    mc.reason = "coverage: " + std::to_string(mc.unexplained) +
                " pixels covered by one side only, away from any edge";
  } else if (any_fail) {
    mc.status = Outcome::Fail;
  }
  return mc;
}

std::vector<MeshInterpolationError> referenceInterpolationError(const MeshReference& ref) {
  std::vector<MeshInterpolationError> out;
  const size_t n = ref.pixels.size();
  for (size_t t = 0; t < ref.terms.size(); ++t) {
    MeshInterpolationError e;
    e.term = ref.terms[t];
    const int cc = channelCount(e.term);
    double s2 = 0;
    for (size_t i = 0; i < n; ++i) {
      if (ref.near_edge[i]) continue;
      for (int c = 0; c < cc; ++c) {
        const size_t a = 4 * i + size_t(c);
        const double g = ref.gouraud[t][a], p = ref.per_pixel.values[t][a];
        if (!std::isfinite(g) || !std::isfinite(p)) continue;
        const double err = std::abs(g - p);
        ++e.counted;
        s2 += err * err;
        if (err > e.max_abs || e.worst_x < 0) {
          e.max_abs = std::max(e.max_abs, err);
          e.worst_x = ref.pixels.px[i];
          e.worst_y = ref.pixels.py[i];
        }
      }
    }
    if (e.counted) e.rms = std::sqrt(s2 / double(e.counted));
    out.push_back(e);
  }
  return out;
}

MeshCaseResult checkSceneMesh(const Scene& scene, const std::vector<Backend*>& backends, MeshCheckData* data) {
  MeshCheckData local;
  MeshCheckData& d = data ? *data : local;
  d.reference = buildMeshReference(scene);
  const MeshReference& ref = d.reference;
  MeshCaseResult cr;
  cr.scene_name = scene.name;
  cr.scene_path = scene.source_path;
  cr.width = scene.width;
  cr.height = scene.height;
  cr.pixels = ref.pixels.size();
  cr.vertices = ref.vertices;
  cr.triangles = ref.triangles;
  for (uint8_t e : ref.near_edge) cr.near_edge += e;
  cr.reference_ms = ref.reference_ms;
  cr.interpolation = referenceInterpolationError(ref);
  const std::vector<Pass> passes = makePasses(scene.state);

  auto notCompared = [&](Backend* b, Status s, const std::string& why) {
    MeshComparison mc;
    mc.backend = b->id();
    mc.description = b->description();
    mc.status = s;
    mc.reason = why;
    mc.coverage_status = s;
    return mc;
  };
  for (Backend* b : backends) {
    Attempt<MeshRenderOutput> at =
        attemptRender<MeshRenderOutput>(*b, scene, [&] { return b->renderMesh(scene, passes); });
    if (!at.rendered()) {
      cr.evaluators.push_back(notCompared(b, at.outcome, at.reason));
      continue;
    }
    MeshComparison mc = compareMesh(ref, *at.output, b->id());
    mc.description = b->description();
    cr.evaluators.push_back(std::move(mc));
    d.outputs.emplace_back(b->id(), std::move(*at.output));
  }
  return cr;
}

Outcome meshOverallOutcome(const std::vector<MeshCaseResult>& cases) {
  bool any_pass = false;
  for (const auto& c : cases)
    for (const auto& e : c.evaluators) {
      if (isFailure(e.status)) return Outcome::Fail;
      any_pass = any_pass || e.status == Outcome::Pass;
    }
  return any_pass ? Outcome::Pass : Outcome::Skip;
}

std::string meshOverallStatusName(const std::vector<MeshCaseResult>& cases) {
  return outcomeName(meshOverallOutcome(cases));
}

std::string meshToleranceModelSummary() {
  return "mesh mode: the GL draws the real triangles; per-vertex evaluators are judged against the Gouraud "
         "reference (vertices lit in double, colours interpolated perspective-correctly; primary and secondary "
         "clamped at the vertex, summed and clamped per fragment), per-fragment ones against the per-pixel "
         "reference (the double equation at the interpolated position and normal), both at the pixel centres. "
         "Tolerance = samples-mode tolerance (Gouraud: at the vertices, plus 8u of the magnitudes of the float "
         "plane equations that interpolate c/w and 1/w from the window origin; per-pixel: at the pixels, scaled by "
         "1 + the interpolated position's and normal's relative error / 12u) + the change of the reference when the sample "
         "point moves by 1/256 px along x plus along y (snapped and float-rounded vertex positions). Pixels "
         "whose moved sample leaves the coverage, changes facing or reaches a triangle sharing no vertex are "
         "near an edge and counted apart, as are lighting steps; coverage differences are counted apart and "
         "fail only away from edges. The difference to the other reference is reported, not judged.";
}

}  // namespace glp
