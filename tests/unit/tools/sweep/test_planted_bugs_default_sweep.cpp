// Every planted bug is caught by the DEFAULT sweep's case set (the corpus and the
// generated families, as `glparity sweep` runs them with no case options): each
// planted-bug shader of tests/user_glsl/ and each GlslBug of the project's GLSL fails
// at least one case on a term of the kind its bug changes, with no known deviation to
// explain it, while correct.vert (the same emulator without a bug) and the clean
// glsl-vertex-llvmpipe fail none. A bug class that only a hand-picked --include finds
// (tests/unit/tools/sweep/test_sweep_user_glsl.cpp, test_planted_bugs.cpp) would go unseen by a
// plain `glparity sweep`; this test keeps the default case set honest about that.
//
// All evaluators run through the library's runSweep (no reductions, no images, no
// files written), a few at a time so that the persistent GL workers (one per evaluator
// and case thread) stay few, with `glparity sweep --fast-compile`'s driver settings
// (renders bit-identical to the defaults: FastCompile.RendersAreBitIdentical): every
// case compiles a new program per user shader, and LLVM's passes are most of that.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "gl/backend_user_glsl.hpp"
#include "tools/sweep/cases.hpp"
#include "tools/sweep/coverage.hpp"
#include "gl/common_isolate.hpp"
#include "gl_skip.hpp"
#include "gl/selection.hpp"
#include "tools/sweep/sweep.hpp"
#include "tools/sweep/sweep_backends.hpp"

