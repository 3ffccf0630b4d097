// Mesh mode, the comparison (mesh_compare.hpp): an evaluator's render against the
// reference of its kind, the scene's check over the evaluators, the overall outcome.
// The reference side is mesh_compare_reference.cpp; the text and JSON are
// report/mesh_report.cpp.
#include "judge/mesh_compare.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/format.hpp"
#include "judge/evaluate.hpp"

namespace glp {

namespace {

using namespace mesh_tolerance_constants;

int channelCount(const TermId& t) { return t.kind == TermKind::Sum ? 4 : 3; }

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
  // Mesh mode draws the mesh's own float arrays; integer-typed normals and colours are the
  // samples mode's (docs/vertex-inputs.md).
  const bool typed = scene.state.normal_type != AttribType::Float || scene.state.color_type != AttribType::Float;
  for (Backend* b : backends) {
    if (typed || scene.mesh.point_size > 0) {
      cr.evaluators.push_back(notCompared(b, Outcome::NotApplicable,
                                          typed ? "mesh mode draws float normals and colours; the scene's normal_type / "
                                                  "color_type are checked in samples mode (glparity run without --mesh)"
                                                : "mesh mode draws triangles; a points mesh is checked in samples mode"));
      continue;
    }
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
