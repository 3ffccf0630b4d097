// End-to-end tests of the glparity executable: exit codes, the JSON report's keys,
// images, and that a failed run leaves existing outputs alone.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include <gtest/gtest.h>

#include "cli_run.hpp"
#include <nlohmann/json.hpp>

#include "gl_skip.hpp"
#include "gl/selection.hpp"

namespace glp {
namespace {

namespace fs = std::filesystem;

using test::CliRun;
using test::glparity;

std::string scene(const std::string& name) { return std::string(GLP_TEST_DIR) + "/scenes/" + name; }

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("glparity-cli-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  bool haveGl(const std::string& id) {
    auto sel = selectBackends(id);
    auto why = sel.backends.at(0)->unavailableReason();
    if (why) reason_ = *why;
    return !why;
  }
  fs::path dir_;
  std::string reason_;
};

TEST_F(Cli, PassingRunExitsZeroWithJsonAndImages) {
  if (!haveGl("ff-osmesa-llvmpipe")) GLP_SKIP_WITHOUT_GL(reason_);
  const fs::path json = dir_ / "r.json", out = dir_ / "img";
  CliRun r = glparity("run '" + scene("directional.json") + "' --backends reference-float,ff-osmesa-llvmpipe --json '" +
                   json.string() + "' --out '" + out.string() + "' --exr --verbose");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("light0.diffuse"), std::string::npos) << "--verbose shows every term: " << r.out;
  EXPECT_NE(r.out.find("inside the GL evaluators"), std::string::npos) << r.out;
  std::ifstream f(json);
  nlohmann::json j = nlohmann::json::parse(f);
  EXPECT_EQ(j.at("status"), "pass");
  EXPECT_NE(j.at("scene").get<std::string>().find("directional.json"), std::string::npos);
  ASSERT_EQ(j.at("backends").size(), 2u);
  for (auto& b : j.at("backends"))
    for (const char* k : {"id", "renderer", "available", "reason"}) EXPECT_TRUE(b.contains(k)) << k;
  EXPECT_NE(j["backends"][1]["renderer"].get<std::string>().find("llvmpipe"), std::string::npos);
  ASSERT_FALSE(j.at("results").empty());
  std::set<std::string> terms;
  for (auto& res : j.at("results")) {
    for (const char* k : {"term", "light", "model", "backend", "status", "samples", "max_abs", "rms", "max_ulp",
                          "tolerance", "time_ms", "worst"})
      EXPECT_TRUE(res.contains(k)) << k;
    terms.insert(res["term"]);
    EXPECT_EQ(res["status"], "pass");
    EXPECT_GT(res["samples"].get<int>(), 100);
    if (res["term"] == "scene_ambient" || res["term"] == "sum" || res["term"] == "emission")
      EXPECT_TRUE(res["light"].is_null());
    else
      EXPECT_EQ(res["light"], 0);
  }
  EXPECT_TRUE(terms.count("diffuse") && terms.count("specular") && terms.count("sum"));
  // Images: per evaluator and term, PNG and (with --exr) EXR, and error maps.
  bool png = false, exr = false, err = false;
  for (auto& e : fs::recursive_directory_iterator(out)) {
    const std::string n = e.path().filename().string();
    png = png || n == "light0.diffuse.png";
    exr = exr || n == "light0.diffuse.exr";
    err = err || n == "light0.diffuse.error.png";
    EXPECT_EQ(n.find(".tmp"), std::string::npos) << "temporary file left: " << e.path();
  }
  EXPECT_TRUE(png && exr && err);
}

