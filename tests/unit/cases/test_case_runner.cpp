// cases/run_case.hpp: one glparity-cases test, a case on one evaluator, through the
// sweep's check. A pass, a failure with its terms, reproducer and replay command, a
// known deviation (failing unless allowed), n/a. The GL parts skip without a context.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "cases/run_case.hpp"
#include "core/scene.hpp"
#include "core/scene_write.hpp"
#include "gl/selection.hpp"
#include "gl_skip.hpp"
#include "tools/sweep/cases.hpp"

namespace glp::cases {
namespace {

namespace fs = std::filesystem;

const Case& caseNamed(const std::string& name) {
  static const std::vector<Case> all = buildCatalogue(CatalogueOptions{});
  for (const Case& c : all)
    if (c.name == name) return c;
  throw std::logic_error("no case " + name);
}

struct Runner : ::testing::Test {
  fs::path out = fs::temp_directory_path() / ("glparity-case-runner-" + std::to_string(getpid()));
  void TearDown() override { fs::remove_all(out); }
  CaseRunner make(const std::string& ids, bool allow = false) {
    return CaseRunner(selectEvaluators(ids).backends, CaseRunner::Options{out.string(), allow, 60});
  }
};

TEST_F(Runner, APassWritesNothing) {
  CaseRunner r = make("reference-float");
  ASSERT_FALSE(r.unavailable(0));
  const CaseVerdict v = r.run(caseNamed("lighting.baseline"), 0);
  EXPECT_EQ(v.outcome, Outcome::Pass);
  EXPECT_FALSE(v.fails);
  EXPECT_EQ(v.reproducer, "");
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(Runner, AFailureNamesItsTermsAndWritesAReproducerThatReplays) {
  CaseRunner r = make("glsl-vertex-llvmpipe+bug-attenuation-off-ambient");
  if (auto why = r.unavailable(0)) GLP_SKIP_WITHOUT_GL(*why);
  const CaseVerdict v = r.run(caseNamed("lighting.attenuation.constant"), 0);
  EXPECT_EQ(v.outcome, Outcome::Fail);
  EXPECT_TRUE(v.fails);
  // The term the bug changes, its error against its tolerance, the worst pixel.
  EXPECT_NE(v.message.find("lighting.attenuation.constant on glsl-vertex-llvmpipe+bug-attenuation-off-ambient: fail"),
            std::string::npos) << v.message;
  EXPECT_NE(v.message.find("light0.ambient: max |err| "), std::string::npos) << v.message;
  EXPECT_NE(v.message.find(" > tolerance "), std::string::npos) << v.message;
  EXPECT_NE(v.message.find("worst pixel ("), std::string::npos) << v.message;
  EXPECT_EQ(v.reproducer, (out / "repro" / "lighting.attenuation.constant.json").string());
  EXPECT_NE(v.message.find("reproducer: " + v.reproducer), std::string::npos) << v.message;
  EXPECT_EQ(v.replay, "glparity run " + v.reproducer + " --backends glsl-vertex-llvmpipe+bug-attenuation-off-ambient");
  EXPECT_NE(v.message.find("replay:     " + v.replay), std::string::npos) << v.message;
  // The reproducer is the case's scene, and fails the same way when checked again.
  std::ifstream f(v.reproducer);
  std::ostringstream text;
  text << f.rdbuf();
  const Scene back = parseScene(text.str(), v.reproducer).at(0);
  EXPECT_EQ(sceneDifference(materialize(caseNamed("lighting.attenuation.constant")), back), "");
  Case again = caseNamed("lighting.attenuation.constant");
  again.scene = back;
  EXPECT_EQ(r.run(again, 0).outcome, Outcome::Fail);
}

TEST_F(Runner, AKnownDeviationFailsUnlessAllowed) {
  for (bool allow : {false, true}) {
    CaseRunner r = make("ff-osmesa-llvmpipe", allow);
    if (auto why = r.unavailable(0)) GLP_SKIP_WITHOUT_GL(*why);
    const CaseVerdict v = r.run(caseNamed("corpus.shininess_0_attenuated_spot"), 0);
    EXPECT_EQ(v.outcome, Outcome::Deviation) << v.message;
    EXPECT_EQ(v.fails, !allow);
    EXPECT_NE(v.message.find("mesa-ff-shininess0-lit-exponent"), std::string::npos) << v.message;
    EXPECT_EQ(v.reproducer.empty(), allow);
  }
}

TEST_F(Runner, NotApplicableIsNoFailure) {
  CaseRunner r = make("ff-osmesa-llvmpipe");
  // n/a is decided before any render: no context needed.
  const CaseVerdict v = r.run(caseNamed("corpus.default.phong-23"), 0);
  EXPECT_EQ(v.outcome, Outcome::NotApplicable);
  EXPECT_FALSE(v.fails);
  EXPECT_NE(v.message.find("n/a: "), std::string::npos) << v.message;
}

TEST_F(Runner, AUserShaderThatDoesNotCompileIsUnusableNotUnavailable) {
  const fs::path shader = fs::temp_directory_path() / ("glparity-case-runner-" + std::to_string(getpid()) + ".vert");
  std::ofstream(shader) << "void main() { this does not compile; }\n";
  CaseRunner r(selectEvaluators("", {"bad=" + shader.string()}).backends, CaseRunner::Options{out.string(), false, 60});
  ASSERT_EQ(r.evaluators().size(), 1u);
  if (auto why = r.unavailable(0)) GLP_SKIP_WITHOUT_GL(*why);
  const std::optional<std::string>& bad = r.unusable(0);
  fs::remove(shader);
  ASSERT_TRUE(bad) << "the test fails with the compiler's message";
  EXPECT_NE(bad->find("does not compile"), std::string::npos) << *bad;
}

TEST_F(Runner, AnEvaluatorIsProbedOnce) {
  CaseRunner r = make("reference-float,ff-osmesa-llvmpipe");
  const std::optional<std::string>* first = &r.unavailable(1);
  EXPECT_EQ(first, &r.unavailable(1)) << "the cached answer";
}

}  // namespace
}  // namespace glp::cases
