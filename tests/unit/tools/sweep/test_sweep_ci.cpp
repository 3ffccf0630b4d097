// CI's seeded random sweep: 300 random states over llvmpipe and softpipe fixed function
// and the GLSL evaluator, with JUnit, CSV and the summary, failing only on a failure that
// tests/sweep/random-300-seed1.failures does not hold (see tests/sweep/README.md).
#include "gl_skip.hpp"
#include "test_sweep_util.hpp"

namespace glp::sweep_test {
namespace {

using SweepCi = TempDirTest;

TEST_F(SweepCi, SeededRandomStatesHaveNoNewFailures) {
  for (const char* id : {"ff-osmesa-llvmpipe", "ff-osmesa-softpipe", "glsl-vertex-llvmpipe"})
    if (auto why = unavailable(id)) GLP_SKIP_WITHOUT_GL(*why);
  const std::string baseline = std::string(GLP_TEST_DIR) + "/sweep/random-300-seed1.failures";
  const CliRun r = glparity(
      "sweep --no-corpus --no-families --random 300 --seed 1 "
      "--backends ff-osmesa-llvmpipe,ff-osmesa-softpipe,glsl-vertex-llvmpipe --reduce signature --max-reductions 3 "
      "--images 3 --baseline '" + baseline + "' --out '" + path("out") + "' --junit '" + path("j.xml") + "' --csv '" +
      path("r.csv") + "'");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out.find("new failures"), std::string::npos) << r.out;
  const std::string x = readText(path("j.xml"));
  size_t testcases = 0;
  for (size_t p = x.find("<testcase "); p != std::string::npos; p = x.find("<testcase ", p + 1)) ++testcases;
  EXPECT_EQ(testcases, 900u);
  const std::string csv = readText(path("r.csv"));
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 901);
  EXPECT_NE(r.out.find("\nrandom.s1 "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" 900\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("states/min"), std::string::npos);
}

}  // namespace
}  // namespace glp::sweep_test