// The default report: short, no line over 120 columns, the verdict on the last line;
// the failing term named with its error against its tolerance; no images without --out.
TEST_F(Cli, TheDefaultReportIsShortWithTheVerdictLastAndWritesNoImages) {
  if (!haveGl("ff-osmesa-llvmpipe")) GLP_SKIP_WITHOUT_GL(reason_);
  auto lines = [](const std::string& text) {
    std::vector<std::string> v;
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);) v.push_back(l);
    return v;
  };
  auto columns = [](const std::string& l) {
    size_t n = 0;
    for (unsigned char ch : l) n += (ch & 0xC0) != 0x80;
    return n;
  };
  const std::string run = "cd '" + dir_.string() + "' && " +
                          test::cliCommand("run --backends 'reference-float,ff-osmesa-llvmpipe,glsl-vertex-*'") + " 2>&1";
  const CliRun pass = test::runShell(run);
  ASSERT_EQ(pass.code, 0) << pass.out;
  const std::vector<std::string> pl = lines(pass.out);
  ASSERT_FALSE(pl.empty());
  EXPECT_LE(pl.size(), 40u) << pass.out;
  for (const std::string& l : pl) EXPECT_LE(columns(l), 120u) << l;
  EXPECT_EQ(pl.back(), "overall: pass");
  // One line per evaluator over the three cases: verdict, cases per outcome, worst term.
  bool ff_line = false;
  for (const std::string& l : pl)
    ff_line = ff_line || (l.rfind("ff-osmesa-llvmpipe ", 0) == 0 && l.find(" pass ") != std::string::npos &&
                          l.find("2 pass, 1 n/a") != std::string::npos && l.find("light0.") != std::string::npos);
  EXPECT_TRUE(ff_line) << pass.out;
  EXPECT_NE(pass.out.find("n/a on default/phong-23"), std::string::npos) << pass.out;
  size_t entries = 0;
  for (auto& e : fs::directory_iterator(dir_)) entries += e.path().filename() != "." ? 1 : 0;
  EXPECT_EQ(entries, 0u) << "a run without --out wrote something into the working directory";

  const CliRun fail = glparity("run '" + scene("attenuation_linear.json") + "' --backends ff-osmesa-llvmpipe,glsl-vertex-llvmpipe+bug-attenuation-off-ambient");
  EXPECT_EQ(fail.code, 1) << fail.out;
  const std::vector<std::string> fl = lines(fail.out);
  ASSERT_FALSE(fl.empty());
  EXPECT_EQ(fl.back(), "overall: fail");
  EXPECT_NE(fail.out.find("failing (case, evaluator, term"), std::string::npos) << fail.out;
  EXPECT_NE(fail.out.find("glsl-vertex-llvmpipe+bug-attenuation-off-ambient light0.ambient"), std::string::npos) << fail.out;
  for (const std::string& l : fl) EXPECT_LE(columns(l), 120u) << l;
}

// Colour: --color always and never as asked; auto only on a terminal, and not with
// NO_COLOR set (script(1) gives the command a terminal).
TEST_F(Cli, VerdictsAreColouredWhenAskedOrOnATerminalWithoutNoColor) {
  const std::string run = "run '" + scene("directional.json") + "' --backends reference-float --no-images";
  const CliRun always = glparity(run + " --color always");
  EXPECT_EQ(always.code, 0) << always.out;
  EXPECT_NE(always.out.find("\x1b[32mpass\x1b[0m"), std::string::npos) << always.out;
  EXPECT_NE(always.out.find("overall: \x1b[32mpass\x1b[0m"), std::string::npos) << always.out;
  for (const std::string& mode : {std::string(" --color never"), std::string()}) {
    const CliRun plain = glparity(run + mode);  // a pipe: auto is off
    EXPECT_EQ(plain.code, 0) << plain.out;
    EXPECT_EQ(plain.out.find('\x1b'), std::string::npos) << mode << ": " << plain.out;
  }
  if (test::runShell("command -v script >/dev/null 2>&1").code != 0) GTEST_SKIP() << "script(1) is not installed";
  const std::string cmd = test::cliCommand(run + " 2>/dev/null");
  const CliRun tty = test::runShell("script -qec \"" + cmd + "\" /dev/null");
  EXPECT_NE(tty.out.find("\x1b[32mpass"), std::string::npos) << "auto on a terminal: " << tty.out;
  const CliRun no_color = test::runShell("NO_COLOR=1 script -qec \"" + cmd + "\" /dev/null");
  EXPECT_EQ(no_color.out.find("\x1b[32m"), std::string::npos) << "NO_COLOR on a terminal: " << no_color.out;
  EXPECT_NE(no_color.out.find("overall: pass"), std::string::npos) << no_color.out;
}

