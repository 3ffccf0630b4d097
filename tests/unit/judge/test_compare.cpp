// compareEvaluator on synthetic inputs: statistics, the worst sample, NaN/Inf,
// ambiguous and undefined samples, and malformed outputs.
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <limits>

#include "judge/compare.hpp"

namespace glp {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

/// Four samples in a 4×4 image; terms light0.diffuse, emission, sum; tolerance 2^-10.
struct Case {
  Scene scene;
  SampleSet samples;
  ref::SampleEvaluation<double> ev;
  CaseTolerance tol;
  static constexpr double kTol = 0x1p-10;
  Case() {
    samples.width = samples.height = 4;
    samples.px = {0, 1, 2, 3};
    samples.py = {3, 2, 1, 0};
    ev.terms = {TermId{TermKind::Diffuse, 0}, TermId{TermKind::Emission, -1}, TermId{TermKind::Sum, -1}};
    // Values exactly representable in float, so a float copy is exact.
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
    for (auto& t : tol.terms) t.abs = {kTol, kTol, kTol, kTol};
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
  std::vector<TermComparison> compare(const RenderOutput& out) const {
    return compareEvaluator(scene, samples, ev, tol, out, "test-backend");
  }
};

TEST(Compare, ExactOutputPassesWithZeroError) {
  Case k;
  const auto r = k.compare(k.exact());
  ASSERT_EQ(r.size(), 3u);
  for (size_t t = 0; t < r.size(); ++t) {
    EXPECT_EQ(r[t].status, Outcome::Pass) << r[t].term.label() << ": " << r[t].reason;
    EXPECT_EQ(r[t].term, k.ev.terms[t]);
    EXPECT_EQ(r[t].backend, "test-backend");
    EXPECT_EQ(r[t].samples, 4u);
    EXPECT_EQ(r[t].max_abs, 0);
    EXPECT_EQ(r[t].rms, 0);
    EXPECT_EQ(r[t].max_ulp, 0);
    EXPECT_EQ(r[t].over, 0u);
    EXPECT_EQ(r[t].nan_count + r[t].inf_count + r[t].ambiguous + r[t].undefined, 0u);
    EXPECT_TRUE(r[t].reason.empty());
    for (int c = 0; c < r[t].channel_count; ++c) {
      EXPECT_EQ(r[t].channels[c].counted, 4u);
      EXPECT_EQ(r[t].channels[c].tolerance, Case::kTol);
    }
  }
  EXPECT_EQ(r[0].channel_count, 3);
  EXPECT_EQ(r[2].channel_count, 4);
  EXPECT_EQ(overallStatus(r, "test-backend"), Outcome::Pass);
}

TEST(Compare, PerturbationAboveToleranceFailsThatTermWithTheWorstPixel) {
  Case k;
  RenderOutput out = k.exact();
  // light0.diffuse, sample 1 (pixel (1,2)), channel G: 0.5 -> 0.5 + 2 tol.
  const float bad = static_cast<float>(0.5 + 2 * Case::kTol);
  out.passes[0][4 * 1 + 1] = bad;
  // A smaller error elsewhere in the same term, within tolerance.
  out.passes[0][4 * 3 + 0] = static_cast<float>(1 - Case::kTol / 2);
  const auto r = k.compare(out);
  EXPECT_EQ(r[0].status, Outcome::Fail);
  EXPECT_FALSE(r[0].reason.empty());
  EXPECT_EQ(r[0].over, 1u);
  EXPECT_EQ(r[0].channels[1].over, 1u);
  EXPECT_EQ(r[0].channels[0].over, 0u);
  EXPECT_DOUBLE_EQ(r[0].max_abs, 2 * Case::kTol);
  EXPECT_DOUBLE_EQ(r[0].channels[1].max_abs, 2 * Case::kTol);
  EXPECT_DOUBLE_EQ(r[0].channels[0].max_abs, Case::kTol / 2);
  EXPECT_DOUBLE_EQ(r[0].max_steps8, 2 * Case::kTol * 255);
  // RMS over all 12 counted sample-channels: sqrt((4 + 1/4) tol² / 12).
  EXPECT_DOUBLE_EQ(r[0].rms, std::sqrt(4.25 * Case::kTol * Case::kTol / 12));
  EXPECT_DOUBLE_EQ(r[0].channels[1].rms, std::sqrt(4 * Case::kTol * Case::kTol / 4));
  const WorstSample& w = r[0].worst;
  ASSERT_TRUE(w.valid);
  EXPECT_EQ(w.sample, 1u);
  EXPECT_EQ(w.x, 1);
  EXPECT_EQ(w.y, 2);
  EXPECT_EQ(w.channel, 1);
  EXPECT_EQ(w.value, bad);
  EXPECT_EQ(w.reference, 0.5);
  EXPECT_DOUBLE_EQ(w.abs_error, 2 * Case::kTol);
  EXPECT_EQ(w.light, 0);
  ASSERT_TRUE(w.has_diagnostics);
  EXPECT_EQ(w.n_dot_vp, 0.8);
  EXPECT_EQ(w.n_dot_h, 0.85);
  // The other terms pass.
  EXPECT_EQ(r[1].status, Outcome::Pass);
  EXPECT_EQ(r[2].status, Outcome::Pass);
  EXPECT_EQ(overallStatus(r, "test-backend"), Outcome::Fail);
}

TEST(Compare, ErrorEqualToTheToleranceIsAPass) {
  Case k;
  RenderOutput out = k.exact();
  out.passes[1][4 * 2 + 2] = static_cast<float>(0.0625 + Case::kTol);  // exact in float
  const auto r = k.compare(out);
  EXPECT_EQ(r[1].status, Outcome::Pass) << r[1].reason;
  EXPECT_EQ(r[1].max_abs, Case::kTol);
  EXPECT_EQ(r[1].over, 0u);
}

TEST(Compare, SumAlphaIsCompared) {
  Case k;
  RenderOutput out = k.exact();
  out.passes[2][4 * 0 + 3] = 0.5f;
  const auto r = k.compare(out);
  EXPECT_EQ(r[2].status, Outcome::Fail);
  EXPECT_EQ(r[2].worst.channel, 3);
  EXPECT_EQ(r[2].channels[3].over, 1u);
  // Terms compare only RGB: their alpha is not judged.
  out = k.exact();
  out.passes[0][3] = 0.5f;
  EXPECT_EQ(k.compare(out)[0].status, Outcome::Pass);
}

TEST(Compare, NanWhereTheReferenceIsFiniteFails) {
  Case k;
  RenderOutput out = k.exact();
  out.passes[1][4 * 2 + 0] = std::numeric_limits<float>::quiet_NaN();
  out.passes[1][4 * 3 + 2] = std::numeric_limits<float>::infinity();
  const auto r = k.compare(out);
  EXPECT_EQ(r[1].status, Outcome::Fail);
  EXPECT_EQ(r[1].nan_count, 1u);
  EXPECT_EQ(r[1].inf_count, 1u);
  EXPECT_NE(r[1].reason.find("NaN"), std::string::npos) << r[1].reason;
  ASSERT_TRUE(r[1].worst.valid);
  EXPECT_FALSE(std::isfinite(r[1].worst.value));
  // The finite statistics are over the finite samples only.
  EXPECT_EQ(r[1].max_abs, 0);
  EXPECT_EQ(r[1].channels[0].counted, 3u);
  EXPECT_EQ(r[0].status, Outcome::Pass);
}

TEST(Compare, NanOnAnAmbiguousSampleStillFails) {
  Case k;
  k.tol.ambiguous[0][2] = kNearSpecularStep;
  RenderOutput out = k.exact();
  out.passes[0][4 * 2 + 1] = std::numeric_limits<float>::quiet_NaN();
  const auto r = k.compare(out);
  EXPECT_EQ(r[0].status, Outcome::Fail);
  EXPECT_EQ(r[0].nan_count, 1u);
}

TEST(Compare, UndefinedReferenceIsExcludedAndCounted) {
  Case k;
  k.ev.values[0][4 * 1 + 0] = kNaN;  // the reference itself is unspecified here
  k.ev.values[0][4 * 1 + 1] = kInf;
  RenderOutput out = k.exact();
  out.passes[0][4 * 1 + 0] = std::numeric_limits<float>::quiet_NaN();
  out.passes[0][4 * 1 + 1] = 0.f;
  const auto r = k.compare(out);
  EXPECT_EQ(r[0].status, Outcome::Pass) << r[0].reason;
  EXPECT_EQ(r[0].undefined, 1u);
  EXPECT_EQ(r[0].channels[0].undefined, 1u);
  EXPECT_EQ(r[0].channels[1].undefined, 1u);
  EXPECT_EQ(r[0].channels[0].counted, 3u);
  EXPECT_EQ(r[0].nan_count, 0u);
  EXPECT_TRUE(std::isfinite(r[0].max_abs));
}

TEST(Compare, AmbiguousSamplesAreExcludedAndCounted) {
  Case k;
  k.tol.ambiguous[0][0] = kNearSpecularStep;
  k.tol.ambiguous[0][3] = kNearSpotCutoff | kIllConditioned;
  RenderOutput out = k.exact();
  out.passes[0][0] = 100.f;      // far off, but ambiguous
  out.passes[0][4 * 3 + 2] = -5.f;
  const auto r = k.compare(out);
  EXPECT_EQ(r[0].status, Outcome::Pass) << r[0].reason;
  EXPECT_EQ(r[0].ambiguous, 2u);
  EXPECT_EQ(r[0].channels[0].ambiguous, 2u);
  EXPECT_EQ(r[0].channels[0].counted, 2u);
  EXPECT_EQ(r[0].max_abs, 0);
  EXPECT_EQ(r[0].over, 0u);
}

TEST(Compare, WrongPassCountFailsEveryTermWithTheReason) {
  Case k;
  RenderOutput out = k.exact();
  out.passes.pop_back();
  const auto r = k.compare(out);
  ASSERT_EQ(r.size(), 3u);
  for (const auto& t : r) {
    EXPECT_EQ(t.status, Outcome::Fail);
    EXPECT_NE(t.reason.find("2 passes"), std::string::npos) << t.reason;
    EXPECT_NE(t.reason.find("expected 3"), std::string::npos) << t.reason;
  }
  out = k.exact();
  out.passes.emplace_back(16, 0.f);
  for (const auto& t : k.compare(out)) EXPECT_EQ(t.status, Outcome::Fail);
}

TEST(Compare, WrongPassSizeFailsEveryTermWithTheReason) {
  Case k;
  RenderOutput out = k.exact();
  out.passes[1].resize(12);
  const auto r = k.compare(out);
  for (const auto& t : r) {
    EXPECT_EQ(t.status, Outcome::Fail) << t.term.label();
    EXPECT_NE(t.reason.find("12 floats"), std::string::npos) << t.reason;
  }
}

TEST(Compare, MaxUlpIsErrorOverTheUlpOfTheFloatReference) {
  Case k;
  RenderOutput out = k.exact();
  // ref 0.5: ULP(0.5f) = 2^-24; 3 ULPs up.
  out.passes[0][0] = std::nextafter(std::nextafter(std::nextafter(0.5f, 1.f), 1.f), 1.f);
  EXPECT_DOUBLE_EQ(k.compare(out)[0].max_ulp, 3);
  EXPECT_DOUBLE_EQ(k.compare(out)[0].channels[0].max_ulp, 3);
  // ref 0 (below FLT_MIN): the ULP of FLT_MIN, 2^-149.
  out = k.exact();
  out.passes[0][4 * 2 + 0] = 0x1p-140f;
  EXPECT_DOUBLE_EQ(k.compare(out)[0].max_ulp, 512);
  // A reference that is not a float: ref 1/3, float(1/3) is the exact output's value.
  k.ev.values[1][0] = 1.0 / 3;
  out = k.exact();
  const double err = std::abs(static_cast<double>(static_cast<float>(1.0 / 3)) - 1.0 / 3);
  EXPECT_DOUBLE_EQ(k.compare(out)[1].max_ulp, err / 0x1p-25);  // 1/3 in [1/4, 1/2): ULP 2^-25
  EXPECT_LT(k.compare(out)[1].max_ulp, 0.5);
}

TEST(Compare, NotComparedAndOverallStatus) {
  Case k;
  const auto skip = notCompared(k.ev, k.tol, "b", Outcome::Skip, "no context");
  ASSERT_EQ(skip.size(), 3u);
  for (const auto& t : skip) {
    EXPECT_EQ(t.status, Outcome::Skip);
    EXPECT_EQ(t.reason, "no context");
    EXPECT_EQ(t.backend, "b");
  }
  EXPECT_EQ(overallStatus(skip, "b"), Outcome::Skip);
  const auto na = notCompared(k.ev, k.tol, "c", Outcome::NotApplicable, "phong");
  EXPECT_EQ(overallStatus(na, "c"), Outcome::NotApplicable);
  EXPECT_EQ(overallStatus(na, "other"), Outcome::Skip);
  EXPECT_EQ(outcomeName(Outcome::Pass), "pass");
  EXPECT_EQ(outcomeName(Outcome::Fail), "fail");
  EXPECT_EQ(outcomeName(Outcome::Skip), "skip");
  EXPECT_EQ(outcomeName(Outcome::NotApplicable), "n/a");
}

}  // namespace
}  // namespace glp
