// What a sweep writes: JUnit, CSV, the failures file and the baseline comparison,
// on a hand-made result. No GL needed.
#include <regex>

#include <gtest/gtest.h>

#include "core/errors.hpp"
#include "tools/sweep/sweep.hpp"
#include "tools/sweep/sweep_output.hpp"

namespace glp::sweep {
namespace {

size_t count(const std::string& s, const std::string& what) {
  size_t n = 0;
  for (size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

EvaluatorResult result(const std::string& id, Outcome o) {
  EvaluatorResult r;
  r.evaluator = id;
  r.outcome = o;
  r.render_ms = 2;
  if (o == Outcome::Fail || o == Outcome::Deviation) {
    TermFailure f;
    f.term = "light0.specular";
    f.kind = TermKind::Specular;
    f.light = 0;
    f.max_abs = 0.25;
    f.tolerance = 1e-6;
    f.over = 30;
    f.counted = 900;
    f.worst.valid = true;
    f.worst.x = 12;
    f.worst.y = 40;
    f.worst.channel = 1;
    f.worst.value = 0.5;
    f.worst.reference = 0.25;
    f.error_image = "out/images/c/x/light0.specular.error.png";
    if (o == Outcome::Deviation) f.deviation = r.deviation = "mesa-color-material-back-only";
    r.failures.push_back(f);
    r.reason = failureText(f);
  }
  if (o == Outcome::Crash) r.reason = "crashed with signal 11 (Segmentation fault)";
  if (o == Outcome::Skip) r.reason = "no EGL";
  return r;
}

SweepResult sample() {
  SweepResult r;
  r.evaluators = {"ff-osmesa-llvmpipe", "glsl-vertex-llvmpipe"};
  auto add = [&](const std::string& name, Outcome a, Outcome b) {
    CaseOutcome c;
    c.name = name;
    c.group = cases::groupOf(name);
    c.samples = 900;
    c.evaluators = {result("ff-osmesa-llvmpipe", a), result("glsl-vertex-llvmpipe", b)};
    if (a != Outcome::Pass || b != Outcome::Pass) c.reproducer = "out/repro/" + name + ".json";
    r.cases.push_back(c);
  };
  add("lighting.spot.cutoff.c15", Outcome::Pass, Outcome::Fail);
  add("lighting.two_side.on", Outcome::Deviation, Outcome::Pass);
  add("corpus.directional", Outcome::Crash, Outcome::Skip);
  add("corpus.shininess_0", Outcome::Pass, Outcome::Pass);
  return r;
}

TEST(SweepOutput, AFailIsNamedAndReducedByTheTermNoDeviationExplains) {
  // A case that shows a known deviation on emission and fails light0.specular outright.
  EvaluatorResult r = result("ff-osmesa-llvmpipe", Outcome::Fail);
  TermFailure explained = r.failures.front();
  explained.term = "emission";
  explained.kind = TermKind::Emission;
  explained.light = -1;
  explained.deviation = "mesa-color-material-back-only";
  r.failures.insert(r.failures.begin(), explained);
  TermFailure sum = r.failures.back();
  sum.term = "sum";
  sum.kind = TermKind::Sum;
  sum.light = -1;
  r.failures.push_back(sum);
  ASSERT_NE(headlineFailure(r), nullptr);
  EXPECT_EQ(headlineFailure(r)->term, "light0.specular");
  const ReductionTarget t = reductionTarget(r);
  EXPECT_EQ(t.kind, TermKind::Specular);
  EXPECT_EQ(t.light, 0);
  EXPECT_EQ(t.deviation, "") << "the reduced state must fail without a deviation, as the case did";
  // Only the Sum unexplained: the Sum names it.
  r.failures.erase(r.failures.begin() + 1);
  EXPECT_EQ(headlineFailure(r)->term, "sum");
  EXPECT_EQ(reductionTarget(r).kind, TermKind::Sum);
  // A deviation: its first non-Sum term, with the deviation.
  r.outcome = Outcome::Deviation;
  r.failures.pop_back();
  EXPECT_EQ(headlineFailure(r)->term, "emission");
  EXPECT_EQ(reductionTarget(r).deviation, "mesa-color-material-back-only");
}

TEST(SweepOutput, FailureTextNamesTheTermAndTheWorstPixel) {
  const std::string t = sample().cases[0].evaluators[1].reason;
  EXPECT_NE(t.find("light0.specular"), std::string::npos) << t;
  EXPECT_NE(t.find("(12, 40) G = 0.5, reference 0.25"), std::string::npos) << t;
  EXPECT_NE(t.find("tolerance 1e-06"), std::string::npos) << t;
}

TEST(SweepOutput, JunitHasOneTestcasePerCaseAndEvaluator) {
  const std::string x = junitXml(sample());
  EXPECT_EQ(x.rfind("<?xml", 0), 0u);
  EXPECT_EQ(count(x, "<testcase "), 8u);
  EXPECT_NE(x.find("<testsuites name=\"glparity sweep\" tests=\"8\" failures=\"2\" errors=\"1\" skipped=\"1\""),
            std::string::npos)
      << x;
  EXPECT_NE(x.find("name=\"lighting.spot.cutoff.c15 [glsl-vertex-llvmpipe]\""), std::string::npos);
  EXPECT_NE(x.find("<failure type=\"fail\" message=\"light0.specular: max |err| 0.25"), std::string::npos);
  EXPECT_NE(x.find("<failure type=\"deviation\" message=\"known deviation mesa-color-material-back-only"),
            std::string::npos);
  EXPECT_NE(x.find("<error type=\"crash\""), std::string::npos);
  EXPECT_NE(x.find("<skipped message=\"skip: no EGL\"/>"), std::string::npos);
  EXPECT_NE(x.find("heat map: out/images/c/x/light0.specular.error.png"), std::string::npos);
  EXPECT_NE(x.find("reproducer: out/repro/lighting.spot.cutoff.c15.json"), std::string::npos);
  EXPECT_EQ(count(x, "<testsuite "), 3u);  // the groups lighting.spot, lighting.two_side, corpus
  EXPECT_EQ(x.find("0.25 > tolerance"), std::string::npos) << "'>' must be escaped";
  EXPECT_NE(x.find("0.25 &gt; tolerance"), std::string::npos);
}

TEST(SweepOutput, CsvHasEveryCaseAndEvaluatorWithFiguresAndTimings) {
  const std::string c = csvText(sample());
  EXPECT_EQ(count(c, "\n"), 1u + 8u);
  EXPECT_EQ(c.rfind("case,group,evaluator,outcome,", 0), 0u);
  EXPECT_NE(c.find("lighting.spot.cutoff.c15,lighting.spot,glsl-vertex-llvmpipe,fail,,light0.specular,light0.specular,0.25,1e-06"),
            std::string::npos)
      << c;
  EXPECT_NE(c.find("render_ms"), std::string::npos);
}

TEST(SweepOutput, FailuresFileRoundTripsAndDrivesTheBaseline) {
  const SweepResult before = sample();
  const std::string text = failuresText(before);
  const std::vector<FailureEntry> base = parseFailures(text, "f.txt");
  ASSERT_EQ(base.size(), 3u);  // fail, deviation, crash
  EXPECT_EQ(base[1].outcome, "deviation");
  EXPECT_EQ(base[1].detail, "mesa-color-material-back-only");
  EXPECT_THROW(parseFailures("just one field\n", "f.txt"), InputError);

  SweepResult now = sample();
  now.cases[0].evaluators[1] = result("glsl-vertex-llvmpipe", Outcome::Pass);   // fixed
  now.cases[3].evaluators[0] = result("ff-osmesa-llvmpipe", Outcome::Fail);     // new
  const BaselineComparison cmp = compareWithBaseline(now, base, false);
  ASSERT_EQ(cmp.new_failures.size(), 1u);
  EXPECT_EQ(cmp.new_failures[0], std::make_pair(std::string("corpus.shininess_0"), std::string("ff-osmesa-llvmpipe")));
  ASSERT_EQ(cmp.fixed.size(), 1u);
  EXPECT_EQ(cmp.fixed[0].first, "lighting.spot.cutoff.c15");
  EXPECT_EQ(cmp.still_failing.size(), 2u);
  // Without a baseline every failure is new; allowed deviations are none.
  EXPECT_EQ(compareWithBaseline(before, {}, false).new_failures.size(), 3u);
  EXPECT_EQ(compareWithBaseline(before, {}, true).new_failures.size(), 2u);
}

TEST(SweepOutput, SummaryCountsPerGroupAndEvaluator) {
  // pass, fail, deviation, crash, timeout, skip, n/a, flake, total
  const std::string s = summaryTable(sample());
  EXPECT_TRUE(std::regex_search(s, std::regex("\nlighting.spot +1 +1 +0 +0 +0 +0 +0 +0 +2\n"))) << s;
  EXPECT_TRUE(std::regex_search(s, std::regex("\ncorpus +2 +0 +0 +1 +0 +1 +0 +0 +4\n"))) << s;
  EXPECT_TRUE(std::regex_search(s, std::regex("\nall +4 +1 +1 +1 +0 +1 +0 +0 +8\n"))) << s;
}

}  // namespace
}  // namespace glp::sweep
