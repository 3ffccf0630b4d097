// No silent mistakes: a mistyped command, option, evaluator id or case glob is exit 2 with
// the nearest right name, and a selection of zero cases never runs (and passes) quietly.
// None of these renders anything: each is refused before any evaluator starts.
#include <string>

#include <gtest/gtest.h>

#include "cli_run.hpp"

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
