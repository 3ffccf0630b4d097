// `glparity explain` as a command: its JSON lines equal the reference's, an evaluator's
// value is shown beside the reference, and a pixel without a sample exits 2.
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "cli_run.hpp"
#include <nlohmann/json.hpp>

#include "gl_skip.hpp"
#include "gl/selection.hpp"
#include "tools/teach/teach_explain.hpp"

namespace glp::teach {
namespace {

std::string testScene(const std::string& name) { return std::string(GLP_TEST_DIR) + "/scenes/" + name; }

struct Loaded {
  Scene scene;
  SampleSet samples;
};

Loaded load(const std::string& path) {
  Loaded l{loadSceneFile(path).at(0), {}};
  l.samples = rasterizeSamples(l.scene.mesh, l.scene.eyeFromObject, l.scene.clipFromEye, l.scene.width, l.scene.height);
  return l;
}

struct CliRun {
  int code = -1;
  std::string out, err;
};

CliRun glparity(const std::string& args) {
  const std::string errfile = testing::TempDir() + "/teach_explain_stderr_" + std::to_string(::getpid());
  const std::string cmd = "'" + std::string(GLP_CLI_PATH) + "' " + args + " 2>'" + errfile + "'";
  CliRun r;
  const test::CliRun s = test::runShell(cmd);
  r.code = s.code;
  r.out = s.out;
  std::array<char, 4096> buf;
  size_t n;
  if (FILE* f = std::fopen(errfile.c_str(), "r")) {
    while ((n = fread(buf.data(), 1, buf.size(), f)) > 0) r.err.append(buf.data(), n);
    std::fclose(f);
  }
  std::remove(errfile.c_str());
  return r;
}

TEST(ExplainCli, JsonLinesMatchTheReference) {
  for (const char* name : {"positional.json", "two_side_hemisphere.json", "separate_specular.json"}) {
    SCOPED_TRACE(name);
    const Loaded l = load(testScene(name));
    const size_t i = l.samples.size() / 2;
    const std::string px = std::to_string(l.samples.px[i]) + "," + std::to_string(l.samples.py[i]);
    CliRun r = glparity("explain '" + testScene(name) + "' --pixel " + px + " --no-evaluators --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    const Explanation want = explainSample(l.scene, l.samples, i);
    ASSERT_EQ(j["lines"].size(), want.lines.size());
    for (size_t k = 0; k < want.lines.size(); ++k) {
      EXPECT_EQ(j["lines"][k]["key"], want.lines[k].key);
      for (size_t c = 0; c < want.lines[k].value.size(); ++c)
        EXPECT_DOUBLE_EQ(j["lines"][k]["value"][c].get<double>(), want.lines[k].value[c]) << want.lines[k].key;
    }
  }
}

TEST(ExplainCli, EvaluatorValueBesideTheReference) {
  auto sel = selectBackends("ff-osmesa-llvmpipe");
  if (auto why = sel.backends.at(0)->unavailableReason()) GLP_SKIP_WITHOUT_GL("ff-osmesa-llvmpipe: " << *why);
  const Loaded l = load(testScene("spot_cutoff_15.json"));
  const size_t i = l.samples.size() / 2;
  const std::string px = std::to_string(l.samples.px[i]) + "," + std::to_string(l.samples.py[i]);
  CliRun r = glparity("explain '" + testScene("spot_cutoff_15.json") + "' --pixel " + px +
                   " --backends ff-osmesa-llvmpipe --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["evaluators"][0]["status"], "rendered") << j["evaluators"].dump();
  for (const auto& t : j["terms"]) {
    if (t["ambiguous"].get<bool>()) continue;  // near a step: either side is right
    const auto& got = t["evaluators"]["ff-osmesa-llvmpipe"];
    for (int c = 0; c < 3; ++c)
      EXPECT_LE(std::abs(got[c].get<double>() - t["reference"][c].get<double>()), t["tolerance"][c].get<double>())
          << t["label"];
  }
  CliRun text = glparity("explain '" + testScene("spot_cutoff_15.json") + "' --pixel " + px + " --backends ff-osmesa-llvmpipe");
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_NE(text.out.find("ff-osmesa-llvmpipe"), std::string::npos);
  EXPECT_NE(text.out.find("within tolerance"), std::string::npos) << text.out;
}

TEST(ExplainCli, NoSampleExitsTwo) {
  CliRun r = glparity("explain '" + testScene("two_side_hemisphere.json") + "' --pixel 0,0 --no-evaluators");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no sample at that pixel"), std::string::npos) << r.err;
  CliRun bad = glparity("explain '" + testScene("two_side_hemisphere.json") + "' --pixel nonsense --no-evaluators");
  EXPECT_EQ(bad.code, 2) << bad.err;
}

}  // namespace
}  // namespace glp::teach
