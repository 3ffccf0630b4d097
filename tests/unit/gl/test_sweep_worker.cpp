// Persistent GL workers (src/gl/common_worker.*) and the sweep's handling of a crash
// or hang, with a fake evaluator whose body is the float reference: no GL needed.
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <thread>

#include <gtest/gtest.h>

#include "tools/sweep/cases.hpp"
#include "gl/common_isolate.hpp"
#include "gl/common_worker.hpp"
#include "core/errors.hpp"
#include "reference/evaluate_samples.hpp"
#include "tools/sweep/sweep.hpp"
#include "judge/check.hpp"
#include "check_text.hpp"

namespace glp {
namespace {

/// Renders with the float reference, in a worker when persistent workers are on;
/// crashes (SIGSEGV) on shininess 128 and hangs on shininess 1, like a bad driver.
class FakeEvaluator : public Backend {
 public:
  std::string id() const override { return "fake-float"; }
  std::string description() const override { return "the float reference behind the worker protocol"; }
  EvaluatorKind kind() const override { return EvaluatorKind::Reference; }
  RenderOutput render(const Scene& scene, const SampleSet& samples, const std::vector<Pass>& passes) override {
    const size_t n = samples.size();
    auto body = [&](gl::ChildOutput& out) {
      if (scene.state.front.shininess == 128) raise(SIGSEGV);
      if (scene.state.front.shininess == 1) std::this_thread::sleep_for(std::chrono::seconds(60));
      // One thread: a forked child has no reference thread pool.
      const auto ev = ref::evaluateSamples<float>(scene.state, scene.eyeFromObject, samples, 1);
      for (size_t k = 0; k < passes.size(); ++k)
        for (size_t i = 0; i < 4 * n; ++i) out.data[k * 4 * n + i] = ev.values[k][i];
      out.renderer = "fake pid " + std::to_string(getpid());
    };
    gl::IsolateOptions o;
    o.backend = id();
    o.timeout_s = timeout_s;
    gl::IsolatedResult r = gl::runEvaluatorBody(o, passes.size() * n * 4, body, scene, samples, passes,
                                                [this](const Scene& s, const SampleSet& ss, const std::vector<Pass>& ps) {
                                                  return render(s, ss, ps);
                                                });
    RenderOutput out;
    for (size_t k = 0; k < passes.size(); ++k)
      out.passes.emplace_back(r.data.begin() + std::ptrdiff_t(k * n * 4), r.data.begin() + std::ptrdiff_t((k + 1) * n * 4));
    out.renderer = r.renderer;
    return out;
  }
  double timeout_s = 30;
};

/// Renders a small case with shininess `s` through `e`, checks the values against the
/// float reference, and returns the renderer text (which names the rendering pid).
std::string renderCase(FakeEvaluator& e, double shininess) {
  Scene s = parseScene(R"({"mesh": {"type": "sphere", "level": 3},
      "image": {"width": 16, "height": 16}, "lights": [{}], "material": {"specular": [1, 1, 1]}})", "t.json").at(0);
  s.state.front.shininess = s.state.back.shininess = shininess;
  const SampleSet samples = rasterizeSamples(s.mesh, s.eyeFromObject, s.clipFromEye, s.width, s.height);
  const RenderOutput out = e.render(s, samples, makePasses(s.state));
  const auto ev = ref::evaluateSamples<float>(s.state, s.eyeFromObject, samples);
  EXPECT_EQ(out.passes.size(), ev.values.size());
  for (size_t k = 0; k < out.passes.size() && k < ev.values.size(); ++k)
    EXPECT_EQ(out.passes[k], ev.values[k]) << "pass " << k;
  return out.renderer;
}

struct Workers : ::testing::Test {
  void SetUp() override { gl::setPersistentWorkers(true); }
  void TearDown() override {
    gl::stopWorkers();
    gl::setPersistentWorkers(false);
    gl::setWorkerRecycleJobs(400);
  }
  std::string render(FakeEvaluator& e, double shininess) { return renderCase(e, shininess); }
};

TEST_F(Workers, KeepTheirProcessAcrossRendersAndRestartAfterACrash) {
  FakeEvaluator e;
  const std::string first = render(e, 10);
  EXPECT_EQ(render(e, 20), first) << "the same worker serves the next job";
  EXPECT_NE(first, "fake pid " + std::to_string(getpid())) << "not in this process";
  try {
    render(e, 128);
    FAIL() << "the crash must throw";
  } catch (const BackendError& x) {
    EXPECT_NE(std::string(x.what()).find("crashed with signal 11"), std::string::npos) << x.what();
    EXPECT_EQ(x.outcome, Outcome::Crash) << "known from the exit status, not the text";
  }
  const std::string after = render(e, 10);
  EXPECT_NE(after, first) << "a fresh worker after the crash";
  EXPECT_EQ(render(e, 10), after);
}

TEST_F(Workers, AreKilledAtTheDeadlineAndReplaced) {
  FakeEvaluator e;
  e.timeout_s = 1;
  const std::string first = render(e, 10);
  const auto t0 = std::chrono::steady_clock::now();
  try {
    render(e, 1);
    FAIL() << "the hang must throw";
  } catch (const BackendError& x) {
    EXPECT_NE(std::string(x.what()).find("timeout after 1 s"), std::string::npos) << x.what();
    EXPECT_EQ(x.outcome, Outcome::Timeout) << "known from the deadline, not the text";
  }
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(10));
  EXPECT_NE(render(e, 10), first);
}

