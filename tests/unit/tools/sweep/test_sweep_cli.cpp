// `glparity list`, `glparity sweep` and `glparity devices` end to end: the case tree,
// shards, JUnit and CSV, exit codes, known deviations and baselines.
#include <cstdio>
#include <set>

#include <nlohmann/json.hpp>

#include "gl_skip.hpp"
#include "test_sweep_util.hpp"

namespace glp::sweep_test {
namespace {

std::set<std::string> lines(const std::string& text) {
  std::set<std::string> out;
  std::istringstream in(text);
  std::string l;
  while (std::getline(in, l))
    if (!l.empty()) out.insert(l);
  return out;
}

/// The first CSV column of every data row.
std::vector<std::string> csvCases(const std::string& csv) {
  std::vector<std::string> out;
  std::istringstream in(csv);
  std::string l;
  std::getline(in, l);  // header
  while (std::getline(in, l)) out.push_back(l.substr(0, l.find(',')));
  return out;
}

using SweepCli = TempDirTest;

TEST_F(SweepCli, ListPrintsTheCaseTree) {
  CliRun r = glparity("list");
  ASSERT_EQ(r.code, 0) << r.out;
  const std::set<std::string> all = lines(r.out);
  for (const char* n : {"lighting.spot.cutoff_edge.exp128", "corpus.directional", "pairwise.000", "lighting.baseline"})
    EXPECT_TRUE(all.count(n)) << n;
  r = glparity("list 'lighting.spot.*'");
  ASSERT_EQ(r.code, 0);
  for (const std::string& n : lines(r.out)) EXPECT_EQ(n.rfind("lighting.spot.", 0), 0u) << n;
  r = glparity("list --random 3 --seed 9 'random.*'");
  EXPECT_EQ(lines(r.out), (std::set<std::string>{"random.s9.00000", "random.s9.00001", "random.s9.00002"}));
  r = glparity("list --tree");
  EXPECT_NE(r.out.find("\ncorpus ("), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\n  spot ("), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\n      exp128\n"), std::string::npos) << r.out;
  EXPECT_EQ(glparity("list 'no.such.*'").code, 2);
}

TEST_F(SweepCli, TwoShardsTogetherRunEveryCaseExactlyOnce) {
  const std::string sel =
      "--no-corpus --include 'pairwise.*,lighting.spot.*,random.*' --random 25 --seed 3 --backends reference-float";
  std::set<std::string> expected;
  for (const char* glob : {"pairwise.*", "lighting.spot.*", "random.*"})
    for (const std::string& n : lines(glparity("list --no-corpus --random 25 --seed 3 '" + std::string(glob) + "'").out))
      expected.insert(n);
  ASSERT_GT(expected.size(), 40u);
  ASSERT_EQ(glparity("sweep " + sel + " --shard 0/2 --out '" + path("a") + "' --csv '" + path("a.csv") + "'").code, 0);
  // The second shard from gtest's variables, as a CI runner that shards test binaries sets them.
  const CliRun r = glparity("sweep " + sel + " --out '" + path("b") + "' --csv '" + path("b.csv") + "'",
                            "GTEST_TOTAL_SHARDS=2 GTEST_SHARD_INDEX=1 GTEST_SHARD_STATUS_FILE='" + path("status") + "'");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("(shard 1/2 of "), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(path("status"))) << "GTEST_SHARD_STATUS_FILE is touched";
  std::multiset<std::string> seen;
  for (const char* f : {"a.csv", "b.csv"})
    for (const std::string& c : csvCases(readText(path(f)))) seen.insert(c);
  EXPECT_EQ(std::set<std::string>(seen.begin(), seen.end()), expected);
  for (const std::string& c : expected) EXPECT_EQ(seen.count(c), 1u) << c;
}

TEST_F(SweepCli, JunitAndCsvHaveEveryCaseTimesEvaluator) {
  const CliRun r = glparity("sweep --no-corpus --include 'lighting.*' --backends 'reference-*' --out '" + path("o") +
                            "' --junit '" + path("j.xml") + "' --csv '" + path("r.csv") + "'");
  ASSERT_EQ(r.code, 0) << r.out;
  const size_t cases = lines(glparity("list --no-corpus 'lighting.*'").out).size();
  size_t evaluators = 0;  // the evaluator lines ("<id>  available|unavailable  ..."), not the notes after them
  for (const std::string& l : lines(glparity("backends --backends 'reference-*'").out)) {
    std::istringstream w(l);
    std::string id, status;
    w >> id >> status;
    evaluators += status == "available" || status == "unavailable";
  }
  const std::string x = readText(path("j.xml"));
  size_t testcases = 0;
  for (size_t p = x.find("<testcase "); p != std::string::npos; p = x.find("<testcase ", p + 1)) ++testcases;
  EXPECT_EQ(testcases, cases * evaluators);
  EXPECT_EQ(csvCases(readText(path("r.csv"))).size(), cases * evaluators);
  // The summary: a row per group, pass / fail / ... / total.
  EXPECT_NE(r.out.find("group (case x evaluator)"), std::string::npos);
  EXPECT_NE(r.out.find("\nlighting.spot "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("states/min"), std::string::npos);
}

TEST_F(SweepCli, BadInputAndUnavailableEvaluators) {
  EXPECT_EQ(glparity("sweep --shard 2/2 --backends reference-float").code, 2);
  EXPECT_EQ(glparity("sweep --shard x --backends reference-float").code, 2);
  {
    std::ofstream f(path("list.txt"));
    f << "lighting.baseline\nlighting.no_such_case\n";
  }
  CliRun r = glparity("sweep --cases '" + path("list.txt") + "' --backends reference-float --out '" + path("o") + "'");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("lighting.no_such_case"), std::string::npos);
  EXPECT_EQ(glparity("sweep --backends no-such-evaluator").code, 2);
  EXPECT_EQ(glparity("sweep --backends user-glsl:nothing").code, 2);
  EXPECT_FALSE(fs::exists(path("o")));
  // A named EGL device that is not there: the evaluator is unavailable (exit 3).
  r = glparity("sweep --include lighting.baseline --backends reference-float,ff-egl-device:no-such-device --out '" +
               path("o3") + "'");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("ff-egl-device:no-such-device"), std::string::npos);
}

