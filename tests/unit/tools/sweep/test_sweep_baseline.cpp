// Baselines as runners keep them: deqp-runner's failures.csv (written, read back, its
// statuses, its errors), known-flake patterns, and --retry telling a flake (fails, then
// passes) from a failure (fails every time).
#include <gtest/gtest.h>

#include <atomic>
#include <limits>

#include "core/errors.hpp"
#include "reference/evaluate_samples.hpp"
#include "tools/sweep/cases.hpp"
#include "tools/sweep/sweep_baseline.hpp"
#include "tools/sweep/sweep_output.hpp"
#include "tools/sweep/test_names.hpp"

namespace glp::sweep {
namespace {

SweepResult sample() {
  SweepResult r;
  r.evaluators = {"ff-osmesa-llvmpipe", "glsl-vertex-llvmpipe"};
  auto add = [&](const std::string& name, Outcome a, Outcome b) {
    CaseOutcome c;
    c.name = name;
    c.group = cases::groupOf(name);
    EvaluatorResult x, y;
    x.evaluator = r.evaluators[0];
    x.outcome = a;
    x.reason = "light0.specular over";
    y.evaluator = r.evaluators[1];
    y.outcome = b;
    y.reason = "crashed";
    c.evaluators = {x, y};
    r.cases.push_back(c);
  };
  add("lighting.spot.cutoff.c15", Outcome::Fail, Outcome::Pass);
  add("lighting.spot.cutoff.c90", Outcome::Pass, Outcome::Crash);
  add("corpus.default.phong-23", Outcome::Deviation, Outcome::Timeout);
  add("random.s1.00004", Outcome::Skip, Outcome::NotApplicable);
  return r;
}

TEST(SweepBaseline, DeqpFailuresCsvNamesTheTestsAsGlparityCasesDoes) {
  const SweepResult r = sample();
  const std::string text = deqpFailuresText(r);
  const std::string expect = cases::testNameOf("lighting.spot.cutoff.c15", "ff-osmesa-llvmpipe").full() + ",Fail\n" +
                             cases::testNameOf("lighting.spot.cutoff.c90", "glsl-vertex-llvmpipe").full() + ",Crash\n" +
                             cases::testNameOf("corpus.default.phong-23", "ff-osmesa-llvmpipe").full() + ",Fail\n" +
                             cases::testNameOf("corpus.default.phong-23", "glsl-vertex-llvmpipe").full() + ",Timeout\n";
  EXPECT_EQ(text, expect);
  // Read back (with the statuses deqp-runner counts as successes left out), it is the
  // baseline the glparity form gives.
  const std::vector<FailureEntry> back =
      parseDeqpFailures("# a comment\n" + text + "\n" + cases::testNameOf("random.s1.00004", "ff-osmesa-llvmpipe").full() +
                            ",Flake\r\n" + cases::testNameOf("random.s1.00004", "glsl-vertex-llvmpipe").full() + ",Pass\n",
                        "failures.csv");
  const std::vector<FailureEntry> plain = parseFailures(failuresText(r), "failures.txt");
  ASSERT_EQ(back.size(), plain.size());
  for (size_t i = 0; i < back.size(); ++i) {
    EXPECT_EQ(back[i].case_name, plain[i].case_name);
    EXPECT_EQ(back[i].evaluator, plain[i].evaluator);
  }
  EXPECT_EQ(compareWithBaseline(r, back, false).new_failures.size(), 0u);
  EXPECT_EQ(parseFailuresFile(text, "x.csv").size(), 4u);
  EXPECT_TRUE(isDeqpFailuresPath("out/failures.csv"));
  EXPECT_FALSE(isDeqpFailuresPath("out/failures.txt"));
  EXPECT_EQ(failuresFileText(r, "f.csv"), text);
  EXPECT_EQ(failuresFileText(r, "f.txt"), failuresText(r));
}

TEST(SweepBaseline, ABadDeqpLineIsRefusedNamingTheLine) {
  const std::string good = cases::testNameOf("lighting.baseline", "ff-osmesa-llvmpipe").full();
  for (const std::string& bad : {std::string("no comma here"), good + ",Exploded", std::string("Not.aName-at-all,Fail"),
                                 std::string(",Fail")}) {
    try {
      parseDeqpFailures(good + ",Fail\n" + bad + "\n", "baseline.csv");
      ADD_FAILURE() << "accepted: " << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("baseline.csv"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("line 2"), std::string::npos) << e.what();
    }
  }
}

TEST(SweepBaseline, KnownFlakePatternsTurnTheFailuresTheyNameIntoFlakes) {
  SweepResult r = sample();
  const std::vector<FlakePattern> flakes =
      parseFlakes("# flaky on this machine\n^Lighting_Spot\\.\n\nphong-23 \\[glsl-\n", "flakes.txt");
  ASSERT_EQ(flakes.size(), 2u);
  EXPECT_EQ(flakes[1].where, "flakes.txt:4");
  EXPECT_EQ(applyKnownFlakes(r, flakes), 3u);
  EXPECT_EQ(r.cases[0].evaluators[0].outcome, Outcome::Flake);  // by its test name
  EXPECT_NE(r.cases[0].evaluators[0].reason.find("flakes.txt:2"), std::string::npos) << r.cases[0].evaluators[0].reason;
  EXPECT_EQ(r.cases[1].evaluators[1].outcome, Outcome::Flake);
  EXPECT_EQ(r.cases[2].evaluators[0].outcome, Outcome::Deviation);  // a named deviation is not a flake
  EXPECT_EQ(r.cases[2].evaluators[1].outcome, Outcome::Flake);      // by "<case> [<evaluator>]"
  EXPECT_FALSE(failsSweep(Outcome::Flake, false));
  EXPECT_EQ(outcomeName(Outcome::Flake), "flake");
  EXPECT_EQ(parseOutcome("flake"), Outcome::Flake);
  // Flakes are counted apart, and in the JUnit they pass with their story.
  EXPECT_NE(summaryTable(r).find("flake"), std::string::npos);
  const std::string xml = junitXml(r);
  EXPECT_NE(xml.find("<flakyFailure type=\"flake\""), std::string::npos) << xml;
  EXPECT_EQ(deqpFailuresText(r).find("Lighting_Spot"), std::string::npos);
  EXPECT_THROW(parseFlakes("fine\n([unclosed\n", "flakes.txt"), InputError);
}

/// The reference, rounded to float; off by 0.25 on every term in the first `bad` renders.
class FlakyBackend : public Backend {
 public:
  FlakyBackend(std::string id, int bad) : id_(std::move(id)), bad_(bad) {}
  std::string id() const override { return id_; }
  std::string description() const override { return "fails its first renders, then renders right"; }
  EvaluatorKind kind() const override { return EvaluatorKind::Glsl; }
  RenderOutput render(const Scene& scene, const SampleSet& samples, const std::vector<Pass>&) override {
    const auto ev = ref::evaluateSamples<double>(scene.state, scene.eyeFromObject, samples, 1);
    const bool wrong = renders_++ < bad_;
    RenderOutput o;
    for (const auto& p : ev.values) {
      o.passes.emplace_back(p.begin(), p.end());
      if (wrong)
        for (float& v : o.passes.back()) v += 0.25f;
    }
    return o;
  }
  int renders() const { return renders_; }