TEST_F(Workers, AreRecycledAfterSomeJobsAndOnePerConcurrentCaller) {
  FakeEvaluator e;
  gl::setWorkerRecycleJobs(2);
  const std::string a = render(e, 10);
  EXPECT_EQ(render(e, 10), a);
  EXPECT_NE(render(e, 10), a) << "recycled after 2 jobs";
  gl::setWorkerRecycleJobs(0);
  if (gl::kForkUnsafeAllocator)
    GTEST_SKIP() << "the concurrent part: this sanitized build's allocator is not fork-safe (a worker forked "
                    "while the other thread allocates may hang; common_isolate.hpp); the normal build runs it";
  std::string t1, t2;
  std::thread x([&] { t1 = render(e, 10); });
  std::thread y([&] { t2 = render(e, 20); });
  x.join();
  y.join();
  EXPECT_FALSE(t1.empty() || t2.empty());
}

TEST(WorkersOff, TheBodyRunsInAFreshChildPerRender) {
  FakeEvaluator e;
  const std::string a = renderCase(e, 10), b = renderCase(e, 10);
  EXPECT_NE(a, b) << "one child per render";
}

TEST(CheckTimeout, ReadsAsATimeoutOfThatEvaluatorInATestsMessage) {
  FakeEvaluator e;
  e.timeout_s = 1;
  Scene s = parseScene(R"({"mesh": {"type": "sphere", "level": 2},
      "image": {"width": 8, "height": 8}, "lights": [{}], "material": {"specular": [1, 1, 1], "shininess": 1}})",
                       "t.json").at(0);
  std::vector<Backend*> ev{&e};
  CheckOptions opt;
  opt.jobs = 2;  // bounded by parallelFor where forking from two threads is unsafe
  const CaseResult cr = checkScene(s, ev, opt);
  ASSERT_EQ(cr.backends.size(), 1u);
  EXPECT_EQ(cr.backends[0].status, Outcome::Timeout);
  ASSERT_FALSE(cr.results.empty());
  for (const TermComparison& r : cr.results) {
    EXPECT_EQ(r.status, Outcome::Fail) << "the terms of a render that hung are failures";
    const std::string text = termFailureText(cr, r);
    EXPECT_EQ(text.rfind("fake-float did not render: timeout (", 0), 0u) << text;
    EXPECT_EQ(text.find("no known deviation"), std::string::npos) << text;
  }
}

TEST(SweepCrash, IsRecordedForThatCaseAndTheSweepGoesOn) {
  FakeEvaluator e;
  e.timeout_s = 2;
  cases::CatalogueOptions o;
  o.corpus = false;
  const std::vector<cases::Case> picked =
      cases::selectCases(cases::buildCatalogue(o), {"lighting.baseline", "lighting.shininess.*"}, {"*backlit"}, "");
  ASSERT_EQ(picked.size(), 4u);  // baseline (s23), s0, s1 (hangs), s128 (crashes)
  sweep::SweepOptions opt;
  opt.out_dir = (std::filesystem::temp_directory_path() / ("glparity-sweep-crash-" + std::to_string(getpid()))).string();
  opt.jobs = 2;
  opt.timeout_s = 2;
  opt.max_evaluations = 12;
  std::vector<Backend*> ev{&e};
  const sweep::SweepResult r = sweep::runSweep(picked, ev, opt);
  std::filesystem::remove_all(opt.out_dir);  // (images: none for a crash or a hang)
  ASSERT_EQ(r.cases.size(), 4u);
  std::map<std::string, Outcome> got;
  for (const auto& c : r.cases) got[c.name] = c.evaluators.at(0).outcome;
  EXPECT_EQ(got["lighting.baseline"], Outcome::Pass);
  EXPECT_EQ(got["lighting.shininess.s0"], Outcome::Pass);
  EXPECT_EQ(got["lighting.shininess.s1"], Outcome::Timeout);
  EXPECT_EQ(got["lighting.shininess.s128"], Outcome::Crash);
  for (const auto& c : r.cases) {
    const sweep::EvaluatorResult& x = c.evaluators.at(0);
    if (x.outcome == Outcome::Crash) {
      EXPECT_NE(x.reason.find("crashed with signal 11"), std::string::npos) << x.reason;
      EXPECT_FALSE(c.reproducer.empty());
      // The crash is reduced: it still crashes with fewer features, shininess 128 kept.
      ASSERT_FALSE(x.reduced.empty()) << x.reduced_note;
      EXPECT_NE(x.reduced_note.find("shininess 128"), std::string::npos) << x.reduced_note;
    }
    if (x.outcome == Outcome::Timeout) {
      EXPECT_NE(x.reduced_note.find("not reduced"), std::string::npos);
    }
  }
}

}  // namespace
}  // namespace glp
