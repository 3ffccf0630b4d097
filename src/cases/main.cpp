// glparity-cases: the sweep's case tree x the selected evaluators as GoogleTest tests,
// registered at start-up (nothing is rendered before a test runs), so that any gtest
// runner runs them: ctest (gtest_discover_tests), gtest-parallel, deqp-runner's gtest
// mode, a CI's JUnit view. docs/runners.md describes the names, the options, the shards
// and the runners. Like src/cli/ for glparity, this folder prints and picks the exit
// code: gtest's (0 every test passed or skipped, 1 a test failed), 2 bad input or usage.
#include <fnmatch.h>
#include <signal.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>

#include <gtest/gtest.h>

#include "tools/sweep/test_names.hpp"
#include "cases/options.hpp"
#include "cases/run_case.hpp"
#include "core/errors.hpp"
#include "core/shard.hpp"
#include "gl/common_worker.hpp"
#include "tools/sweep/cases.hpp"
#include "tools/sweep/sweep_backends.hpp"

namespace glp::cases {
namespace {

namespace fs = std::filesystem;

/// Planted faults of the glparity-cases process itself, for testing how a runner copes
/// with a test binary that dies or hangs in the middle of a group (tests/runners/):
/// GLP_CASES_PLANT_CRASH and GLP_CASES_PLANT_HANG hold a glob of gtest names.
struct Planted {
  std::string crash, hang;
};

bool matches(const std::string& glob, const std::string& name) {
  return !glob.empty() && fnmatch(glob.c_str(), name.c_str(), 0) == 0;
}

bool requireGl() {
  const char* v = std::getenv("GLP_REQUIRE_GL");
  return v && *v;
}

class CaseTest : public testing::Test {
 public:
  CaseTest(const Case& c, size_t evaluator, CaseRunner& runner, const Planted& planted, std::string name)
      : case_(c), evaluator_(evaluator), runner_(runner), planted_(planted), name_(std::move(name)) {}

  void TestBody() override {
    if (matches(planted_.crash, name_)) {
      std::fflush(nullptr);
      raise(SIGSEGV);
    }
    if (matches(planted_.hang, name_))
      for (;;) pause();
    const std::string& id = runner_.evaluators()[evaluator_]->id();
    RecordProperty("case", case_.name);
    RecordProperty("evaluator", id);
    if (const std::optional<std::string>& why = runner_.unavailable(evaluator_)) {
      if (requireGl()) GTEST_FAIL() << "GLP_REQUIRE_GL is set but " << id << " is unavailable: " << *why;
      GTEST_SKIP() << "skip: " << id << " is unavailable: " << *why;
    }
    if (const std::optional<std::string>& bad = runner_.unusable(evaluator_)) GTEST_FAIL() << *bad;
    CaseVerdict v;
    try {
      v = runner_.run(case_, evaluator_);
    } catch (const InputError& e) {
      GTEST_FAIL() << e.what();
    }
    RecordProperty("outcome", outcomeName(v.outcome));
    if (v.outcome == Outcome::Skip && requireGl()) GTEST_FAIL() << "GLP_REQUIRE_GL is set but " << v.message;
    if (v.outcome == Outcome::Skip || v.outcome == Outcome::NotApplicable) GTEST_SKIP() << v.message;
    if (v.fails) {
      RecordProperty("reproducer", v.reproducer);
      RecordProperty("replay", v.replay);
      // At the reproducer: "glparity-cases/repro/<case>.json:1: Failure" opens it.
      ADD_FAILURE_AT(v.reproducer.c_str(), 1) << v.message;
      return;
    }
    if (!v.message.empty()) {
      RecordProperty("deviation", v.message);
      std::cout << v.message << "\n";
    }
  }

