// Decision coverage (coverage.hpp): the default case set sends samples down every side
// of every decision of the lighting equation, a set that misses a side reports it, the
// counts of hand-built scenes land on the sides their geometry puts them, and
// `glparity sweep --coverage` prints and writes the table. Reference only, no GL.
#include <algorithm>
#include <set>

#include <gtest/gtest.h>

#include "tools/sweep/cases.hpp"
#include "tools/sweep/coverage.hpp"
#include "judge/tolerance.hpp"
#include "reference/evaluate_samples.hpp"
#include "test_sweep_util.hpp"

namespace glp::coverage {
namespace {

using nlohmann::json;
using sweep_test::CliRun;
using sweep_test::glparity;
using sweep_test::readText;
namespace fs = std::filesystem;

size_t decisionIndex(const std::string& name) {
  for (size_t d = 0; d < decisions().size(); ++d)
    if (decisions()[d].name == name) return d;
  ADD_FAILURE() << "no decision " << name;
  return 0;
}

size_t sideIndex(size_t d, const std::string& side) {
  const auto& s = decisions()[d].sides;
  for (size_t k = 0; k < s.size(); ++k)
    if (s[k] == side) return k;
  ADD_FAILURE() << "no side " << side << " of " << decisions()[d].name;
  return 0;
}

uint64_t count(const Counts& c, const std::string& decision, const std::string& side) {
  const size_t d = decisionIndex(decision);
  return c.samples[d][sideIndex(d, side)];
}

Counts countCase(const cases::Case& c, size_t* samples = nullptr) {
  const Scene scene = cases::materialize(c);
  const SampleSet s = rasterizeSamples(scene.mesh, scene.eyeFromObject, scene.clipFromEye, scene.width, scene.height);
  if (samples) *samples = s.size();
  return countDecisions(scene, s);
}

Table tableOf(const std::vector<cases::Case>& cs) {
  Table t;
  for (const cases::Case& c : cs) t.add(countCase(c));
  return t;
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += "\n  " + x;
  return s;
}

TEST(SweepCoverage, DecisionSidesAreUniquelyNamed) {
  std::set<std::string> names;
  for (const Decision& d : decisions()) {
    EXPECT_TRUE(names.insert(d.name).second) << d.name;
    std::set<std::string> sides(d.sides.begin(), d.sides.end());
    EXPECT_EQ(sides.size(), d.sides.size()) << d.name;
    EXPECT_GE(d.sides.size(), 2u) << d.name;
  }
}

// The documented sides that no sample can make observable (Decision::unobservable,
// docs/coverage.md, "Sides no sample can make observable").
const std::vector<std::string> kUnobservable = {"light.position_w/one", "spot.cone/edge", "spot.facing/behind",
                                                "diffuse.n_dot_vp/zero"};

TEST(SweepCoverage, TheDefaultCasesObserveEverySideOfEveryDecision) {
  const std::vector<cases::Case> all = cases::buildCatalogue(cases::CatalogueOptions{});
  const Table t = tableOf(all);
  EXPECT_EQ(t.case_count, all.size());
  EXPECT_EQ(t.uncoveredSides().size(), 0u) << "uncovered:" << joined(t.uncoveredSides()) << "\n" << tableText(t);
  EXPECT_EQ(t.unobserved(), 0u) << "unobserved:" << joined(t.unobservedSides()) << "\n" << tableText(t);
  EXPECT_EQ(t.unobservableSides(), kUnobservable) << tableText(t);
}

TEST(SweepCoverage, EveryDocumentedUnobservableSideHasAReasonAndOnlyThose) {
  std::vector<std::string> with_reason;
  for (const Decision& d : decisions()) {
    ASSERT_EQ(d.unobservable.size(), d.sides.size()) << d.name;
    for (size_t k = 0; k < d.sides.size(); ++k)
      if (!d.unobservable[k].empty()) with_reason.push_back(d.name + "/" + d.sides[k]);
  }
  EXPECT_EQ(with_reason, kUnobservable);
}

TEST(SweepCoverage, TheGeneratedFamiliesAloneCoverAllButTheArticlesModel) {
  cases::CatalogueOptions o;
  o.corpus = false;
  const Table t = tableOf(cases::buildCatalogue(o));
  // The families are GL states: the article's Phong model comes from the corpus only.
  EXPECT_EQ(t.uncoveredSides(), std::vector<std::string>{"specular.model/phong"}) << tableText(t);
}

TEST(SweepCoverage, ASetMissingASideReportsItUncovered) {
  // The baseline's one positional light has no cone, so no spot side is reached.
  cases::CatalogueOptions o;
  o.corpus = false;
  std::vector<cases::Case> cs;
  for (const cases::Case& c : cases::buildCatalogue(o))
    if (c.name == "lighting.baseline" || c.name == "lighting.spot.cutoff.c45") cs.push_back(c);
  ASSERT_EQ(cs.size(), 2u);
  Table t = tableOf(cs);
  const std::vector<std::string> un = t.uncoveredSides();
  auto has = [&](const std::string& s) { return std::find(un.begin(), un.end(), s) != un.end(); };
  // A cone aimed at the object: samples in front of the light only.
  EXPECT_TRUE(has("spot.facing/behind_in_mirrored_cone")) << joined(un);
  EXPECT_FALSE(has("spot.facing/front")) << joined(un);
  EXPECT_TRUE(has("light.type/directional")) << joined(un);
  EXPECT_FALSE(has("light.type/positional"));
  const std::string text = tableText(t);
  EXPECT_NE(text.find(std::to_string(t.unobserved()) + " unobserved decision sides ("), std::string::npos) << text;
  EXPECT_NE(text.find("behind_in_mirrored_cone"), std::string::npos);
  size_t marked = 0;
  for (size_t p = 0; (p = text.find("  UNOBSERVED\n", p)) != std::string::npos; ++p) ++marked;
  EXPECT_EQ(marked, t.unobserved());
  // A documented side says so, with its reason on the next line.
  for (size_t d = 0; d < decisions().size(); ++d)
    for (size_t k = 0; k < decisions()[d].sides.size(); ++k)
      if (!decisions()[d].unobservable[k].empty() && t.observable[d][k] == 0) {
        EXPECT_NE(text.find("UNOBSERVED (unobservable, documented):\n    " + decisions()[d].unobservable[k] + "\n"),
                  std::string::npos)
            << decisions()[d].name << "/" << decisions()[d].sides[k];
      }
  const std::vector<std::string> unobserved = t.unobservedSides(), unobservable = t.unobservableSides();
  for (const std::string& side : un)
    EXPECT_TRUE(std::count(unobserved.begin(), unobserved.end(), side) +
                    std::count(unobservable.begin(), unobservable.end(), side) == 1)
        << side << ": an uncovered side is unobserved (or documented unobservable) too";
  const std::string csv = tableCsv(t);
  EXPECT_NE(csv.find("\nspot.facing,behind_in_mirrored_cone,sample x light,0,0,0,0,UNOBSERVED\n"), std::string::npos)
      << csv;

  // A spot aimed away from the object covers it.
  for (const cases::Case& c : cases::buildCatalogue(o))
    if (c.name == "lighting.spot.direction.away") t.add(countCase(c));
  EXPECT_EQ(t.case_count, 3u);
  const std::vector<std::string> after = t.uncoveredSides();
  EXPECT_EQ(std::find(after.begin(), after.end(), "spot.facing/behind_in_mirrored_cone"), after.end());
}

cases::Case planeCase(const json& light, const json& extra = json::object()) {
  json s = {{"mesh", {{"type", "plane"}, {"level", 4}, {"colors", "position"}}},
            {"image", {{"width", 32}, {"height", 32}}},
            {"lights", json::array({light})}};
  s.merge_patch(extra);
  return cases::Case{"test.plane", parseScene(s.dump(), "test.plane.json").at(0), s["mesh"], ""};
}

TEST(SweepCoverage, APlaneLitEdgeOnSitsOnTheTerminatorAtEverySample) {
  // n = (0, 0, 1) and VP = (1, 0, 0): n·VP = 0 exactly, the specular switch's band.
  size_t n = 0;
  const Counts c = countCase(planeCase({{"position", {1, 0, 0, 0}}, {"diffuse", {1, 1, 1, 1}}, {"specular", {1, 1, 1, 1}}},
                                       {{"front_material", {{"specular", {1, 1, 1, 1}}}}}),
                             &n);
  ASSERT_GT(n, 100u);
  EXPECT_EQ(count(c, "diffuse.n_dot_vp", "zero"), n);
  EXPECT_EQ(count(c, "specular.n_dot_vp", "zero"), n);
  EXPECT_EQ(count(c, "specular.n_dot_h", "positive") + count(c, "specular.n_dot_h", "nonpositive"), 0u)
      << "n·ĥ is counted only where f_i = 1";
  EXPECT_EQ(count(c, "light.type", "directional"), n);
  EXPECT_EQ(count(c, "spot.cutoff", "180"), n);
  EXPECT_EQ(count(c, "face", "front_one_sided"), n);
  EXPECT_EQ(count(c, "clamp.primary", "inside") + count(c, "clamp.primary", "above_1") +
                count(c, "clamp.primary", "below_0"),
            3 * n);
}

TEST(SweepCoverage, ASpotAimedAwayPutsTheObjectBehindItInTheMirroredCone) {
  // The light above the plane, its 30° cone pointing up (away): every sample is behind
  // it; those within 30° of straight down are in the mirrored cone.
  size_t n = 0;
  const json light = {{"position", {0, 0, 1, 1}},    {"diffuse", {1, 1, 1, 1}}, {"spot_direction", {0, 0, 1}},
                      {"spot_cutoff", 30},           {"spot_exponent", 2}};
  const Counts c = countCase(planeCase(light), &n);
  ASSERT_GT(n, 100u);
  EXPECT_EQ(count(c, "spot.facing", "front"), 0u);
  EXPECT_GT(count(c, "spot.facing", "behind_in_mirrored_cone"), 0u);
  EXPECT_GT(count(c, "spot.facing", "behind"), 0u);
  EXPECT_EQ(count(c, "spot.facing", "behind") + count(c, "spot.facing", "behind_in_mirrored_cone"), n);
  EXPECT_EQ(count(c, "spot.cone", "outside"), n);
  EXPECT_EQ(count(c, "spot.exponent", "nonzero"), 0u) << "counted inside the cone only";
  EXPECT_EQ(count(c, "light.attenuation", "off"), n);
  EXPECT_EQ(count(c, "light.position_w", "one"), n);
}

// lighting.light.position.grazing: a directional light in the plane's own plane, seen
// from behind (the view turns x and z: axis-permuting). n·VP = 0 exactly at every sample
// in every float implementation (docs/tolerance.md, "Exactly decided samples"), so the
// specular term is judged there, and f_i = 1 would light it: the zero side is observable.
TEST(SweepCoverage, TheGrazingLevelSitsExactlyOnTheSwitchAndIsJudgedThere) {
  cases::CatalogueOptions o;
  o.corpus = false;
  for (const cases::Case& c : cases::buildCatalogue(o)) {
    if (c.name != "lighting.light.position.grazing") continue;
    const Scene scene = cases::materialize(c);
    const SampleSet s = rasterizeSamples(scene.mesh, scene.eyeFromObject, scene.clipFromEye, scene.width, scene.height);
    const ref::SampleEvaluation<double> ev = ref::evaluateSamples<double>(scene.state, scene.eyeFromObject, s);
    const CaseTolerance tol = deriveTolerances(scene, s, ev);
    ASSERT_GT(s.size(), 100u);
    size_t spec = ev.terms.size();
    for (size_t t = 0; t < ev.terms.size(); ++t)
      if (ev.terms[t].label() == "light0.specular") spec = t;
    ASSERT_LT(spec, ev.terms.size());
    for (size_t i = 0; i < s.size(); ++i) {
      ASSERT_EQ(ev.n_dot_vp[0][i], 0.0) << i;
      ASSERT_EQ(tol.ambiguous[spec][i], 0) << i;
    }
    const Counts k = countDecisions(scene, s);
    EXPECT_EQ(count(k, "specular.n_dot_vp", "zero"), s.size());
    EXPECT_EQ(k.observable[decisionIndex("specular.n_dot_vp")][sideIndex(decisionIndex("specular.n_dot_vp"), "zero")],
              s.size());
    return;
  }
  FAIL() << "no case lighting.light.position.grazing";
}

using SweepCoverageCli = sweep_test::TempDirTest;

TEST_F(SweepCoverageCli, SweepCoveragePrintsTheTableAndWritesTheCsv) {
  const CliRun r = glparity("sweep --no-corpus --include 'lighting.baseline,lighting.spot.cutoff.c45' --backends "
                            "reference-float --coverage --out '" + path("o") + "'");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("observable decision coverage over 2 cases"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" unobserved decision sides ("), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("UNOBSERVED"), std::string::npos) << r.out;
  const std::string csv = readText(path("o/coverage.csv"));
  EXPECT_EQ(csv.rfind("decision,side,unit,samples,judged,observable,cases,status\n", 0), 0u) << csv;
  EXPECT_NE(csv.find("\nspot.facing,behind_in_mirrored_cone,sample x light,0,0,0,0,UNOBSERVED\n"), std::string::npos);
  const json cov = json::parse(readText(path("o/coverage.json")));
  EXPECT_EQ(cov.at("cases"), 2);
  EXPECT_EQ(cov.at("decisions").size(), decisions().size());
  EXPECT_FALSE(cov.at("unobserved").empty());

  const CliRun named = glparity("sweep --no-corpus --include lighting.baseline --backends reference-float -q "
                                "--coverage='" + path("cov.csv") + "' --out '" + path("p") + "'");
  ASSERT_EQ(named.code, 0) << named.out;
  EXPECT_EQ(named.out, "");
  EXPECT_NE(readText(path("cov.csv")).find("\nlight.type,positional,sample x light,"), std::string::npos);
  EXPECT_FALSE(fs::exists(path("p/coverage.csv")));

  const CliRun without = glparity("sweep --no-corpus --include lighting.baseline --backends reference-float --out '" +
                                  path("q") + "'");
  ASSERT_EQ(without.code, 0) << without.out;
  EXPECT_EQ(without.out.find("decision coverage"), std::string::npos);
  EXPECT_FALSE(fs::exists(path("q/coverage.csv")));
}

}  // namespace
}  // namespace glp::coverage