TEST_F(SweepCli, DevicesListsTheEglDevices) {
  const CliRun r = glparity("devices");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(r.out.find("ff-egl-device:") != std::string::npos || r.out.find("no EGL devices") != std::string::npos)
      << r.out;
}

class SweepCliGl : public TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    for (const char* id : {"ff-osmesa-llvmpipe", "ff-egl-llvmpipe"})
      if (auto why = unavailable(id)) GLP_SKIP_WITHOUT_GL(*why);
  }
};

TEST_F(SweepCliGl, KnownDeviationsFailUnlessAllowedAndAreNamed) {
  const std::string args = "sweep --include corpus.color_material_back_only --backends ff-osmesa-llvmpipe --reduce none";
  CliRun r = glparity(args + " --out '" + path("a") + "' --junit '" + path("j.xml") + "'");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("known deviations"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("mesa-color-material-back-only"), std::string::npos);
  EXPECT_NE(readText(path("j.xml")).find("<failure type=\"deviation\" message=\"known deviation mesa-color-material-back-only"),
            std::string::npos);
  r = glparity(args + " --allow-known-deviations --out '" + path("b") + "'");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("mesa-color-material-back-only x1"), std::string::npos) << r.out;
  // `glparity run` replays the reproducer: the same failure, the same worst value.
  const std::string repro = path("a/repro/corpus.color_material_back_only.json");
  ASSERT_TRUE(fs::exists(repro));
  r = glparity("run '" + repro + "' --no-images --backends ff-osmesa-llvmpipe --json '" + path("run.json") + "'");
  EXPECT_EQ(r.code, 1) << r.out;
  const std::string run_json = readText(path("run.json"));
  EXPECT_NE(run_json.find("\"deviation\": \"mesa-color-material-back-only\""), std::string::npos);
  // The figures (outcome to worst reference: CSV columns 4 to 20) are the case's own.
  auto figures = [](const std::string& csv) {
    const std::string row = csv.substr(csv.find('\n') + 1);
    std::vector<std::string> f;
    std::istringstream in(row);
    std::string x;
    while (f.size() < 20 && std::getline(in, x, ',')) f.push_back(x);
    return std::vector<std::string>(f.begin() + 3, f.end());
  };
  r = glparity(args + " --out '" + path("c") + "' --csv '" + path("c.csv") + "'");
  r = glparity("sweep --scene '" + repro + "' --backends ff-osmesa-llvmpipe --reduce none --out '" + path("d") +
               "' --csv '" + path("d.csv") + "'");
  EXPECT_EQ(figures(readText(path("d.csv"))), figures(readText(path("c.csv"))))
      << "the reproducer fails exactly as the case did";
}

