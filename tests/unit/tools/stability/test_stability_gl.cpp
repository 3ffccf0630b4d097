// The catalogue run on Mesa (stability_run.cpp): the verdicts whose behaviour is known,
// and the robust variant's repairs.
#include <gtest/gtest.h>

#include "gl/backend_fixed.hpp"
#include "gl/backend_glsl.hpp"
#include "gl_skip.hpp"

#include "tools/stability/stability.hpp"
#include "tools/stability/stability_test_util.hpp"

namespace glp::stability {
namespace {

using namespace test_util;

class StabilityGl : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    for (auto& b : makeFixedFunctionBackends())
      if (b->id() == "ff-osmesa-llvmpipe" || (b->id() == "ff-egl-llvmpipe" && !ff_)) ff_ = std::move(b);
    GlslOptions o;
    o.stage = GlslOptions::Stage::PerVertex;
    plain_ = std::make_unique<GlslBackend>(o, "llvmpipe");
    o.robust = true;
    robust_ = std::make_unique<GlslBackend>(o, "llvmpipe");
    o.robust = false;
    o.bug = GlslBug::UnguardedPow;
    unguarded_ = std::make_unique<GlslBackend>(o, "llvmpipe");
    o.robust = true;
    robust_unguarded_ = std::make_unique<GlslBackend>(o, "llvmpipe");
    if (auto why = plain_->unavailableReason()) {
      skip_ = "glsl on llvmpipe unavailable: " + *why;
      return;
    }
    std::vector<Case> cases;
    for (const char* n : {"shininess-0", "shininess-0-attenuated", "magnitude-position", "vertex-at-light",
                          "magnitude-light-position", "attenuation-k2d2-overflow", "shininess-128"})
      cases.push_back(byName(n));
    std::vector<Backend*> bs{plain_.get(), robust_.get(), unguarded_.get(), robust_unguarded_.get()};
    if (ff_ && !ff_->unavailableReason()) bs.push_back(ff_.get());
    Options opt;
    results_ = runCatalogue(cases, bs, opt);
  }
  static void TearDownTestSuite() {
    ff_.reset();
    plain_.reset();
    robust_.reset();
    unguarded_.reset();
    robust_unguarded_.reset();
    results_.clear();
  }
  void SetUp() override {
    if (!skip_.empty()) GLP_SKIP_WITHOUT_GL(skip_);
  }
  static const EvaluatorResult* result(const std::string& c, const std::string& id) {
    for (const CaseResult& r : results_)
      if (r.name == c)
        for (const EvaluatorResult& e : r.evaluators)
          if (e.id == id) return &e;
    return nullptr;
  }
  static inline std::unique_ptr<Backend> ff_, plain_, robust_, unguarded_, robust_unguarded_;
  static inline std::vector<CaseResult> results_;
  static inline std::string skip_;
};

TEST_F(StabilityGl, LlvmpipePowZeroZeroIsADeviationAndTheGuardRepairsIt) {
  const EvaluatorResult* u = result("shininess-0", "glsl-vertex-llvmpipe+bug-unguarded-pow");
  ASSERT_TRUE(u);
  EXPECT_EQ(u->verdict, Verdict::Deviation) << verdictName(u->verdict);
  ASSERT_FALSE(u->deviations.empty());
  EXPECT_NE(u->deviations[0].find("0^0 = 1"), std::string::npos);
  // Named as the core check names it.
  EXPECT_EQ(u->deviation_names, std::vector<std::string>{"llvmpipe-pow-0-0"});
  // The robust variant's guard: pow(0, 0) never reaches llvmpipe.
  const EvaluatorResult* r = result("shininess-0", "glsl-vertex-robust-llvmpipe");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->verdict, Verdict::Ok) << verdictName(r->verdict);
  const EvaluatorResult* p = result("shininess-0", "glsl-vertex-llvmpipe");
  ASSERT_TRUE(p);
  EXPECT_EQ(p->verdict, Verdict::Ok) << "the project's plain GLSL already guards x^0";
}

TEST_F(StabilityGl, MesaFixedFunctionShininessZeroWithAttenuationIsADeviation) {
  if (!ff_ || ff_->unavailableReason()) GLP_SKIP_WITHOUT_GL("no fixed-function llvmpipe evaluator");
  // ffvertex issues LIT with n.VP in the exponent slot: (n.VP)^(n.VP) instead of 1.
  const EvaluatorResult* f = result("shininess-0-attenuated", ff_->id());
  ASSERT_TRUE(f);
  EXPECT_EQ(f->verdict, Verdict::Deviation) << verdictName(f->verdict);
  EXPECT_EQ(f->deviation_names, std::vector<std::string>{"mesa-ff-shininess0-lit-exponent"});
  const EvaluatorResult* d = result("shininess-0", ff_->id());
  ASSERT_TRUE(d);
  EXPECT_EQ(d->verdict, Verdict::Ok) << "a directional light takes the special-cased path";
}

TEST_F(StabilityGl, FloatOverflowOfTheSquaredLengthIsCaughtAndRepaired) {
  const CaseResult* c = nullptr;
  for (const CaseResult& r : results_)
    if (r.name == "magnitude-position") c = &r;
  ASSERT_TRUE(c);
  size_t big = c->samples;
  for (size_t i = 0; i < c->samples; ++i)
    if (std::abs(c->notes[i].axis / 1e20 - 1) < 1e-6) big = i;
  ASSERT_LT(big, c->samples);
  const EvaluatorResult* p = result("magnitude-position", "glsl-vertex-llvmpipe");
  const EvaluatorResult* r = result("magnitude-position", "glsl-vertex-robust-llvmpipe");
  ASSERT_TRUE(p && r);
  const Verdict pv = p->sample_verdict[big];
  EXPECT_TRUE(pv == Verdict::Unstable || pv == Verdict::NonFinite) << verdictName(pv);
  EXPECT_TRUE(p->verdict == Verdict::Unstable || p->verdict == Verdict::NonFinite);
  EXPECT_EQ(r->sample_verdict[big], Verdict::Ok) << verdictName(r->sample_verdict[big]);
  EXPECT_EQ(r->verdict, Verdict::Ok) << verdictName(r->verdict);
}

TEST_F(StabilityGl, TheRobustVariantRepairsTheMagnitudeCases) {
  const std::vector<RobustPair> pairs = compareRobust(results_);
  const RobustPair* pr = nullptr;
  for (const RobustPair& p : pairs)
    if (p.plain == "glsl-vertex-llvmpipe") pr = &p;
  ASSERT_TRUE(pr);
  for (const char* n : {"magnitude-position", "vertex-at-light", "magnitude-light-position", "attenuation-k2d2-overflow"})
    EXPECT_NE(std::find(pr->repaired.begin(), pr->repaired.end(), n), pr->repaired.end()) << n;
  EXPECT_TRUE(pr->regressed.empty());
  const EvaluatorResult* r = result("shininess-128", "glsl-vertex-robust-llvmpipe");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->verdict, Verdict::Ok) << "robustness costs no accuracy on an ordinary case";
  // The guard also repairs the planted unguarded pow.
  const EvaluatorResult* ru = result("shininess-0", "glsl-vertex-robust-llvmpipe+bug-unguarded-pow");
  ASSERT_TRUE(ru);
  EXPECT_EQ(ru->verdict, Verdict::Deviation) << "the planted bug bypasses the guarded twin: it stays a deviation";
}

}  // namespace
}  // namespace glp::stability
