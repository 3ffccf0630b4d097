// The front door: what a new user meets first. Help and messages fit the terminal, a bare
// `glparity` lists the commands, `explain` is short by default, `backends` answers from
// its cache, and no command leaves a worker process behind.
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "cli_run.hpp"
#include "core/provenance.hpp"
#include "gl/selection.hpp"
#include "gl_skip.hpp"

extern char** environ;

namespace glp {
namespace {

namespace fs = std::filesystem;
using test::CliRun;
using test::runShell;

std::vector<std::string> linesOf(const std::string& text) {
  std::vector<std::string> v;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) v.push_back(l);
  return v;
}

size_t columns(const std::string& l) {
  size_t n = 0;
  for (unsigned char ch : l) n += (ch & 0xC0) != 0x80;
  return n;
}

/// Every line fits `width`, or is its indent and one word too long to break.
void expectFits(const std::string& text, size_t width, const std::string& what) {
  for (const std::string& l : linesOf(text)) {
    if (columns(l) <= width) continue;
    const size_t start = l.find_first_not_of(' ');
    EXPECT_EQ(l.find(' ', start), std::string::npos) << what << ": a line of " << columns(l) << " columns: " << l;
  }
}

std::string cli(const std::string& args, const std::string& env = "env -u COLUMNS") {
  return test::cliCommand(args, env);
}

bool glAvailable(const std::string& id, std::string& why) {
  auto sel = selectBackends(id);
  const auto r = sel.backends.at(0)->unavailableReason();
  if (r) why = *r;
  return !r;
}

struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& name)
      : path(fs::temp_directory_path() / ("glparity-front-" + name + "-" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
};

TEST(FrontDoor, HelpIsWrappedToOneHundredColumnsIntoAPipeAndToColumnsWhenSet) {
  for (const char* args : {"--help", "run --help", "sweep --help", "explain --help", "backends --help"}) {
    const CliRun plain = runShell(cli(args));
    ASSERT_EQ(plain.code, 0) << args << plain.out;
    expectFits(plain.out, 100, args);
    const CliRun narrow = runShell(cli(args, "COLUMNS=72"));
    ASSERT_EQ(narrow.code, 0) << args;
    expectFits(narrow.out, 72, std::string(args) + " with COLUMNS=72");
    EXPECT_GT(linesOf(narrow.out).size(), linesOf(plain.out).size()) << args << ": COLUMNS changes nothing";
  }
}

TEST(FrontDoor, BareGlparityListsEveryCommand) {
  const CliRun r = runShell(cli("") + " 2>&1");
  EXPECT_EQ(r.code, 2) << r.out;
  for (const char* c : {"run", "sweep", "merge", "explain", "figure", "list", "backends", "state", "report"})
    EXPECT_NE(r.out.find("\n  " + std::string(c) + " "), std::string::npos) << c << " is not listed:\n" << r.out;
  expectFits(r.out, 100, "bare glparity");
}

TEST(FrontDoor, ALongMessageIsWrappedWithItsListOnLinesOfItsOwnOnATerminalWidth) {
  const CliRun wide = runShell(cli("run --no-images --backends ff-osmesa-llvmpip", "COLUMNS=80") + " 2>&1");
  EXPECT_EQ(wide.code, 2) << wide.out;
  expectFits(wide.out, 80, "unknown evaluator");
  bool list_line = false;
  for (const std::string& l : linesOf(wide.out)) list_line = list_line || l.rfind("  known: ", 0) == 0;
  EXPECT_TRUE(list_line) << "the list of known evaluators starts a line of its own:\n" << wide.out;
  EXPECT_NE(wide.out.find("(did you mean"), std::string::npos) << wide.out;
  // Into a pipe without COLUMNS a message stays one line, for grep.
  const CliRun piped = runShell(cli("run --no-images --backends ff-osmesa-llvmpip") + " 2>&1");
  EXPECT_EQ(linesOf(piped.out).size(), 1u) << piped.out;
}

TEST(FrontDoor, TheShardMessageNamesTheRangeAndTheOneBasedForm) {
  const CliRun r = runShell(cli("sweep --random 2 --shard 2/2") + " 2>&1");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("0 to 1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1/2"), std::string::npos) << "the 1-based index 2 is shard 1/2: " << r.out;
  EXPECT_NE(r.out.find("CI_NODE_INDEX"), std::string::npos) << r.out;
}

TEST(FrontDoor, ListTakesSeveralGlobsAndCommaLists) {
  const CliRun spot = runShell(cli("list 'lighting.spot.*'"));
  const CliRun pair = runShell(cli("list 'pairwise.*'"));
  ASSERT_EQ(spot.code, 0) << spot.out;
  ASSERT_EQ(pair.code, 0) << pair.out;
  const size_t both = linesOf(spot.out).size() + linesOf(pair.out).size();
  const CliRun two = runShell(cli("list 'lighting.spot.*' 'pairwise.*'"));
  const CliRun comma = runShell(cli("list 'lighting.spot.*,pairwise.*'"));
  EXPECT_EQ(two.code, 0) << two.out;
  EXPECT_EQ(linesOf(two.out).size(), both);
  EXPECT_EQ(comma.out, two.out);
  const CliRun bad = runShell(cli("list 'lighting.spot.*' 'nomatch.*'") + " 2>&1");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.out.find("nomatch.*: matches no case"), std::string::npos) << bad.out;
}

