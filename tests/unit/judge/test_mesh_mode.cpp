// Mesh mode (mesh_compare.hpp): the real triangles, lit per vertex (fixed function,
// glsl-vertex: Gouraud) or per fragment (glsl-fragment), against the Gouraud and the
// per-pixel double references.
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <string>

#include "gl/backend_fixed.hpp"
#include "gl/backend_glsl.hpp"
#include "glsl/glsl_generator.hpp"
#include "judge/mesh_compare.hpp"
#include "report/mesh_report.hpp"
#include "core/scene.hpp"

namespace glp {
namespace {

std::string sphereJson(int level, int size, const std::string& extra = "") {
  return R"({
  "mesh": {"type": "sphere", "level": )" + std::to_string(level) + R"(},
  "image": {"width": )" + std::to_string(size) + R"(, "height": )" + std::to_string(size) + R"(},
  "lights": [{"ambient": [0.1, 0.1, 0.1], "diffuse": [1, 1, 1], "specular": [1, 1, 1],
              "position": [1, 1, 2, 0]}],
  "material": {"ambient": [0.2, 0.2, 0.2], "diffuse": [0.6, 0.5, 0.4],
               "specular": [0.8, 0.8, 0.8], "shininess": 20})" + extra + "\n}";
}

Scene sphere(int level, int size = 96, const std::string& extra = "") {
  return parseScene(sphereJson(level, size, extra), "mesh_mode_sphere.json").at(0);
}

/// A two-sided open hemisphere with separate specular and a positional light
/// (back faces, the secondary colour path and attenuation in mesh mode).
Scene hemisphere() {
  const std::string j = R"({
  "mesh": {"type": "sphere", "level": 8, "cut_above_z": 0.0},
  "image": {"width": 96, "height": 96},
  "lights": [{"ambient": [0.1, 0.1, 0.1], "diffuse": [1, 1, 1], "specular": [1, 1, 1],
              "position": [0.5, 2, 3, 1], "linear_attenuation": 0.1}],
  "transform": {"rotate_deg": [1, 0, 0, -50]},
  "light_model": {"two_side": true, "separate_specular": true},
  "front_material": {"diffuse": [0.2, 0.6, 0.2], "specular": [0.9, 0.9, 0.9], "shininess": 10},
  "back_material": {"ambient": [0.3, 0.0, 0.0], "diffuse": [0.9, 0.1, 0.1],
                    "specular": [1, 1, 1], "shininess": 30}
})";
  return parseScene(j, "mesh_mode_hemisphere.json").at(0);
}

std::unique_ptr<Backend> findBackend(const std::string& id) {
  std::vector<std::unique_ptr<Backend>> all = makeFixedFunctionBackends();
  for (auto& b : makeGlslBackends()) all.push_back(std::move(b));
  for (auto& b : all)
    if (b->id() == id) return std::move(b);
  return nullptr;
}

const MeshTermComparison* term(const MeshComparison& m, TermKind kind) {
  for (const auto& t : m.terms)
    if (t.term.kind == kind) return &t;
  return nullptr;
}

const MeshInterpolationError* interp(const MeshCaseResult& c, TermKind kind) {
  for (const auto& e : c.interpolation)
    if (e.term.kind == kind) return &e;
  return nullptr;
}

// ---- the reference side (no GL) ----------------------------------------------

TEST(MeshReference, GouraudMatchesPerPixelAtVerticesAndDiffersBetween) {
  const Scene sc = sphere(4);
  const MeshReference r = buildMeshReference(sc);
  ASSERT_GT(r.pixels.size(), 2000u);
  EXPECT_DOUBLE_EQ(r.pixels.offset_x, kPixelCentre);
  const auto ie = referenceInterpolationError(r);
  ASSERT_EQ(ie.size(), r.terms.size());
  // Diffuse and specular vary across a triangle of a coarse sphere; Gouraud is visibly off.
  for (const auto& e : ie) {
    if (e.term.kind == TermKind::Diffuse || e.term.kind == TermKind::Specular) {
      EXPECT_GT(e.max_abs, 1e-3) << e.term.label();
    }
  }
  // Ambient is constant: no interpolation error at all beyond rounding.
  for (const auto& e : ie) {
    if (e.term.kind == TermKind::Ambient) {
      EXPECT_LT(e.max_abs, 1e-12) << e.term.label();
    }
  }
  // The raster's new fields: the source triangle and barycentrics that rebuild the sample.
  for (size_t i = 0; i < r.pixels.size(); i += 97) {
    const glm::uvec3 tri = sc.mesh.triangles.at(r.pixels.triangle[i]);
    glm::dvec3 p(0);
    double sum = 0;
    for (int k = 0; k < 3; ++k) {
      EXPECT_GE(r.pixels.bary[k][i], 0.0);
      sum += r.pixels.bary[k][i];
      p += r.pixels.bary[k][i] * glm::dvec3(sc.mesh.positions[tri[k]]);
    }
    EXPECT_NEAR(sum, 1.0, 1e-12);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(p[k], r.pixels.pos_obj[k][i], 1e-6);
  }
  // Near-edge pixels are few.
  size_t edge = 0;
  for (uint8_t e : r.near_edge) edge += e;
  EXPECT_LT(double(edge), 0.05 * double(r.pixels.size()));
}