 private:
  const Case& case_;
  size_t evaluator_;
  CaseRunner& runner_;
  const Planted& planted_;
  std::string name_;
};

std::string envOr(const char* name) {
  const char* v = std::getenv(name);
  return v ? v : "";
}

/// The cases: the sweep's case tree, or the --glp-scenes folders and files alone.
std::vector<Case> catalogue(const CasesOptions& o) {
  CatalogueOptions co;
  co.random = o.random;
  co.seed = o.seed;
  std::vector<std::string> files;
  if (!o.scenes.empty()) {
    co.families = false;
    for (const std::string& s : o.scenes) {
      std::error_code ec;
      if (fs::is_directory(s, ec)) co.corpus_dirs.push_back(s);
      else if (fs::is_regular_file(s, ec)) files.push_back(s);
      else throw InputError(s, "", "no such scene folder or file (--glp-scenes / GLP_CASES_SCENES)");
    }
    co.corpus = !co.corpus_dirs.empty();
  }
  std::vector<Case> all = buildCatalogue(co);
  for (Case& c : sceneFileCases(files)) all.push_back(std::move(c));
  return selectCases(std::move(all), o.include, o.exclude, "");
}

// Kept for the whole run: the tests refer to them.
std::vector<Case> g_cases;
std::unique_ptr<CaseRunner> g_runner;
Planted g_planted;

int registerTests(const std::vector<std::string>& args) {
  const CasesOptions o = parseCasesOptions(args);
  if (o.help) {
    std::cout << casesOptionsHelp();
    return 0;
  }
  g_cases = catalogue(o);
  EvaluatorSelection sel = sweep::selectSweepEvaluators(o.backends, o.user_glsl);
  const Shard shard = resolveShard(o.shard);
  // gtest shards by its own variables; any other source filters the registration, and
  // the flag wins over gtest's variables too (they would shard the shard again).
  const bool by_gtest = shard.source == "GTEST_SHARD_INDEX/GTEST_TOTAL_SHARDS";
  if (!shard.source.empty() && !by_gtest) {
    unsetenv("GTEST_SHARD_INDEX");
    unsetenv("GTEST_TOTAL_SHARDS");
  }
  g_planted = {envOr("GLP_CASES_PLANT_CRASH"), envOr("GLP_CASES_PLANT_HANG")};
  std::vector<std::string> ids;
  for (const auto& b : sel.backends) ids.push_back(b->id());
  const std::string out_dir = o.out_dir.empty() ? defaultOutDir(testing::GTEST_FLAG(output)) : o.out_dir;
  g_runner = std::make_unique<CaseRunner>(std::move(sel.backends),
                                          CaseRunner::Options{out_dir, o.allow_known_deviations, o.timeout_s});
  gl::setPersistentWorkers(o.workers);
  size_t position = 0;
  for (const Case& c : g_cases)
    for (size_t k = 0; k < ids.size(); ++k) {
      if (!by_gtest && !shard.contains(position++)) continue;
      const TestName n = testNameOf(c.name, ids[k]);
      const std::string full = n.full();
      const std::string origin = c.origin.empty() ? std::string(__FILE__) : c.origin;
      testing::RegisterTest(n.suite.c_str(), n.test.c_str(), nullptr, nullptr, origin.c_str(), 1,
                            [&c, k, full]() -> testing::Test* { return new CaseTest(c, k, *g_runner, g_planted, full); });
    }
  return -1;
}

}  // namespace
}  // namespace glp::cases

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);  // takes gtest's flags out of argv
  const std::vector<std::string> args(argv + 1, argv + argc);
  try {
    const int early = glp::cases::registerTests(args);
    if (early >= 0) return early;
  } catch (const glp::InputError& e) {
    std::cerr << "glparity-cases: " << e.what() << "\n";
    return 2;
  }
  const int rc = RUN_ALL_TESTS();
  glp::gl::stopWorkers();
  // A filter that names no test means the run and the listing it came from disagree
  // (other --glp-* options or variables): a failure, not a vacuous pass. gtest's own
  // shards may be empty, and a listing lists what it lists.
  const std::string filter = testing::GTEST_FLAG(filter);
  const bool gtest_sharded = std::getenv("GTEST_TOTAL_SHARDS") && *std::getenv("GTEST_TOTAL_SHARDS");
  if (rc == 0 && !testing::GTEST_FLAG(list_tests) && filter != "*" && !gtest_sharded &&
      testing::UnitTest::GetInstance()->test_to_run_count() == 0) {
    std::cerr << "glparity-cases: no test matches --gtest_filter=" << filter
              << " (a runner listed the tests with other --glp-* options or GLP_CASES_* variables?)\n";
    return 1;
  }
  return rc;
}