TEST(FrontDoor, AMistypedVariantSuggestsTheNearestAndAMissingFileSaysSo) {
  const CliRun v = runShell(cli("explain --pixel 128,100 --no-evaluators --variant blin-23") + " 2>&1");
  EXPECT_EQ(v.code, 2) << v.out;
  EXPECT_NE(v.out.find("did you mean 'blinn-23'?"), std::string::npos) << v.out;
  const CliRun b = runShell(cli("sweep --random 2 --baseline /nonexistent/failures.txt") + " 2>&1");
  EXPECT_EQ(b.code, 2) << b.out;
  EXPECT_NE(b.out.find("/nonexistent/failures.txt: cannot read the baseline failures file: no such file"),
            std::string::npos)
      << b.out;
}

TEST(FrontDoor, TheMesaVersionOfACoreProfileEndsBeforeTheComma) {
  EXPECT_EQ(mesaVersionOf("4.5 (Core Profile) Mesa 22.3.6, GLSL 4.50"), "22.3.6");
  EXPECT_EQ(mesaVersionOf("4.5 (Compatibility Profile) Mesa 22.3.6"), "22.3.6");
  EXPECT_EQ(mesaVersionOf("3.3 (Core Profile) Mesa 23.1.0-devel (git-abc)"), "23.1.0-devel");
}

TEST(FrontDoor, ExplainIsShortByDefaultAndSaysWhyTheSampleLiesWhereItDoes) {
  const CliRun s = runShell(cli("explain --pixel 128,100 --backends reference-float"));
  ASSERT_EQ(s.code, 0) << s.out;
  const CliRun f = runShell(cli("explain --pixel 128,100 --backends reference-float --full"));
  ASSERT_EQ(f.code, 0) << f.out;
  expectFits(s.out, 100, "explain");
  // One variant (the first), the others named; --full explains all three.
  EXPECT_NE(s.out.find("glparity explain: default/phong-23"), std::string::npos) << s.out;
  EXPECT_EQ(s.out.find("glparity explain: default/blinn-23"), std::string::npos) << s.out;
  EXPECT_NE(s.out.find("default/blinn-23"), std::string::npos) << "the other variants are named: " << s.out;
  EXPECT_NE(f.out.find("glparity explain: default/blinn-23"), std::string::npos);
  EXPECT_LT(linesOf(s.out).size() * 4, linesOf(f.out).size()) << s.out;
  // Per term its equation, the reference and the evaluator's value with its difference.
  for (const char* term : {"light0.diffuse = ", "light0.specular = ", "sum = "})
    EXPECT_NE(s.out.find(term), std::string::npos) << term << "\n" << s.out;
  size_t deltas = 0;
  for (const std::string& l : linesOf(s.out)) deltas += l.find("reference-float") == 2 && l.find(" Δ ") != std::string::npos;
  EXPECT_EQ(deltas, 4u) << "one value and difference per term (ambient, diffuse, specular, sum):\n" << s.out;
  EXPECT_NE(s.out.find("(128.75, 100.75)"), std::string::npos) << s.out;
  EXPECT_NE(s.out.find("provoking vertex"), std::string::npos) << "why the sample is off the centre: " << s.out;
  const CliRun one = runShell(cli("explain --pixel 128,100 --backends reference-float --variant blinn-23"));
  EXPECT_NE(one.out.find("glparity explain: default/blinn-23"), std::string::npos) << one.out;
}

TEST(FrontDoor, BackendsAnswersFromItsCacheUntilItsKeyChanges) {
  TempDir cache("cache");
  const std::string env = "env -u COLUMNS XDG_CACHE_HOME='" + cache.path.string() + "'";
  auto listing = [](const std::string& out) {
    std::string evaluators;  // the lines of the evaluators, without the note on where they came from
    for (const std::string& l : linesOf(out))
      if (l.find(" available ") != std::string::npos || l.find(" unavailable ") != std::string::npos) evaluators += l + "\n";
    return evaluators;
  };
  const CliRun first = runShell(cli("backends", env));
  ASSERT_TRUE(first.code == 0 || first.code == 3) << first.out;
  EXPECT_NE(first.out.find("probed now"), std::string::npos) << first.out;
  ASSERT_TRUE(fs::exists(cache.path / "glparity" / "backends.json"));
  const CliRun second = runShell(cli("backends", env));
  EXPECT_EQ(second.code, first.code);
  EXPECT_NE(second.out.find("from the cache"), std::string::npos) << second.out;
  EXPECT_EQ(listing(second.out), listing(first.out));
  EXPECT_FALSE(listing(first.out).empty()) << first.out;
  // A variable that chooses a driver is part of the key; --refresh and --no-cache probe.
  EXPECT_NE(runShell(cli("backends", env + " LP_NUM_THREADS=1")).out.find("probed now"), std::string::npos);
  EXPECT_NE(runShell(cli("backends --refresh", env)).out.find("probed now"), std::string::npos);
  EXPECT_NE(runShell(cli("backends --no-cache", env)).out.find("probed now (--no-cache)"), std::string::npos);
  // A damaged cache is ignored and rewritten, never an error.
  std::ofstream(cache.path / "glparity" / "backends.json") << "{not json";
  const CliRun damaged = runShell(cli("backends", env));
  EXPECT_EQ(damaged.code, first.code) << damaged.out;
  EXPECT_NE(damaged.out.find("probed now"), std::string::npos) << damaged.out;
  EXPECT_NE(runShell(cli("backends", env)).out.find("from the cache"), std::string::npos);
}