TEST(MeshReference, InterpolationErrorFallsWithTessellation) {
  double prev_diffuse = INFINITY, prev_specular = INFINITY;
  for (int level : {4, 8, 16}) {
    const MeshReference r = buildMeshReference(sphere(level));
    for (const auto& e : referenceInterpolationError(r)) {
      if (e.term.kind == TermKind::Diffuse) {
        EXPECT_LT(e.rms, prev_diffuse) << "level " << level;
        prev_diffuse = e.rms;
      }
      if (e.term.kind == TermKind::Specular) {
        EXPECT_LT(e.rms, prev_specular) << "level " << level;
        prev_specular = e.rms;
      }
    }
  }
}

/// An output made from the reference itself (what a perfect evaluator would draw).
MeshRenderOutput perfectOutput(const MeshReference& r, bool per_fragment) {
  MeshRenderOutput out;
  out.width = r.width;
  out.height = r.height;
  out.per_fragment = per_fragment;
  const size_t npx = size_t(r.width) * size_t(r.height);
  out.coverage.assign(npx, 0);
  out.passes.assign(r.terms.size(), std::vector<float>(4 * npx, 0.0f));
  for (size_t i = 0; i < r.pixels.size(); ++i) {
    const size_t p = size_t(r.pixels.py[i]) * size_t(r.width) + size_t(r.pixels.px[i]);
    out.coverage[p] = 1;
    for (size_t t = 0; t < r.terms.size(); ++t)
      for (int c = 0; c < 4; ++c)
        out.passes[t][4 * p + size_t(c)] =
            float(per_fragment ? r.per_pixel.values[t][4 * i + size_t(c)] : r.gouraud[t][4 * i + size_t(c)]);
  }
  return out;
}

TEST(MeshCompare, PerfectOutputsPassAndReportTheOtherDifference) {
  const MeshReference r = buildMeshReference(sphere(4, 64));
  for (bool pf : {false, true}) {
    const MeshComparison m = compareMesh(r, perfectOutput(r, pf), "synthetic");
    EXPECT_EQ(m.status, Outcome::Pass) << m.reason;
    EXPECT_EQ(m.judged_against, pf ? "per_pixel" : "gouraud");
    EXPECT_EQ(m.only_gl + m.only_ref, 0u);
    const MeshTermComparison* d = term(m, TermKind::Diffuse);
    ASSERT_NE(d, nullptr);
    EXPECT_EQ(d->status, Outcome::Pass) << d->reason;
    EXPECT_LT(d->judged_error.max_abs, 1e-6);
    EXPECT_GT(d->other_error.max_abs, 1e-3);  // reported, not judged
  }
}

TEST(MeshCompare, AWrongPixelFailsAndAMissingInteriorPixelFailsCoverage) {
  const MeshReference r = buildMeshReference(sphere(4, 64));
  // the first judged pixel (not near an edge) of the diffuse term
  size_t t_diffuse = 0;
  while (r.terms[t_diffuse].kind != TermKind::Diffuse) ++t_diffuse;
  size_t i = 0;
  while (r.amb_gouraud[t_diffuse][i]) ++i;
  const size_t p = size_t(r.pixels.py[i]) * size_t(r.width) + size_t(r.pixels.px[i]);
  {
    MeshRenderOutput out = perfectOutput(r, false);
    out.passes[t_diffuse][4 * p + 1] += 1e-3f;
    const MeshComparison m = compareMesh(r, out, "synthetic");
    EXPECT_EQ(m.status, Outcome::Fail);
    EXPECT_EQ(term(m, TermKind::Diffuse)->status, Outcome::Fail);
    EXPECT_EQ(term(m, TermKind::Diffuse)->judged_error.over, 1u);
    EXPECT_EQ(m.coverage_status, Outcome::Pass);
  }
  {
    MeshRenderOutput out = perfectOutput(r, false);
    out.coverage[p] = 0;
    const MeshComparison m = compareMesh(r, out, "synthetic");
    EXPECT_EQ(m.coverage_status, Outcome::Fail);
    EXPECT_EQ(m.unexplained, 1u);
    EXPECT_EQ(m.only_ref, 1u);
    EXPECT_EQ(m.status, Outcome::Fail);
  }
  {
    MeshRenderOutput out = perfectOutput(r, false);
    out.passes.pop_back();
    const MeshComparison m = compareMesh(r, out, "synthetic");
    EXPECT_EQ(m.status, Outcome::Fail);
    EXPECT_NE(m.reason.find("passes"), std::string::npos) << m.reason;
  }
}

