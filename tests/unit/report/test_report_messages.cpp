// What the messages say: NaN/Inf failures name the counts (not "max |err| 0 >
// tolerance"), the term where non-finite values arise is named before the terms that
// only carry them, and a term that excludes more than 1 % of its samples is warned about.
#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "judge/compare.hpp"
#include "report/report.hpp"
#include "tools/sweep/sweep_output.hpp"

namespace glp {
namespace {

constexpr float kNaNf = std::numeric_limits<float>::quiet_NaN();
constexpr float kInff = std::numeric_limits<float>::infinity();

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

/// One term × evaluator as compareEvaluator leaves it, with NaN at `nan_at`.
TermComparison term(TermKind kind, int light, std::vector<size_t> nan_at, const std::string& backend = "ev") {
  TermComparison r;
  r.term = TermId{kind, light};
  r.backend = backend;
  r.samples = 100;
  r.nonfinite_samples = std::move(nan_at);
  r.nan_count = 3 * r.nonfinite_samples.size();
  r.status = r.nan_count ? Outcome::Fail : Outcome::Pass;
  if (r.nan_count) r.reason = nonFiniteText(r.nan_count, 0);
  return r;
}

/// emission, scene_ambient, light0 × 3, light1 × 3, sum: the scene of a spot factor that
/// goes NaN in light0 (every pass still evaluates light0, so every pass but light1's is NaN).
std::vector<TermComparison> spotNaN() {
  const std::vector<size_t> s = {3, 5, 7};
  return {term(TermKind::Emission, -1, s),     term(TermKind::SceneAmbient, -1, s), term(TermKind::Ambient, 0, s),
          term(TermKind::Diffuse, 0, s),       term(TermKind::Specular, 0, s),      term(TermKind::Ambient, 1, {}),
          term(TermKind::Diffuse, 1, {}),      term(TermKind::Specular, 1, {}),     term(TermKind::Sum, -1, s)};
}

TEST(NonFiniteText, NamesTheCounts) {
  EXPECT_EQ(nonFiniteText(140, 2), "gave 140 NaN and 2 Inf where the reference is finite");
  EXPECT_EQ(nonFiniteText(140, 0), "gave 140 NaN where the reference is finite");
  EXPECT_EQ(nonFiniteText(0, 2), "gave 2 Inf where the reference is finite");
  EXPECT_EQ(nonFiniteText(0, 0), "");
}

TEST(NonFiniteOrigin, NoneWithoutNonFiniteValues) {
  std::vector<TermComparison> r = {term(TermKind::Diffuse, 0, {}), term(TermKind::Sum, -1, {})};
  const NonFiniteOrigin o = nonFiniteOrigin(r, "ev");
  EXPECT_FALSE(o.any);
  EXPECT_FALSE(o.attributed);
  EXPECT_TRUE(o.origin.empty());
  EXPECT_TRUE(o.text.empty());
}

TEST(NonFiniteOrigin, SpotFactorNaNIsTheLightsNotSceneAmbients) {
  const std::vector<TermComparison> r = spotNaN();
  const NonFiniteOrigin o = nonFiniteOrigin(r, "ev");
  ASSERT_TRUE(o.any);
  ASSERT_TRUE(o.attributed) << o.text;
  EXPECT_EQ(o.origin, (std::vector<size_t>{2, 3, 4}));
  EXPECT_EQ(o.carriers, (std::vector<size_t>{0, 1, 8}));
  EXPECT_EQ(o.origin_name, "light0");
  EXPECT_EQ(o.text.rfind("NaN arises in light0.ambient, light0.diffuse, light0.specular", 0), 0u) << o.text;
  EXPECT_TRUE(has(o.text, "emission, scene_ambient, sum carry it")) << o.text;
}

TEST(NonFiniteOrigin, OtherEvaluatorsAreNotMixedIn) {
  std::vector<TermComparison> r = spotNaN();
  // Another evaluator NaN in light1 only: it changes nothing for "ev".
  r.push_back(term(TermKind::Specular, 1, {1, 2, 3, 4, 5, 6, 7, 8}, "other"));
  EXPECT_EQ(nonFiniteOrigin(r, "ev").origin, (std::vector<size_t>{2, 3, 4}));
  const NonFiniteOrigin other = nonFiniteOrigin(r, "other");
  EXPECT_EQ(other.origin, (std::vector<size_t>{9}));
  EXPECT_TRUE(other.carriers.empty());
}

TEST(NonFiniteOrigin, TheLightTermThatCoversTheOthers) {
  // light0.specular NaN at {1,2,3} (a pow); emission and the sum carry part of it;
  // light0.diffuse is NaN at one of those samples too (covered, not the origin).
  std::vector<TermComparison> r = {term(TermKind::Emission, -1, {1, 2}), term(TermKind::Diffuse, 0, {2}),
                                   term(TermKind::Specular, 0, {1, 2, 3}), term(TermKind::Sum, -1, {1, 2, 3})};
  const NonFiniteOrigin o = nonFiniteOrigin(r, "ev");
  ASSERT_TRUE(o.attributed) << o.text;
  EXPECT_EQ(o.origin, (std::vector<size_t>{2}));
  EXPECT_EQ(o.carriers, (std::vector<size_t>{0, 1, 3}));
  EXPECT_EQ(o.origin_name, "light0.specular");
  EXPECT_TRUE(has(o.text, "light0.specular (gave 9 NaN where the reference is finite)")) << o.text;
}

TEST(NonFiniteOrigin, TwoLightsTogether) {
  // light0.specular at {1}, light1.diffuse at {2}: the emission pass carries both.
  std::vector<TermComparison> r = {term(TermKind::Emission, -1, {1, 2}), term(TermKind::Specular, 0, {1}),
                                   term(TermKind::Diffuse, 1, {2}), term(TermKind::Sum, -1, {1, 2})};
  const NonFiniteOrigin o = nonFiniteOrigin(r, "ev");
  ASSERT_TRUE(o.attributed) << o.text;
  EXPECT_EQ(o.origin, (std::vector<size_t>{1, 2}));
  EXPECT_EQ(o.carriers, (std::vector<size_t>{0, 3}));
}

TEST(NonFiniteOrigin, EveryTermNaNAtTheSameSamplesCannotBeAttributed) {
  const std::vector<size_t> s = {0, 1};
  std::vector<TermComparison> r = {term(TermKind::Emission, -1, s), term(TermKind::Diffuse, 0, s),
                                   term(TermKind::Diffuse, 1, s), term(TermKind::Sum, -1, s)};
  const NonFiniteOrigin o = nonFiniteOrigin(r, "ev");
  EXPECT_TRUE(o.any);
  EXPECT_FALSE(o.attributed);
  EXPECT_TRUE(o.origin.empty());
  EXPECT_EQ(o.carriers.size(), 4u);
  EXPECT_EQ(o.text.rfind("every term is NaN at the same 2 samples", 0), 0u) << o.text;
}

TEST(NonFiniteOrigin, NaNNoLightAccountsFor) {
  // Emission NaN where no light term is: not the lights'.
  std::vector<TermComparison> r = {term(TermKind::Emission, -1, {1}), term(TermKind::Specular, 0, {2}),
                                   term(TermKind::Sum, -1, {1, 2})};
  const NonFiniteOrigin o = nonFiniteOrigin(r, "ev");
  EXPECT_FALSE(o.attributed);
  EXPECT_TRUE(has(o.text, "emission, light0.specular, sum, which no light's terms account for")) << o.text;
}

TEST(NonFiniteOrigin, OneTermAloneIsItsOwnOrigin) {
  std::vector<TermComparison> r = {term(TermKind::Emission, -1, {}), term(TermKind::Sum, -1, {4})};
  const NonFiniteOrigin o = nonFiniteOrigin(r, "ev");
  ASSERT_TRUE(o.attributed);
  EXPECT_EQ(o.origin, (std::vector<size_t>{1}));
  EXPECT_TRUE(o.carriers.empty());
}

/// A CaseResult holding `results` of evaluator "ev".
CaseResult caseOf(std::vector<TermComparison> results) {
  CaseResult c;
  c.scene_name = "synthetic";
  c.scene_path = "synthetic.json";
  c.model = "blinn";
  c.samples = 100;
  BackendStatus b;
  b.id = "ev";
  b.available = true;
  b.status = Outcome::Fail;
  c.backends.push_back(b);
  c.results = std::move(results);
  return c;
}

TEST(FailureListing, TheOriginComesBeforeSceneAmbient) {
  const CaseResult c = caseOf(spotNaN());
  const std::vector<std::string> l = failureListing(c, "ev");
  ASSERT_EQ(l.size(), 1u + 6u);
  EXPECT_EQ(l[0], nonFiniteOrigin(c.results, "ev").text);
  EXPECT_EQ(l[1].rfind("light0.ambient: gave 9 NaN", 0), 0u) << l[1];
  EXPECT_EQ(l[2].rfind("light0.diffuse: ", 0), 0u) << l[2];
  EXPECT_EQ(l[3].rfind("light0.specular: ", 0), 0u) << l[3];
  EXPECT_EQ(l[4].rfind("emission: ", 0), 0u) << l[4];
  EXPECT_EQ(l[5].rfind("scene_ambient: ", 0), 0u) << l[5];
  EXPECT_EQ(l[6].rfind("sum: ", 0), 0u) << l[6];
  EXPECT_TRUE(has(l[5], "[carries the NaN/Inf of light0]")) << l[5];
  EXPECT_FALSE(has(l[1], "[carries")) << l[1];
  // The text report has the listing, origin first.
  const std::string text = formatTextReport({c});
  const size_t head = text.find("failures on ev:\n");
  ASSERT_NE(head, std::string::npos) << text;
  EXPECT_LT(text.find("  light0.ambient: gave", head), text.find("  scene_ambient: gave", head)) << text;
  // The JSON names the origin per evaluator.
  EXPECT_EQ(toJson({c})["backends"][0]["nonfinite_origin"], nonFiniteOrigin(c.results, "ev").text);
}

TEST(FailureListing, AKnownDeviationIsNamedNotRepeated) {
  std::vector<TermComparison> r = {term(TermKind::Specular, 0, {}), term(TermKind::Sum, -1, {})};
  r[0].status = Outcome::Fail;
  r[0].deviation = "some-deviation";
  r[0].reason = "known deviation some-deviation explains all 3 failing sample-channels: a long description";
  const std::vector<std::string> l = failureListing(caseOf(r), "ev");
  ASSERT_EQ(l.size(), 1u);
  EXPECT_EQ(l[0], "light0.specular: known deviation some-deviation");
}

TEST(FailureListing, NoneWhenNothingFails) {
  const CaseResult c = caseOf({term(TermKind::Diffuse, 0, {}), term(TermKind::Sum, -1, {})});
  EXPECT_TRUE(failureListing(c, "ev").empty());
  EXPECT_FALSE(has(formatTextReport({c}), "failures on"));
  EXPECT_TRUE(toJson({c})["backends"][0]["nonfinite_origin"].is_null());
}

/// The Case of test_compare: 4 samples, light0.diffuse, emission, sum; tolerance 2^-10.
struct SmallCase {
  Scene scene;
  SampleSet samples;
  ref::SampleEvaluation<double> ev;
  CaseTolerance tol;
  SmallCase() {
    samples.width = samples.height = 4;
    samples.px = {0, 1, 2, 3};
    samples.py = {3, 2, 1, 0};
    ev.terms = {TermId{TermKind::Diffuse, 0}, TermId{TermKind::Emission, -1}, TermId{TermKind::Sum, -1}};
    ev.values = {
        {0.5, 0.25, 0.125, 1, 0.75, 0.5, 0.25, 1, 0, 0, 0, 1, 1, 1, 1, 1},
        {0.0625, 0.0625, 0.0625, 1, 0.0625, 0.0625, 0.0625, 1, 0.0625, 0.0625, 0.0625, 1, 0.0625, 0.0625, 0.0625, 1},
        {0.5625, 0.3125, 0.1875, 1, 0.8125, 0.5625, 0.3125, 1, 0.0625, 0.0625, 0.0625, 1, 1, 1, 1, 1},
    };
    ev.lights = {0};
    ev.n_dot_vp = {{0.9, 0.8, -0.1, 1.0}};
    ev.n_dot_h = {{0.95, 0.85, 0.2, 1.0}};
    ev.spot_cos = {{-1, -1, -1, -1}};
    tol.terms.resize(3);
    for (auto& t : tol.terms) t.abs = {0x1p-10, 0x1p-10, 0x1p-10, 0x1p-10};
    tol.terms[2].channel_count = 4;
    tol.ambiguous.assign(3, std::vector<uint8_t>(4, 0));
  }
  RenderOutput exact() const {
    RenderOutput out;
    for (const auto& v : ev.values) {
      out.passes.emplace_back();
      for (double x : v) out.passes.back().push_back(static_cast<float>(x));
    }
    return out;
  }
};

TEST(CompareReason, NaNSaysSoWithTheCountsNotMaxErrZero) {
  SmallCase k;
  RenderOutput out = k.exact();
  out.passes[0][4 * 1 + 0] = kNaNf;
  out.passes[0][4 * 1 + 1] = kNaNf;
  out.passes[0][4 * 3 + 2] = kInff;
  const auto r = compareEvaluator(k.scene, k.samples, k.ev, k.tol, out, "ev");
  ASSERT_EQ(r[0].status, Outcome::Fail);
  EXPECT_EQ(r[0].reason.rfind("gave 2 NaN and 1 Inf where the reference is finite; worst finite |err| 0 within tolerance", 0), 0u)
      << r[0].reason;
  EXPECT_FALSE(has(r[0].reason, "max |err| 0")) << r[0].reason;
  EXPECT_EQ(r[0].nonfinite_samples, (std::vector<size_t>{1, 3}));
  EXPECT_TRUE(r[1].nonfinite_samples.empty());
  // The text report's row carries the reason.
  CaseResult c = caseOf(r);
  EXPECT_TRUE(has(formatTextReport({c}), "[gave 2 NaN and 1 Inf where the reference is finite;"));
  EXPECT_EQ(toJson({c})["results"][0]["reason"], r[0].reason);
}

TEST(CompareReason, EveryValueNaN) {
  SmallCase k;
  RenderOutput out = k.exact();
  for (float& v : out.passes[1]) v = kNaNf;
  const auto r = compareEvaluator(k.scene, k.samples, k.ev, k.tol, out, "ev");
  ASSERT_EQ(r[1].status, Outcome::Fail);
  EXPECT_EQ(r[1].reason, "gave 12 NaN where the reference is finite; no finite value to compare");
}

TEST(CompareReason, OverToleranceNamesTheErrorAndTheTolerance) {
  SmallCase k;
  RenderOutput out = k.exact();
  out.passes[0][4 * 1 + 1] += 0.25f;
  const auto r = compareEvaluator(k.scene, k.samples, k.ev, k.tol, out, "ev");
  ASSERT_EQ(r[0].status, Outcome::Fail);
  EXPECT_EQ(r[0].reason, "max |err| 0.25 > tolerance 0.000977 (1 sample-channels over)");
}

TEST(CompareReason, ExcludedSamplesRecordTheirReasons) {
  SmallCase k;
  k.tol.ambiguous[0][2] = kNearSpecularStep;
  k.tol.ambiguous[0][3] = kNearSpotCutoff;
  const auto r = compareEvaluator(k.scene, k.samples, k.ev, k.tol, k.exact(), "ev");
  EXPECT_EQ(r[0].ambiguous, 2u);
  EXPECT_EQ(r[0].ambiguous_bits, kNearSpecularStep | kNearSpotCutoff);
  EXPECT_DOUBLE_EQ(r[0].excludedFraction(), 0.5);
  EXPECT_EQ(r[1].ambiguous_bits, 0);
}

TEST(SweepFailureText, NaNSaysSoWithTheCounts) {
  sweep::TermFailure f;
  f.term = "light0.specular";
  f.nan_count = 140;
  f.inf_count = 2;
  f.max_abs = 1e-8;
  f.tolerance = 8.34e-8;
  f.counted = 1987;
  const std::string t = sweep::failureText(f);
  EXPECT_EQ(t.rfind("light0.specular: gave 140 NaN and 2 Inf where the reference is finite; worst finite |err| 1e-08", 0), 0u)
      << t;
  EXPECT_FALSE(has(t, "max |err|")) << t;
  f.counted = 0;
  EXPECT_TRUE(has(sweep::failureText(f), "no finite value to compare")) << sweep::failureText(f);
  f.carried = true;
  f.carried_from = "light0";
  EXPECT_TRUE(has(sweep::failureText(f), "[carries the NaN/Inf of light0]"));
}

/// `n` samples of light0.specular on "ev" with `excluded` of them ambiguous.
CaseResult excluding(size_t n, size_t excluded, uint8_t bits) {
  TermComparison r = term(TermKind::Specular, 0, {});
  r.samples = n;
  r.ambiguous = excluded;
  r.ambiguous_bits = bits;
  TermComparison sum = term(TermKind::Sum, -1, {});
  sum.samples = n;
  CaseResult c = caseOf({r, sum});
  c.backends[0].status = Outcome::Pass;
  return c;
}

TEST(ExclusionWarning, TwoPercentWarnsHalfAPercentDoesNot) {
  const CaseResult two = excluding(1000, 20, kNearSpecularStep | kHalfVectorShort);
  const std::vector<std::string> w = exclusionWarnings(two);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].rfind("warning: light0.specular excludes 2 % of its samples on ev (20 of 1000; reasons: ", 0), 0u) << w[0];
  EXPECT_TRUE(has(w[0], ambiguityReason(kNearSpecularStep | kHalfVectorShort))) << w[0];
  const std::string text = formatTextReport({two});
  EXPECT_TRUE(has(text, w[0] + "\n")) << text;
  EXPECT_TRUE(has(text, " 2% ")) << text;  // the excluded fraction column
  const nlohmann::json j = toJson({two});
  ASSERT_EQ(j["warnings"].size(), 1u);
  EXPECT_EQ(j["warnings"][0], "synthetic: " + w[0]);
  EXPECT_DOUBLE_EQ(j["results"][0]["excluded_fraction"].get<double>(), 0.02);
  EXPECT_EQ(j["results"][0]["ambiguous_reasons"], ambiguityReason(kNearSpecularStep | kHalfVectorShort));

  const CaseResult half = excluding(1000, 5, kNearSpecularStep);
  EXPECT_TRUE(exclusionWarnings(half).empty());
  EXPECT_FALSE(has(formatTextReport({half}), "warning:"));
  EXPECT_TRUE(has(formatTextReport({half}), " 0.5% "));
  EXPECT_TRUE(toJson({half})["warnings"].empty());
  // Two evaluators with the same exclusion share one line.
  CaseResult both = two;
  both.results.push_back(two.results[0]);
  both.results.back().backend = "ev2";
  const std::vector<std::string> w2 = exclusionWarnings(both);
  ASSERT_EQ(w2.size(), 1u);
  EXPECT_TRUE(has(w2[0], " of its samples on ev, ev2 (20 of 1000;")) << w2[0];
  // Exactly 1 % is not more than 1 %.
  EXPECT_TRUE(exclusionWarnings(excluding(1000, 10, kNearSpecularStep)).empty());
}

}  // namespace
}  // namespace glp