TEST_F(Cli, PlantedBugExitsOneAndNamesTheTerm) {
  if (!haveGl("glsl-vertex-llvmpipe")) GLP_SKIP_WITHOUT_GL(reason_);
  const fs::path json = dir_ / "r.json";
  CliRun r = glparity("run '" + scene("attenuation_linear.json") +
                   "' --no-images --backends glsl-vertex-llvmpipe+bug-attenuation-off-ambient --json '" +
                   json.string() + "'");
  ASSERT_EQ(r.code, 1) << r.out;
  std::ifstream f(json);
  nlohmann::json j = nlohmann::json::parse(f);
  EXPECT_EQ(j.at("status"), "fail");
  bool ambient_failed = false;
  for (auto& res : j.at("results")) {
    if (res["label"] == "light0.ambient") ambient_failed = res["status"] == "fail";
    if (res["label"] == "light0.diffuse" || res["label"] == "light0.specular") {
      EXPECT_EQ(res["status"], "pass");
    }
  }
  EXPECT_TRUE(ambient_failed);
}

TEST_F(Cli, BadSceneExitsTwoNamingFileAndFieldAndKeepsOutputs) {
  const fs::path bad = dir_ / "bad.json", json = dir_ / "r.json";
  { std::ofstream(bad) << R"({"mesh": {"type": "sphere"}, "lights": [{"spot_cutoff": 95}]})"; }
  { std::ofstream(json) << "previous"; }
  CliRun r = glparity("run '" + bad.string() + "' --no-images --json '" + json.string() + "'");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("bad.json"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("/lights/0/spot_cutoff"), std::string::npos) << r.out;
  std::ifstream f(json);
  std::stringstream ss;
  ss << f.rdbuf();
  EXPECT_EQ(ss.str(), "previous") << "a failed run must not clobber existing outputs";
}

TEST_F(Cli, UsageErrorsExitTwo) {
  EXPECT_EQ(glparity("run --no-such-option").code, 2);
  EXPECT_EQ(glparity("").code, 2);
  CliRun r = glparity("run --backends no-such-evaluator --no-images");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("no-such-evaluator"), std::string::npos) << r.out;
  r = glparity("run '" + (dir_ / "missing.json").string() + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("missing.json"), std::string::npos) << r.out;
}

TEST_F(Cli, RequestedEvaluatorUnavailableExitsThree) {
  // With no EGL vendor library, the EGL evaluators cannot make a context.
  CliRun r = glparity("run '" + scene("directional.json") + "' --no-images --backends glsl-vertex-llvmpipe",
                   "__EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("unavailable"), std::string::npos) << r.out;
}

TEST_F(Cli, BackendsListsEveryEvaluator) {
  CliRun r = glparity("backends");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("reference-float"), std::string::npos);
  EXPECT_NE(r.out.find("attenuation-off-ambient"), std::string::npos);
}

// The progress line is drawn on stderr, so only when stderr is a terminal: `run 2>log`
// on a terminal leaves no control characters in the log, and `run >file` still shows it.
// script(1) (util-linux, in every Debian) gives the command a terminal.
TEST_F(Cli, TheProgressLineIsDrawnOnlyWhenStderrIsATerminal) {
  if (test::runShell("command -v script >/dev/null 2>&1").code != 0) GTEST_SKIP() << "script(1) is not installed";
  const std::string run =
      test::cliCommand("run '" + scene("directional.json") + "' --backends reference-float --no-images --color never");
  const fs::path log = dir_ / "stderr.log", out = dir_ / "stdout.txt";
  // stdout the terminal, stderr a file.
  const CliRun a = test::runShell("script -qec \"" + run + " 2>'" + log.string() + "'\" /dev/null");
  EXPECT_EQ(a.code, 0) << a.out;
  std::ifstream in(log, std::ios::binary);
  const std::string err((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(err.find('\r'), std::string::npos) << "a carriage return in the redirected stderr";
  EXPECT_EQ(err.find('\x1b'), std::string::npos) << "an escape sequence in the redirected stderr";
  EXPECT_NE(a.out.find("overall: pass"), std::string::npos) << "the report went to the terminal: " << a.out;
  // stdout a file, stderr the terminal: the progress line shows there.
  const CliRun b = test::runShell("script -qec \"" + run + " >'" + out.string() + "'\" /dev/null");
  EXPECT_EQ(b.code, 0) << b.out;
  EXPECT_NE(b.out.find("[1/"), std::string::npos) << "no progress line on the terminal: " << b.out;
  EXPECT_NE(b.out.find("\x1b[K"), std::string::npos) << b.out;
}

}  // namespace
}  // namespace glp