TEST(MeshCompare, TextAndJson) {
  const Scene sc = sphere(4, 48);
  MeshCaseResult c;
  c.scene_name = "s";
  MeshReference r = buildMeshReference(sc);
  c.interpolation = referenceInterpolationError(r);
  c.evaluators.push_back(compareMesh(r, perfectOutput(r, false), "synthetic"));
  const std::string text = formatMeshText({c});
  EXPECT_NE(text.find("synthetic: pass"), std::string::npos) << text;
  EXPECT_NE(text.find("light0.diffuse"), std::string::npos) << text;
  const nlohmann::json j = meshToJson({c});
  EXPECT_EQ(j["mode"], "mesh");
  EXPECT_EQ(j["status"], "pass");
  EXPECT_EQ(j["cases"][0]["evaluators"][0]["judged_against"], "gouraud");
  EXPECT_TRUE(j["cases"][0]["evaluators"][0]["terms"][0].contains("other_error"));
}

TEST(MeshGlsl, SmoothProgramsInterpolate) {
  const Scene sc = hemisphere();
  GlslOptions flat{GlslOptions::Stage::PerVertex, GlslBug::None};
  GlslOptions smooth = flat;
  smooth.interpolation = GlslOptions::Interpolation::Smooth;
  const GlslProgramSource f = generateGlsl(sc.state, flat), s = generateGlsl(sc.state, smooth);
  EXPECT_NE(f.key, s.key);
  EXPECT_EQ(s.vertex.find("flat "), std::string::npos) << s.vertex;
  EXPECT_NE(s.vertex.find("v_front_sec"), std::string::npos);  // separate specular: summed per fragment
  EXPECT_NE(s.fragment.find("pri.rgb + sec"), std::string::npos) << s.fragment;
  smooth.stage = GlslOptions::Stage::PerFragment;
  const GlslProgramSource pf = generateGlsl(sc.state, smooth);
  EXPECT_EQ(pf.fragment.find("flat "), std::string::npos);
  EXPECT_NE(pf.fragment.find("u_eyeFromObjectInv"), std::string::npos) << pf.fragment;
  EXPECT_NE(pf.fragment.find("eyeNormal("), std::string::npos);
}

// ---- the GL evaluators -----------------------------------------------------------

class MeshModeGl : public testing::TestWithParam<const char*> {
 protected:
  void SetUp() override {
    backend_ = findBackend(GetParam());
    if (!backend_) GTEST_SKIP() << GetParam() << " is not compiled into this build";
    if (auto why = backend_->unavailableReason()) GTEST_SKIP() << GetParam() << " unavailable: " << *why;
  }
  MeshCaseResult check(const Scene& sc) {
    std::vector<Backend*> b{backend_.get()};
    MeshCaseResult c = checkSceneMesh(sc, b);
    if (c.evaluators.at(0).status == Outcome::Fail || std::getenv("GLP_MESH_VERBOSE"))
      std::printf("%s", formatMeshText({c}).c_str());
    return c;
  }
  std::unique_ptr<Backend> backend_;
};