/// The pids of the processes in process group `pgid` (from /proc).
std::vector<pid_t> processGroup(pid_t pgid) {
  std::vector<pid_t> r;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream f(e.path() / "stat");
    std::string stat((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    const size_t close = stat.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream in(stat.substr(close + 2));
    std::string state;
    long ppid = 0, pgrp = 0;
    in >> state >> ppid >> pgrp;
    if (pgrp == pgid) r.push_back(static_cast<pid_t>(std::stol(name)));
  }
  return r;
}

// As CI runners and timing tools do: run the command in a process group of its own, wait
// for it, and look for processes of that group left behind.
TEST(FrontDoor, RunLeavesNoWorkerProcessBehind) {
  std::string why;
  if (!glAvailable("ff-osmesa-llvmpipe", why)) GLP_SKIP_WITHOUT_GL(why);
  const std::string scene = std::string(GLP_TEST_DIR) + "/scenes/directional.json";
  std::vector<std::string> args = {GLP_CLI_PATH, "run", scene, "--no-images", "-q", "--backends",
                                   "ff-osmesa-llvmpipe,ff-egl-llvmpipe,glsl-vertex-llvmpipe"};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attr, 0);
  pid_t pid = -1;
  ASSERT_EQ(posix_spawn(&pid, GLP_CLI_PATH, nullptr, &attr, argv.data(), environ), 0);
  posix_spawnattr_destroy(&attr);
  // Its workers are started while it runs: the group holds more than glparity itself.
  size_t most = 0;
  int status = 0;
  for (;;) {
    const pid_t w = waitpid(pid, &status, WNOHANG);
    if (w == pid) break;
    ASSERT_EQ(w, 0);
    most = std::max(most, processGroup(pid).size());
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_TRUE(WIFEXITED(status)) << status;
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_GT(most, 1u) << "no worker process was seen while the run ran";
  const std::vector<pid_t> left = processGroup(pid);
  std::string pids;
  for (pid_t p : left) pids += " " + std::to_string(p);
  EXPECT_TRUE(left.empty()) << "left behind:" << pids;
  for (pid_t p : left) ::kill(p, SIGKILL);
}

TEST(FrontDoor, RunOutWritesThePngsByDefaultTheExrsWithExrAndNamesTheFoldersItWrote) {
  std::string why;
  if (!glAvailable("ff-osmesa-llvmpipe", why)) GLP_SKIP_WITHOUT_GL(why);
  TempDir dir("images");
  const std::string scene = std::string(GLP_TEST_DIR) + "/scenes/directional.json";
  for (const bool exr : {false, true}) {
    const fs::path out = dir.path / (exr ? "exr" : "png");
    const CliRun r = runShell(cli("run '" + scene + "' --backends reference-float,ff-osmesa-llvmpipe --out '" +
                                  out.string() + "'" + (exr ? " --exr" : "")));
    ASSERT_EQ(r.code, 0) << r.out;
    size_t pngs = 0, exrs = 0;
    for (const auto& e : fs::recursive_directory_iterator(out)) {
      const std::string n = e.path().filename().string();
      pngs += n.size() > 4 && n.substr(n.size() - 4) == ".png";
      exrs += n.size() > 4 && n.substr(n.size() - 4) == ".exr";
    }
    EXPECT_GT(pngs, 0u);
    EXPECT_EQ(exrs, exr ? pngs : 0u) << "an EXR beside each PNG with --exr, none without";
    // The folders the report names are there, each with the evaluator's term images.
    const size_t at = r.out.find("a folder per case: ");
    ASSERT_NE(at, std::string::npos) << r.out;
    const std::string folder = r.out.substr(at + 19, r.out.find(';', at) - at - 19);
    EXPECT_TRUE(fs::exists(out / folder / "ff-osmesa-llvmpipe" / "sum.png")) << folder;
    EXPECT_TRUE(fs::exists(out / folder / "ff-osmesa-llvmpipe" / "sum.error.png")) << folder;
  }
}

}  // namespace
}  // namespace glp
