// cases/options.hpp: glparity-cases's own flags and their environment variables; the
// flag wins over the variable, the variable over the default; bad values name the flag
// or the variable. No GL needed.
#include <map>

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "cases/options.hpp"
#include "core/errors.hpp"

namespace glp::cases {
namespace {

using Vars = std::map<std::string, std::string>;

CasesOptions parse(const std::vector<std::string>& args, const Vars& vars = {}) {
  return parseCasesOptions(args, [vars](const std::string& n) -> std::optional<std::string> {
    const auto it = vars.find(n);
    if (it == vars.end()) return std::nullopt;
    return it->second;
  });
}

std::string refusedFor(const std::vector<std::string>& args, const Vars& vars = {}) {
  try {
    parse(args, vars);
  } catch (const InputError& e) {
    return e.file + (e.where.empty() ? "" : " " + e.where) + ": " + e.reason;
  }
  return "";
}

TEST(CasesOptions, Defaults) {
  const CasesOptions o = parse({});
  EXPECT_EQ(o.backends, "");
  EXPECT_EQ(o.out_dir, "") << "not asked: defaultOutDir decides, never the working folder";
  EXPECT_EQ(o.seed, 1u) << "fixed: a runner lists, then runs, and both must see the same random cases";
  EXPECT_EQ(o.random, 0u);
  EXPECT_EQ(o.timeout_s, 60);
  EXPECT_FALSE(o.allow_known_deviations);
  EXPECT_TRUE(o.workers);
  EXPECT_EQ(o.shard.shard_name, "--glp-shard");
}

TEST(CasesOptions, EveryVariableAndEveryFlag) {
  const Vars env = {{"GLP_CASES_BACKENDS", "reference-float"}, {"GLP_CASES_INCLUDE", "lighting.*,corpus.*"},
                    {"GLP_CASES_EXCLUDE", "corpus.default.*"}, {"GLP_CASES_SCENES", "a,b"},
                    {"GLP_CASES_RANDOM", "5"},                 {"GLP_CASES_SEED", "9"},
                    {"GLP_CASES_OUT", "o"},                    {"GLP_CASES_ALLOW_KNOWN_DEVIATIONS", "1"},
                    {"GLP_CASES_TIMEOUT", "2.5"},              {"GLP_CASES_NO_WORKERS", "yes"},
                    {"GLP_CASES_USER_GLSL", "n=f.vert"}};
  CasesOptions o = parse({}, env);
  EXPECT_EQ(o.backends, "reference-float");
  EXPECT_EQ(o.include, (std::vector<std::string>{"lighting.*", "corpus.*"}));
  EXPECT_EQ(o.exclude, (std::vector<std::string>{"corpus.default.*"}));
  EXPECT_EQ(o.scenes, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(o.random, 5u);
  EXPECT_EQ(o.seed, 9u);
  EXPECT_EQ(o.out_dir, "o");
  EXPECT_TRUE(o.allow_known_deviations);
  EXPECT_EQ(o.timeout_s, 2.5);
  EXPECT_FALSE(o.workers);
  EXPECT_EQ(o.user_glsl, (std::vector<std::string>{"n=f.vert"}));
  // Every flag over its variable, as --glp-x=V and as --glp-x V.
  o = parse({"--glp-backends=ff-*", "--glp-include", "pairwise.*", "--glp-exclude=x", "--glp-scenes=d", "--glp-random=0",
             "--glp-seed", "3", "--glp-out=p", "--glp-allow-known-deviations=0", "--glp-timeout=9", "--glp-no-workers=no",
             "--glp-user-glsl=m=g.vert", "--glp-shard=1/2", "--glp-shard-count", "4"},
            env);
  EXPECT_EQ(o.backends, "ff-*");
  EXPECT_EQ(o.include, (std::vector<std::string>{"pairwise.*"}));
  EXPECT_EQ(o.exclude, (std::vector<std::string>{"x"}));
  EXPECT_EQ(o.scenes, (std::vector<std::string>{"d"}));
  EXPECT_EQ(o.random, 0u);
  EXPECT_EQ(o.seed, 3u);
  EXPECT_EQ(o.out_dir, "p");
  EXPECT_FALSE(o.allow_known_deviations);
  EXPECT_EQ(o.timeout_s, 9);
  EXPECT_TRUE(o.workers);
  EXPECT_EQ(o.user_glsl, (std::vector<std::string>{"m=g.vert"}));
  EXPECT_EQ(o.shard.shard, "1/2");
  EXPECT_EQ(o.shard.shard_count, "4");
  EXPECT_TRUE(parse({"--glp-allow-known-deviations"}).allow_known_deviations) << "a switch alone is on";
  EXPECT_TRUE(parse({"--glp-help"}).help);
  EXPECT_EQ(parse({}, {{"GLP_CASES_OUT", ""}}).out_dir, "") << "an empty variable is unset";
}

// Unasked, the reproducers go beside gtest's report, or into a temporary folder: never
// into the working folder.
TEST(CasesOptions, TheReproducersGoBesideTheReportOrIntoATemporaryFolder) {
  EXPECT_EQ(defaultOutDir("xml:/results/run/report.xml"), "/results/run/glparity-cases");
  EXPECT_EQ(defaultOutDir("json:/results/run/"), "/results/run/glparity-cases");
  EXPECT_EQ(defaultOutDir("xml:report.xml"), "glparity-cases") << "a report in the working folder: beside it";
  const std::string tmp = defaultOutDir("");
  EXPECT_EQ(std::filesystem::path(tmp).parent_path(), std::filesystem::temp_directory_path()) << tmp;
  EXPECT_NE(tmp.find("glparity-cases-" + std::to_string(::getpid())), std::string::npos) << tmp;
}

TEST(CasesOptions, BadValuesNameTheFlagOrVariable) {
  EXPECT_EQ(refusedFor({"--glp-random=-1"}), "--glp-random -1: expected a non-negative integer");
  EXPECT_EQ(refusedFor({}, {{"GLP_CASES_RANDOM", "many"}}), "GLP_CASES_RANDOM many: expected a non-negative integer");
  EXPECT_EQ(refusedFor({"--glp-timeout=0"}), "--glp-timeout 0: expected a positive number of seconds");
  EXPECT_EQ(refusedFor({}, {{"GLP_CASES_TIMEOUT", "nan"}}), "GLP_CASES_TIMEOUT nan: expected a positive number of seconds");
  EXPECT_NE(refusedFor({}, {{"GLP_CASES_ALLOW_KNOWN_DEVIATIONS", "maybe"}}).find("GLP_CASES_ALLOW_KNOWN_DEVIATIONS maybe"),
            std::string::npos);
  EXPECT_EQ(refusedFor({"--glp-seed"}), "--glp-seed: needs a value");
  EXPECT_EQ(refusedFor({"--glp-backend=x"}), "--glp-backend: unknown flag (did you mean --glp-backends?)");
  EXPECT_NE(refusedFor({"stray"}).find("stray"), std::string::npos);
  EXPECT_EQ(refusedFor({"--glp-shard-count=x"}), "--glp-shard-count x: expected a non-negative integer");
}

TEST(CasesOptions, TheHelpNamesEveryFlagAndVariable) {
  const std::string h = casesOptionsHelp();
  for (const char* s : {"--glp-backends", "GLP_CASES_BACKENDS", "--glp-include", "--glp-exclude", "--glp-scenes", "--glp-random",
                        "--glp-seed", "--glp-out", "--glp-allow-known-deviations", "--glp-timeout", "--glp-no-workers",
                        "--glp-shard", "--glp-shard-count", "GLP_SHARD_COUNT", "CI_NODE_INDEX", "JOB_COMPLETION_INDEX"})
    EXPECT_NE(h.find(s), std::string::npos) << s;
}

}  // namespace
}  // namespace glp::cases