 private:
  std::string id_;
  int bad_;
  std::atomic<int> renders_{0};
};

TEST(SweepBaseline, RetryTellsAFlakeFromAFailure) {
  const std::vector<cases::Case> cs = cases::sceneFileCases({std::string(GLP_TEST_DIR) + "/scenes/directional.json"});
  ASSERT_FALSE(cs.empty());
  const std::vector<cases::Case> one = {cs.front()};
  FlakyBackend flaky("glsl-flaky", 1), broken("glsl-broken", 1000), fine("glsl-fine", 0);
  SweepOptions o;
  o.reduce = "none";
  o.max_image_cases = 0;
  o.jobs = 1;
  SweepResult r = runSweep(one, {&flaky, &broken, &fine}, o);
  ASSERT_EQ(r.cases.size(), 1u);
  const auto& e = r.cases[0].evaluators;
  ASSERT_EQ(e.size(), 3u);
  ASSERT_EQ(e[0].outcome, Outcome::Fail);
  ASSERT_EQ(e[1].outcome, Outcome::Fail);
  ASSERT_EQ(e[2].outcome, Outcome::Pass);
  EXPECT_EQ(retryFailures(r, one, {&flaky, &broken, &fine}, o, 2), 1u);
  EXPECT_EQ(e[0].outcome, Outcome::Flake);
  EXPECT_NE(e[0].reason.find("passed on retry 1"), std::string::npos) << e[0].reason;
  EXPECT_EQ(e[1].outcome, Outcome::Fail);
  EXPECT_NE(e[1].reason.find("again on 2 retries"), std::string::npos) << e[1].reason;
  EXPECT_EQ(e[2].outcome, Outcome::Pass);
  EXPECT_EQ(flaky.renders(), 2);   // once in the sweep, passed on the first retry
  EXPECT_EQ(broken.renders(), 3);  // the sweep and two retries
  EXPECT_EQ(fine.renders(), 1);    // never run again
  // No retries asked: nothing runs again.
  EXPECT_EQ(retryFailures(r, one, {&flaky, &broken, &fine}, o, 0), 0u);
  EXPECT_EQ(broken.renders(), 3);
}

}  // namespace
}  // namespace glp::sweep