TEST_P(MeshModeGl, MatchesItsReferenceAndShowsTheInterpolationError) {
  double prev = INFINITY;
  for (int level : {4, 8, 16}) {
    const MeshCaseResult c = check(sphere(level));
    const MeshComparison& m = c.evaluators.at(0);
    ASSERT_NE(m.status, Outcome::Skip) << m.reason;
    EXPECT_EQ(m.status, Outcome::Pass) << "level " << level << ": " << m.reason;
    EXPECT_EQ(m.coverage_status, Outcome::Pass);
    EXPECT_LT(m.mismatch_fraction, 0.01) << "level " << level;
    const bool per_fragment = std::string(GetParam()).find("glsl-fragment") == 0;
    EXPECT_EQ(m.per_fragment, per_fragment);
    for (const MeshTermComparison& t : m.terms) {
      EXPECT_EQ(t.status, Outcome::Pass) << t.term.label() << " level " << level << ": " << t.reason;
      EXPECT_GT(t.judged, c.pixels / 2) << t.term.label();
    }
    // The difference between the two kinds (per-vertex vs per-fragment) is measurable
    // and falls as the sphere gets finer.
    const MeshTermComparison* d = term(m, TermKind::Diffuse);
    ASSERT_NE(d, nullptr);
    EXPECT_GT(d->other_error.max_abs, 10 * d->judged_error.max_abs) << "level " << level;
    EXPECT_LT(d->other_error.rms, prev) << "level " << level;
    prev = d->other_error.rms;
    // The reported difference is the reference's own interpolation error, to within the tolerance.
    const MeshInterpolationError* ie = interp(c, TermKind::Diffuse);
    ASSERT_NE(ie, nullptr);
    EXPECT_NEAR(d->other_error.max_abs, ie->max_abs, 2 * d->tolerance_max + 1e-4);
  }
}

TEST_P(MeshModeGl, TwoSidedSeparateSpecularHemisphere) {
  const MeshCaseResult c = check(hemisphere());
  const MeshComparison& m = c.evaluators.at(0);
  ASSERT_NE(m.status, Outcome::Skip) << m.reason;
  EXPECT_EQ(m.status, Outcome::Pass) << m.reason;
  for (const MeshTermComparison& t : m.terms) EXPECT_EQ(t.status, Outcome::Pass) << t.term.label() << ": " << t.reason;
  EXPECT_LT(m.mismatch_fraction, 0.02);
}

INSTANTIATE_TEST_SUITE_P(Evaluators, MeshModeGl,
                         testing::Values("ff-osmesa-llvmpipe", "ff-osmesa-softpipe", "ff-egl-llvmpipe",
                                         "glsl-vertex-llvmpipe", "glsl-vertex-softpipe",
                                         "glsl-fragment-llvmpipe", "glsl-fragment-softpipe"),
                         [](const testing::TestParamInfo<const char*>& info) {
                           std::string s = info.param;
                           for (char& ch : s)
                             if (ch == '-') ch = '_';
                           return s;
                         });

// A planted bug (the half vector of the wrong viewer) fails in mesh mode too, in the
// specular term only, for both kinds.
TEST(MeshModeGl, PlantedBugFailsTheSpecularTerm) {
  const Scene sc = sphere(8, 96, R"(, "light_model": {"local_viewer": true})");
  for (auto stage : {GlslOptions::Stage::PerVertex, GlslOptions::Stage::PerFragment}) {
    GlslBackend b(stage, "llvmpipe", GlslBug::HalfVectorWrongViewer);
    if (auto why = b.unavailableReason()) GTEST_SKIP() << b.id() << " unavailable: " << *why;
    std::vector<Backend*> v{&b};
    const MeshCaseResult c = checkSceneMesh(sc, v);
    const MeshComparison& m = c.evaluators.at(0);
    EXPECT_EQ(m.status, Outcome::Fail) << b.id();
    EXPECT_EQ(m.coverage_status, Outcome::Pass);
    for (const MeshTermComparison& t : m.terms) {
      const bool specular = t.term.kind == TermKind::Specular || t.term.kind == TermKind::Sum;
      EXPECT_EQ(t.status, specular ? Outcome::Fail : Outcome::Pass) << b.id() << " " << t.term.label() << ": " << t.reason;
    }
  }
}

TEST(MeshModeGl, EvaluatorWithoutMeshModeIsSkipped) {
  struct NoMesh : Backend {
    std::string id() const override { return "no-mesh"; }
    EvaluatorKind kind() const override { return EvaluatorKind::Glsl; }
    std::string description() const override { return "test"; }
    RenderOutput render(const Scene&, const SampleSet&, const std::vector<Pass>&) override { return {}; }
  } b;
  std::vector<Backend*> v{&b};
  const MeshCaseResult c = checkSceneMesh(sphere(2, 32), v);
  ASSERT_EQ(c.evaluators.size(), 1u);
  EXPECT_EQ(c.evaluators[0].status, Outcome::Skip);
  EXPECT_NE(c.evaluators[0].reason.find("mesh mode not supported"), std::string::npos);
}

}  // namespace
}  // namespace glp