namespace glp {
namespace {

namespace fs = std::filesystem;

// The term kind each planted bug changes (the sweep must fail some case on a term of
// this kind), and the decision sides of docs/coverage.md it plants: where it takes the
// wrong value ("" for a bug in a formula that no decision gates). Every planted-bug
// shader in tests/user_glsl/ must be listed here (a new one without an entry fails
// UserShader.EveryPlantedShaderHasAnExpectedKind), and every decision side must have a
// shader (PlantedShaderTable.EveryDecisionSideHasAPlantedShader).
struct Planted {
  TermKind kind;
  std::vector<std::string> sides;
};

const std::map<std::string, Planted>& plantedUserShaders() {
  using K = TermKind;
  static const std::map<std::string, Planted> m = {
      // lights, attenuation
      {"spot_directional_ignored", {K::Ambient, {"light.type/directional"}}},
      {"light_position_retransformed", {K::Diffuse, {"light.type/positional"}}},
      {"ignore_w", {K::Diffuse, {"light.position_w/other"}}},
      {"attenuation_on_directional", {K::Ambient, {"light.attenuation/off"}}},
      {"attenuation_linear_squared", {K::Ambient, {"light.attenuation/on"}}},
      {"weak_light_dropped", {K::Ambient, {"light.attenuation/on"}}},
      // spot cone
      {"spot_exponent_without_cone", {K::Ambient, {"spot.cutoff/180"}}},
      {"spot_cutoff_90_as_180", {K::Ambient, {"spot.cutoff/cone"}}},
      {"spot_direction_unnormalized", {K::Ambient, {"spot.cone/inside"}}},
      {"spot_cutoff_radians", {K::Ambient, {"spot.cone/inside", "spot.cone/outside"}}},
      {"spot_off_ambient", {K::Ambient, {"spot.cone/outside"}}},
      {"spot_direction_sign", {K::Ambient, {"spot.facing/front"}}},
      {"spot_back_cone", {K::Ambient, {"spot.facing/behind_in_mirrored_cone"}}},
      {"spot_exponent_zero_as_one", {K::Ambient, {"spot.exponent/zero"}}},
      {"spot_exponent_ignored", {K::Ambient, {"spot.exponent/nonzero"}}},
      // diffuse and specular
      {"diffuse_squared", {K::Diffuse, {"diffuse.n_dot_vp/positive"}}},
      {"diffuse_unclamped", {K::Diffuse, {"diffuse.n_dot_vp/negative"}}},
      {"specular_times_n_dot_vp", {K::Specular, {"specular.n_dot_vp/positive"}}},
      {"specular_switch_at_zero", {K::Specular, {"specular.n_dot_vp/zero"}}},
      {"specular_without_facing_test", {K::Specular, {"specular.n_dot_vp/negative"}}},
      {"half_vector_zero_leak", {K::Specular, {"specular.n_dot_vp/negative"}}},
      {"half_vector_unnormalized", {K::Specular, {"specular.n_dot_h/positive"}}},
      {"specular_base_unclamped", {K::Specular, {"specular.n_dot_h/nonpositive"}}},
      {"shininess_zero_as_one", {K::Specular, {"specular.shininess/zero"}}},
      {"shininess_off_by_one", {K::Specular, {"specular.shininess/nonzero"}}},
      {"pow_zero_zero", {K::Specular, {"specular.zero_base/shininess_zero"}}},
      {"pow_of_zero_one", {K::Specular, {"specular.zero_base/shininess_nonzero"}}},
      {"viewer_always_local", {K::Specular, {"viewer/infinite"}}},
      {"local_viewer_ignored", {K::Specular, {"viewer/local"}}},
      {"phong_reflection", {K::Specular, {"specular.model/blinn"}}},
      // colour sum, emission, scene ambient, alpha
      {"separate_specular_always", {K::Sum, {"separate_specular/off"}}},
      {"separate_specular_ignored", {K::Sum, {"separate_specular/on"}}},
      {"outputs_clamped", {K::Sum, {"clamp/off"}}},
      {"clamp_each_term", {K::Ambient, {""}}},
      {"clamp_primary_above_1", {K::Sum, {"clamp.primary/above_1"}}},
      {"clamp_primary_below_0", {K::Sum, {"clamp.primary/below_0"}}},
      {"clamp_primary_inside", {K::Sum, {"clamp.primary/inside"}}},
      {"clamp_secondary_above_1", {K::Sum, {"clamp.secondary/above_1"}}},
      {"clamp_secondary_below_0", {K::Sum, {"clamp.secondary/below_0"}}},
      {"clamp_secondary_inside", {K::Sum, {"clamp.secondary/inside"}}},
      {"clamp_sum_above_1", {K::Sum, {"clamp.sum/above_1"}}},
      {"clamp_sum_inside", {K::Sum, {"clamp.sum/inside"}}},
      {"clamp_alpha_above_1", {K::Sum, {"clamp.alpha/above_1"}}},
      {"clamp_alpha_below_0", {K::Sum, {"clamp.alpha/below_0"}}},
      {"clamp_alpha_inside", {K::Sum, {"clamp.alpha/inside"}}},
      {"emission_per_light", {K::Emission, {""}}},
      {"scene_ambient_times_diffuse", {K::SceneAmbient, {""}}},
      {"alpha_from_ambient", {K::Sum, {""}}},
      {"alpha_from_sum", {K::Sum, {""}}},
      // faces and colour material (a vertex shader does not see the facing: the one
      // bug it can plant on one-sided lighting acts on both facings)
      {"one_sided_back_material", {K::Diffuse, {"face/front_one_sided", "face/back_one_sided"}}},
      {"two_side_front_normal_flipped", {K::Diffuse, {"face/front_two_sided"}}},
      {"two_side_front_material", {K::Diffuse, {"face/back_two_sided"}}},
      {"two_side_front_normal", {K::Diffuse, {"face/back_two_sided"}}},
      {"color_material_off_tracks_diffuse", {K::Diffuse, {"color_material/off"}}},
      {"color_material_emission_front_untracked", {K::Emission, {"color_material/emission/front"}}},
      {"color_material_emission_back_untracked", {K::Emission, {"color_material/emission/back"}}},
      {"color_material_emission_front_and_back_untracked", {K::Emission, {"color_material/emission/front_and_back"}}},
      {"color_material_ambient_front_untracked", {K::Ambient, {"color_material/ambient/front"}}},
      {"color_material_ambient_back_untracked", {K::Ambient, {"color_material/ambient/back"}}},
      {"color_material_ambient_front_and_back_untracked", {K::Ambient, {"color_material/ambient/front_and_back"}}},
      {"color_material_diffuse_front_untracked", {K::Diffuse, {"color_material/diffuse/front"}}},
      {"color_material_diffuse_back_untracked", {K::Diffuse, {"color_material/diffuse/back"}}},
      {"color_material_diffuse_front_and_back_untracked", {K::Diffuse, {"color_material/diffuse/front_and_back"}}},
      {"color_material_specular_front_untracked", {K::Specular, {"color_material/specular/front"}}},
      {"color_material_specular_back_untracked", {K::Specular, {"color_material/specular/back"}}},
      {"color_material_specular_front_and_back_untracked", {K::Specular, {"color_material/specular/front_and_back"}}},
      {"color_material_ambient_and_diffuse_front_untracked", {K::Diffuse, {"color_material/ambient_and_diffuse/front"}}},
      {"color_material_ambient_and_diffuse_back_untracked", {K::Diffuse, {"color_material/ambient_and_diffuse/back"}}},
      {"color_material_ambient_and_diffuse_front_and_back_untracked",
       {K::Diffuse, {"color_material/ambient_and_diffuse/front_and_back"}}},
      {"color_material_ambient_and_diffuse_as_diffuse", {K::Ambient, {"color_material/ambient_and_diffuse/front_and_back"}}},
      {"color_material_ignored", {K::Diffuse, {"color_material.face_lit/tracks"}}},
      {"color_material_face_ignored", {K::Diffuse, {"color_material.face_lit/keeps_material"}}},
      // normals
      {"normals_always_normalized", {K::Diffuse, {"normals/neither"}}},
      {"normalize_ignored", {K::Diffuse, {"normals/normalize"}}},
      {"rescale_as_normalize", {K::Diffuse, {"normals/rescale"}}},
      {"rescale_from_modelview", {K::Diffuse, {"normals/rescale"}}},
      {"normalize_skipped_with_rescale", {K::Diffuse, {"normals/both"}}},
  };
  return m;
}

/// The decision sides no planted user shader can take the wrong value on, and why. (The
/// sides no sample can make observable, coverage::Decision::unobservable, need none either.)
const std::map<std::string, std::string>& sidesWithoutAPlantableShader() {
  static const std::map<std::string, std::string> m = {
      {"specular.model/phong",
       "the article's R.V model has no GL counterpart: a user shader (every GL evaluator) is n/a on those cases"},
      {"clamp/on",
       "GL_CLAMP_VERTEX_COLOR clamps the shader's outputs after it runs, and no GLP_ define tells the shader "
       "whether it is on: a value it gets wrong under clamping is as wrong without it"},
  };
  return m;
}

const std::map<std::string, TermKind>& expectedGlslBugKinds() {
  static const std::map<std::string, TermKind> m = {
      {"specular-without-facing-test", TermKind::Specular}, {"attenuation-off-ambient", TermKind::Ambient},
      {"spot-ignored-on-directional", TermKind::Diffuse},   {"back-face-front-normal", TermKind::Diffuse},
      {"rescale-as-normalize", TermKind::Diffuse},          {"half-vector-wrong-viewer", TermKind::Specular},
      {"unguarded-pow", TermKind::Specular},        {"diffuse-half-percent-high", TermKind::Diffuse},
  };
  return m;
}

// Shaders in tests/user_glsl/ that are not lighting bug classes: the reference
// emulator itself, and an endless loop (the timeout test's).
bool isPlantedBugShader(const std::string& stem) { return stem != "correct" && stem != "hang"; }

std::vector<std::string> userShaderStems() {
  std::vector<std::string> v;
  for (auto& e : fs::directory_iterator(fs::path(GLP_TEST_DIR) / "user_glsl"))
    if (e.path().extension() == ".vert") v.push_back(e.path().stem().string());
  std::sort(v.begin(), v.end());
  return v;
}

std::string userShaderPath(const std::string& stem) {
  return (fs::path(GLP_TEST_DIR) / "user_glsl" / (stem + ".vert")).string();
}

/// What the default sweep made of one evaluator.
struct Verdict {
  std::vector<std::string> caught;  // "case: term" for failures of the expected kind, no deviation
  std::map<std::string, std::string> not_passing;  // case -> outcome: reason (any outcome but pass)
  size_t cases = 0, phong_not_applicable = 0;       // n/a on a Phong-model case: no GL counterpart
  size_t vertex_input_exempt = 0;  // n/a for GL_FIXED arrays or a user shader on points, or Mesa's signed rule
};

struct DefaultSweep {
  std::string unavailable;  // why nothing could run, or ""
  std::string error;        // an exception from building or running, or ""
  std::map<std::string, Verdict> by_evaluator;
  size_t cases = 0;
  double seconds = 0;
};

// The evaluator ids: user-glsl:<stem>, glsl-vertex-llvmpipe+bug-<name>, and the controls.
std::string userId(const std::string& stem) { return "user-glsl:" + stem; }
std::string bugId(const std::string& name) { return "glsl-vertex-llvmpipe+bug-" + name; }
constexpr const char* kCleanGlsl = "glsl-vertex-llvmpipe";

std::optional<TermKind> expectedKind(const std::string& evaluator) {
  for (auto& [stem, planted] : plantedUserShaders())
    if (evaluator == userId(stem)) return planted.kind;
  for (auto& [name, kind] : expectedGlslBugKinds())
    if (evaluator == bugId(name)) return kind;
  return std::nullopt;
}

void record(const std::vector<cases::Case>& cases, const sweep::SweepResult& res, DefaultSweep& out) {
  for (size_t k = 0; k < res.cases.size(); ++k) {
    const sweep::CaseOutcome& c = res.cases[k];
    for (const sweep::EvaluatorResult& r : c.evaluators) {
      Verdict& v = out.by_evaluator[r.evaluator];
      ++v.cases;
      // The Phong R.V model has no fixed-function counterpart: the GL evaluators (a
      // user's shader among them) are n/a there, as in the corpus test.
      const Scene scene = cases::materialize(cases[k]);
      const LightingState& st = scene.state;
      if (r.outcome == Outcome::NotApplicable && st.specular_model == SpecularModel::Phong) {
        ++v.phong_not_applicable;
        continue;
      }
      // GL_FIXED arrays exist in OpenGL ES only, and a user's shader contract draws tiny
      // triangles, not a points mesh; signed integer arrays reach every shader through
      // Mesa's vertex fetch, which converts them by GL 4.2's rule (the named deviation;
      // tests/known_deviations.json pins it on the corpus scene).
      if (r.outcome == Outcome::NotApplicable &&
          (st.normal_type == AttribType::Fixed || st.color_type == AttribType::Fixed ||
           (scene.mesh.point_size > 0 && r.evaluator.rfind("user-", 0) == 0))) {
        ++v.vertex_input_exempt;
        continue;
      }
      if (r.outcome == Outcome::Deviation && (isSignedInteger(st.normal_type) || isSignedInteger(st.color_type)) &&
          !r.failures.empty() &&
          std::all_of(r.failures.begin(), r.failures.end(), [](const sweep::TermFailure& t) {
            return t.deviation == "mesa-signed-normalized-gl42-rule";
          })) {
        ++v.vertex_input_exempt;
        continue;
      }
      if (r.outcome != Outcome::Pass)
        v.not_passing[c.name] = outcomeName(r.outcome) + ": " + r.reason;
      const std::optional<TermKind> kind = expectedKind(r.evaluator);
      if (!kind || r.outcome != Outcome::Fail) continue;
      for (const sweep::TermFailure& t : r.failures)
        if (t.kind == *kind && t.deviation.empty()) {
          v.caught.push_back(c.name + ": " + t.term);
          break;
        }
    }
  }
}

// The default case set, every planted bug and the two controls, once per test binary.
const DefaultSweep& defaultSweep() {
  static const DefaultSweep result = [] {
    DefaultSweep d;
    const auto t0 = std::chrono::steady_clock::now();
    try {
      // Exactly what `glparity sweep` selects without case options.
      const std::vector<cases::Case> cases =
          cases::selectCases(cases::buildCatalogue(cases::CatalogueOptions{}), {}, {}, "");
      d.cases = cases.size();

      std::vector<std::string> user;
      for (const std::string& stem : userShaderStems())
        if (stem != "hang") user.push_back(userShaderPath(stem));
      std::string glsl = kCleanGlsl;
      for (const std::string& name : plantedBugNames()) glsl += "," + bugId(name);
      sweep::EvaluatorSelection users = sweep::selectSweepEvaluators("", user);
      sweep::EvaluatorSelection glsls = sweep::selectSweepEvaluators(glsl, {});
      std::vector<Backend*> all;
      for (auto& b : users.backends) all.push_back(b.get());
      for (auto& b : glsls.backends) all.push_back(b.get());
      for (Backend* b : all) {
        if (auto why = b->unavailableReason()) {
          d.unavailable += b->id() + ": " + *why + "; ";
          continue;
        }
        if (auto* u = dynamic_cast<UserGlslBackend*>(b)) u->checkCompiles(60);
      }
      if (!d.unavailable.empty()) return d;

      // As `glparity sweep --fast-compile` with several case threads sets them; the
      // other tests of this process get the environment back.
      const std::vector<std::pair<std::string, std::string>> saved = gl::driverEnvironment();
      std::vector<std::pair<std::string, std::string>> env = saved;
      env.emplace_back("GALLIVM_PERF", "nopt");
      if (!std::getenv("LP_NUM_THREADS")) env.emplace_back("LP_NUM_THREADS", "0");
      gl::setDriverEnvironment(env);
      struct Restore {
        const std::vector<std::pair<std::string, std::string>>& env;
        ~Restore() { gl::setDriverEnvironment(env); }
      } restore{saved};

      sweep::SweepOptions o;
      o.out_dir = (fs::temp_directory_path() / "glparity-planted-default-sweep").string();  // nothing is written
      o.reduce = "none";
      o.max_image_cases = 0;
      // A few evaluators per sweep: each keeps one GL worker per case thread.
      constexpr size_t kBatch = 8;
      for (size_t from = 0; from < all.size(); from += kBatch) {
        const std::vector<Backend*> batch(all.begin() + long(from), all.begin() + long(std::min(all.size(), from + kBatch)));
        record(cases, sweep::runSweep(cases, batch, o), d);
      }
    } catch (const std::exception& e) {
      d.error = e.what();
    }
    d.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return d;
  }();
  return result;
}

std::string listed(const std::map<std::string, std::string>& m, size_t at_most = 10) {
  std::string s;
  size_t n = 0;
  for (auto& [name, why] : m) {
    if (n++ == at_most) {
      s += "\n  ... and " + std::to_string(m.size() - at_most) + " more";
      break;
    }
    s += "\n  " + name + " (" + why + ")";
  }
  return s;
}

// The sweep's results; skips only where an evaluator cannot run (no GL context).
#define GLP_REQUIRE_DEFAULT_SWEEP(d)                                                                \
  const DefaultSweep& d = defaultSweep();                                                           \
  if (!d.unavailable.empty()) GLP_SKIP_WITHOUT_GL("an evaluator is unavailable: " << d.unavailable); \
  ASSERT_TRUE(d.error.empty()) << d.error;                                                          \
  ASSERT_GT(d.cases, 0u)

std::vector<std::string> plantedShaderStems() {
  std::vector<std::string> v;
  for (const std::string& s : userShaderStems())
    if (isPlantedBugShader(s)) v.push_back(s);
  return v;
}

/// Whether `id`'s verdict catches its bug (a failure of the expected kind, no deviation).
void expectCaught(const DefaultSweep& d, const std::string& id, TermKind expected) {
  const auto it = d.by_evaluator.find(id);
  ASSERT_NE(it, d.by_evaluator.end()) << id << " did not run";
  EXPECT_EQ(it->second.cases, d.cases) << id;
  EXPECT_FALSE(it->second.caught.empty())
      << id << " fails no case of the default sweep on a " << TermId{expected, 0}.kindName()
      << " term (with no known deviation); what did not pass:" << listed(it->second.not_passing);
  if (!it->second.caught.empty())
    std::printf("  %s: caught in %zu of %zu cases, first %s\n", id.c_str(), it->second.caught.size(), d.cases,
                it->second.caught.front().c_str());
}

// One test, one sweep: every planted bug (each user shader of tests/user_glsl/ but the
// controls, and each planted bug of the project's GLSL) goes through the default case set
// and is caught; without the bugs (correct.vert, the clean GLSL) the same sweep flags
// nothing. A single test so that ctest, which runs each test in a process of its own,
// runs the sweep once.
TEST(PlantedBugsDefaultSweep, EveryPlantedBugIsCaughtAndTheControlsPass) {
  GLP_REQUIRE_DEFAULT_SWEEP(d);
  for (const std::string& stem : plantedShaderStems()) {
    SCOPED_TRACE(stem + ".vert");
    ASSERT_TRUE(plantedUserShaders().count(stem)) << stem << ".vert has no expected term kind in this test";
    expectCaught(d, userId(stem), plantedUserShaders().at(stem).kind);
  }
  for (const std::string& name : plantedBugNames()) {
    SCOPED_TRACE(name);
    ASSERT_TRUE(expectedGlslBugKinds().count(name)) << "planted bug " << name << " has no expected term kind in this test";
    expectCaught(d, bugId(name), expectedGlslBugKinds().at(name));
  }
  for (const std::string& id : {userId("correct"), std::string(kCleanGlsl)}) {
    const auto it = d.by_evaluator.find(id);
    ASSERT_NE(it, d.by_evaluator.end()) << id << " did not run";
    EXPECT_EQ(it->second.cases, d.cases) << id;
    EXPECT_TRUE(it->second.not_passing.empty())
        << id << ": " << it->second.not_passing.size() << " of " << d.cases
        << " default cases do not pass:" << listed(it->second.not_passing);
    EXPECT_LT(it->second.phong_not_applicable, d.cases) << id << " was compared on no case";
  }
  std::printf("  default sweep: %zu cases, %zu evaluators, %.1f s\n", d.cases, d.by_evaluator.size(), d.seconds);
}

TEST(UserShaderList, EveryExpectedKindHasItsShader) {
  const std::vector<std::string> stems = userShaderStems();
  for (auto& [stem, planted] : plantedUserShaders())
    EXPECT_TRUE(std::count(stems.begin(), stems.end(), stem)) << "no tests/user_glsl/" << stem << ".vert";
  EXPECT_GE(plantedShaderStems().size(), plantedUserShaders().size());
}

// Every side of every decision (docs/coverage.md) has a planted shader that takes the
// wrong value there, except the sides no sample can make observable and the few that no
// vertex shader can plant (with the reason); every side the table names exists.
TEST(PlantedShaderTable, EveryDecisionSideHasAPlantedShader) {
  std::set<std::string> all, planted;
  std::vector<std::string> exempt_unobservable;
  for (const coverage::Decision& d : coverage::decisions())
    for (size_t k = 0; k < d.sides.size(); ++k) {
      all.insert(d.name + "/" + d.sides[k]);
      if (!d.unobservable[k].empty()) exempt_unobservable.push_back(d.name + "/" + d.sides[k]);
    }
  for (auto& [stem, p] : plantedUserShaders()) {
    ASSERT_FALSE(p.sides.empty()) << stem;
    for (const std::string& side : p.sides) {
      if (side.empty()) continue;
      EXPECT_TRUE(all.count(side)) << stem << " plants " << side << ", which is no decision side";
      planted.insert(side);
    }
  }
  for (auto& [side, why] : sidesWithoutAPlantableShader()) {
    EXPECT_TRUE(all.count(side)) << side;
    EXPECT_FALSE(why.empty()) << side;
    EXPECT_FALSE(planted.count(side)) << side << " has a planted shader: drop it from the exemptions";
  }
  for (const std::string& side : all) {
    const bool exempt = sidesWithoutAPlantableShader().count(side) ||
                        std::count(exempt_unobservable.begin(), exempt_unobservable.end(), side);
    EXPECT_TRUE(exempt || planted.count(side)) << "no planted shader takes the wrong value on " << side;
  }
}

}  // namespace
}  // namespace glp
