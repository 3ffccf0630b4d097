// No silent mistakes: a mistyped command, option, evaluator id or case glob is exit 2 with
// the nearest right name, and a selection of zero cases never runs (and passes) quietly.
// None of these renders anything: each is refused before any evaluator starts.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include <nlohmann/json.hpp>

#include "cli_run.hpp"
#include "gl_skip.hpp"

namespace glp {
namespace {

using test::CliRun;
using test::glparity;

void expectRefused(const std::string& args, const std::string& says) {
  const CliRun r = glparity(args);
  EXPECT_EQ(r.code, 2) << args << "\n" << r.out;
  EXPECT_NE(r.out.find(says), std::string::npos) << args << "\n" << r.out;
}

TEST(CliMistakes, AMistypedCommandSuggestsTheCommand) {
  expectRefused("rnu", "unknown command 'rnu' (did you mean 'run'?)");
  expectRefused("sweeep --random 3", "(did you mean 'sweep'?)");
  expectRefused("frobnicate", "unknown command 'frobnicate'; the commands are ");
}

TEST(CliMistakes, AMistypedOptionSuggestsTheOptionOfThatCommand) {
  expectRefused("run --ouput x", "glparity run: unknown option '--ouput' (did you mean '--out'?)");
  expectRefused("sweep --includ 'corpus.*'", "glparity sweep: unknown option '--includ' (did you mean '--include'?)");
  expectRefused("run --jsno=r.json", "unknown option '--jsno' (did you mean '--json'?)");
}

TEST(CliMistakes, AMistypedEvaluatorIdSuggestsTheId) {
  expectRefused("run --no-images --backends ff-osmesa-llvmpip", "(did you mean 'ff-osmesa-llvmpipe'?)");
  expectRefused("sweep --random 2 --backends glsl-vertx-softpipe", "(did you mean 'glsl-vertex-softpipe'?)");
}

TEST(CliMistakes, ACaseGlobThatMatchesNothingIsExitTwoWithTheNearestCases) {
  expectRefused("sweep --include 'nomatch.*'", "--include: nomatch.*: matches no case");
  expectRefused("sweep --include 'lighting.spoot.*'", "did you mean 'lighting.spot.*'?");
  // One glob of several matching nothing is a mistake too.
  expectRefused("sweep --include 'corpus.spot_*,lighting.spoot.*'", "lighting.spoot.*: matches no case");
  expectRefused("sweep --include 'corpus.spot_cutoff_15' --exclude 'corpus.*'", "leaves no case");
}

}  // namespace
}  // namespace glp

namespace glp {
namespace {

// One evaluator grammar for every subcommand: the same item is the same evaluator, the
// same error and the same exit code in run, sweep and explain.
TEST(CliEvaluatorGrammar, AnEglDeviceThatIsNotThereIsExitThreeEverywhere) {
  const std::string scene = std::string(GLP_TEST_DIR) + "/scenes/spot_cutoff_15.json";
  for (const std::string& args : std::vector<std::string>{
           "run '" + scene + "' --no-images --backends ff-egl-device:no-such-device",
        "sweep --include corpus.spot_cutoff_15 --out /tmp/glparity-grammar-sweep --backends ff-egl-device:no-such-device",
        "explain '" + scene + "' --pixel 32,32 --backends ff-egl-device:no-such-device"}) {
    const CliRun r = glparity(args);
    EXPECT_EQ(r.code, 3) << args << "\n" << r.out;
    EXPECT_NE(r.out.find("requested evaluator ff-egl-device:no-such-device is unavailable"), std::string::npos)
        << args << "\n" << r.out;
  }
}

TEST(CliEvaluatorGrammar, AnUnknownUserGlslNameIsTheSameErrorEverywhere) {
  const std::string scene = std::string(GLP_TEST_DIR) + "/scenes/spot_cutoff_15.json";
  for (const std::string& args : std::vector<std::string>{"run '" + scene + "' --no-images --backends user-glsl:nobody",
                                  "sweep --include corpus.spot_cutoff_15 --backends user-glsl:nobody",
                                  "explain '" + scene + "' --pixel 32,32 --backends user-glsl:nobody"})
    expectRefused(args, "--backends: user-glsl:nobody: no --user-glsl file is named \"nobody\"");
}

TEST(CliEvaluatorGrammar, RunAndExplainTakeAUserShaderAsSweepDoes) {
  const std::string scene = std::string(GLP_TEST_DIR) + "/scenes/spot_cutoff_15.json";
  const std::string shader = std::string(GLP_TEST_DIR) + "/user_glsl/correct.vert";
  const std::string json_path = testing::TempDir() + "glparity-user-glsl-run.json";
  const CliRun r = glparity("run '" + scene + "' --no-images --user-glsl '" + shader + "' --json '" + json_path + "'");
  if (r.code == 3) GLP_SKIP_WITHOUT_GL("no EGL context for the user's shader: " << r.out);
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream f(json_path);
  const nlohmann::json j = nlohmann::json::parse(f);
  ASSERT_EQ(j.at("backends").size(), 1u) << "alone, only the user's shader runs";
  EXPECT_EQ(j.at("backends").at(0).at("id"), "user-glsl:correct");
  EXPECT_EQ(j.at("backends").at(0).at("status"), "pass");
  std::remove(json_path.c_str());
  const CliRun e = glparity("explain '" + scene + "' --pixel 32,32 --user-glsl '" + shader + "'");
  EXPECT_EQ(e.code, 0) << e.out;
  EXPECT_NE(e.out.find("user-glsl:correct"), std::string::npos) << e.out;
}

}  // namespace
}  // namespace glp