TEST_F(SweepCliGl, TheReducedReproducerReplaysWithGlparityRunAndGlparityState) {
  CliRun r = glparity("sweep --include corpus.color_material_back_only --backends ff-osmesa-llvmpipe --out '" +
                      path("o") + "'");
  ASSERT_EQ(r.code, 1) << r.out;
  const std::string reduced = path("o/repro/corpus.color_material_back_only.ff-osmesa-llvmpipe.min.json");
  ASSERT_TRUE(fs::exists(reduced)) << r.out;
  const std::string description = nlohmann::json::parse(readText(reduced)).at("description").get<std::string>();
  // "... reduced for ff-osmesa-llvmpipe: TERM: max |err| M > ..., worst pixel (X, Y) C = ..."
  const std::string lead = "reduced for ff-osmesa-llvmpipe: ";
  const size_t at = description.find(lead);
  ASSERT_NE(at, std::string::npos) << description;
  const size_t t0 = at + lead.size();
  const std::string term = description.substr(t0, description.find(':', t0) - t0);
  const size_t w = description.find("worst pixel (", t0);
  ASSERT_NE(w, std::string::npos) << description;
  int x = -1, y = -1;
  char channel = '?';
  ASSERT_EQ(std::sscanf(description.c_str() + w, "worst pixel (%d, %d) %c", &x, &y, &channel), 3) << description;
  // The command the description gives, as it is: the same term fails at the same worst pixel.
  const size_t q0 = description.find("`glparity run "), q1 = description.find("` replays it");
  ASSERT_TRUE(q0 != std::string::npos && q1 != std::string::npos && q0 < q1) << description;
  r = glparity(description.substr(q0 + 10, q1 - q0 - 10) + " --no-images --json '" + path("run.json") + "'");
  EXPECT_EQ(r.code, 1) << r.out;
  const nlohmann::json run = nlohmann::json::parse(readText(path("run.json")));
  bool found = false;
  for (const auto& t : run.at("results"))
    if (t.at("label") == term && t.at("backend") == "ff-osmesa-llvmpipe") {
      found = true;
      EXPECT_EQ(t.at("status"), "fail");
      EXPECT_EQ(t.at("deviation"), "mesa-color-material-back-only");
      EXPECT_EQ(t.at("worst").at("x"), x);
      EXPECT_EQ(t.at("worst").at("y"), y);
      EXPECT_EQ(t.at("worst").at("channel"), std::string(1, channel));
    }
  EXPECT_TRUE(found) << term;
  // `glparity state` prints the GL calls of the reduced state: two-sided back colour material.
  r = glparity("state '" + reduced + "'");
  EXPECT_EQ(r.code, 0) << r.out;
  for (const char* call : {"glEnable(GL_LIGHTING);", "glColorMaterial(GL_BACK, GL_DIFFUSE);",
                           "glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);"})
    EXPECT_NE(r.out.find(call), std::string::npos) << call << "\n" << r.out;
}

TEST_F(SweepCliGl, ABaselineMakesOnlyTheNewFailureFailAndReportsTheFixedOne) {
  const std::string cases = "--include 'lighting.attenuation.*,corpus.color_material_back_only' --reduce none";
  const std::string backends = " --backends ff-osmesa-llvmpipe,user-glsl:impl";
  // 1: the correct shader; the fixed-function deviation is the baseline's only failure.
  CliRun r = glparity("sweep " + cases + backends + " --user-glsl impl='" + userGlsl("correct") + "' --out '" +
                      path("1") + "'");
  ASSERT_EQ(r.code, 1) << r.out;
  const std::string base1 = readText(path("1/failures.txt"));
  EXPECT_EQ(lines(base1).size(), 2u) << base1;  // the comment line and the deviation
  // 2: a planted bug under the same evaluator name: exactly one new failure.
  r = glparity("sweep " + cases + backends + " --user-glsl impl='" + userGlsl("weak_light_dropped") + "' --baseline '" +
               path("1/failures.txt") + "' --out '" + path("2") + "'");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("new failures (not in the baseline) (1):\n  lighting.attenuation.weak [user-glsl:impl] fail: "
                       "light0.ambient"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("still failing as in the baseline: 1"), std::string::npos) << r.out;
  // 3: fixed again, against baseline 2: nothing new, the fix reported.
  r = glparity("sweep " + cases + backends + " --user-glsl impl='" + userGlsl("correct") + "' --baseline '" +
               path("2/failures.txt") + "' --out '" + path("3") + "'");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("fixed (failing in the baseline, passing now) (1):\n  lighting.attenuation.weak [user-glsl:impl]"),
            std::string::npos)
      << r.out;
}

}  // namespace
}  // namespace glp::sweep_test
