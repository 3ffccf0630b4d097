// `glparity sweep` takes its shard from the CI's variables (core/shard.hpp): GitLab's
// CI_NODE_INDEX / CI_NODE_TOTAL and a Kubernetes Indexed Job's JOB_COMPLETION_INDEX with
// --shard-count or GLP_SHARD_COUNT; the shards of each are disjoint and together the
// whole selection, the first output line names the source, and a bad value is exit 2
// naming the variable. The float reference only: no GL needed.
#include <fnmatch.h>
#include <unistd.h>

#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "test_sweep_util.hpp"

namespace glp {
namespace {

using namespace sweep_test;

// Whatever shards the test process itself, the sweeps below see only what they are given.
const std::string kClean =
    "env -u GTEST_SHARD_INDEX -u GTEST_TOTAL_SHARDS -u GTEST_SHARD_STATUS_FILE -u CI_NODE_INDEX -u CI_NODE_TOTAL "
    "-u JOB_COMPLETION_INDEX -u GLP_SHARD_COUNT";

struct ShardSources : ::testing::Test {
  fs::path dir = fs::temp_directory_path() / ("glparity-shard-sources-" + std::to_string(getpid()));
  void SetUp() override { fs::create_directories(dir); }
  void TearDown() override { fs::remove_all(dir); }
  std::string path(const std::string& f) const { return (dir / f).string(); }
};

std::set<std::string> csvCases(const std::string& csv) {
  std::set<std::string> out;
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line))
    if (!line.empty()) out.insert(line.substr(0, line.find(',')));
  return out;
}

TEST_F(ShardSources, EveryCiVariableGivesDisjointShardsOfTheWholeSelection) {
  const std::string sel = "--no-corpus --include 'lighting.spot.*,lighting.attenuation.*,pairwise.00*' --backends reference-float --reduce none";
  const CliRun all = glparity("list");
  std::set<std::string> expected;
  std::istringstream in(all.out);
  for (std::string line; std::getline(in, line);) {
    const std::string name = line.substr(0, line.find(' '));
    for (const char* glob : {"lighting.spot.*", "lighting.attenuation.*", "pairwise.00*"})
      if (!name.empty() && fnmatch(glob, name.c_str(), 0) == 0) expected.insert(name);
  }
  ASSERT_GT(expected.size(), 15u) << all.out;
  struct Source {
    std::string name, text;  // the source the first line names
    std::vector<std::string> env, args;
  };
  const std::vector<Source> sources = {
      {"gitlab", "CI_NODE_INDEX/CI_NODE_TOTAL", {"CI_NODE_INDEX=1 CI_NODE_TOTAL=3", "CI_NODE_INDEX=2 CI_NODE_TOTAL=3", "CI_NODE_INDEX=3 CI_NODE_TOTAL=3"}, {"", "", ""}},
      {"job-flag", "JOB_COMPLETION_INDEX/--shard-count", {"JOB_COMPLETION_INDEX=0", "JOB_COMPLETION_INDEX=1", "JOB_COMPLETION_INDEX=2"},
       {"--shard-count 3", "--shard-count 3", "--shard-count 3"}},
      {"job-env", "JOB_COMPLETION_INDEX/GLP_SHARD_COUNT",
       {"JOB_COMPLETION_INDEX=0 GLP_SHARD_COUNT=3", "JOB_COMPLETION_INDEX=1 GLP_SHARD_COUNT=3", "JOB_COMPLETION_INDEX=2 GLP_SHARD_COUNT=3"},
       {"", "", ""}},
  };
  for (const Source& s : sources) {
    std::multiset<std::string> seen;
    for (size_t k = 0; k < s.env.size(); ++k) {
      const std::string csv = path(s.name + std::to_string(k) + ".csv");
      const CliRun r = glparity("sweep " + sel + " " + s.args[k] + " --out '" + path(s.name + std::to_string(k)) +
                                    "' --csv '" + csv + "'",
                                kClean + " " + s.env[k]);
      ASSERT_EQ(r.code, 0) << s.env[k] << ": " << r.out;
      const std::string first = r.out.substr(0, r.out.find('\n'));
      EXPECT_NE(first.find("(shard " + std::to_string(k) + "/3 of " + std::to_string(expected.size()) + ", from " + s.text + ")"),
                std::string::npos) << first;
      for (const std::string& c : csvCases(readText(csv))) seen.insert(c);
    }
    EXPECT_EQ(std::set<std::string>(seen.begin(), seen.end()), expected) << s.name << ": the shards make the whole selection";
    EXPECT_EQ(seen.size(), expected.size()) << s.name << ": no case in two shards";
  }
}

TEST_F(ShardSources, BadValuesAreExit2NamingTheVariable) {
  const std::string sweep = "sweep --no-corpus --include lighting.baseline --backends reference-float -q --out '" + path("o") + "'";
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"CI_NODE_INDEX=0 CI_NODE_TOTAL=2", "CI_NODE_INDEX"},
      {"CI_NODE_INDEX=3 CI_NODE_TOTAL=2", "CI_NODE_INDEX"},
      {"CI_NODE_INDEX=1 CI_NODE_TOTAL=zero", "CI_NODE_TOTAL"},
      {"CI_NODE_INDEX=1 CI_NODE_TOTAL=0", "CI_NODE_TOTAL"},
      {"JOB_COMPLETION_INDEX=1", "JOB_COMPLETION_INDEX"},
      {"JOB_COMPLETION_INDEX=3 GLP_SHARD_COUNT=3", "JOB_COMPLETION_INDEX"},
      {"GTEST_SHARD_INDEX=1", "GTEST_TOTAL_SHARDS"},
  };
  for (const auto& [env, name] : bad) {
    const CliRun r = glparity(sweep, kClean + " " + env);
    EXPECT_EQ(r.code, 2) << env << ": " << r.out;
    EXPECT_NE(r.out.find(name), std::string::npos) << env << ": " << r.out;
    EXPECT_FALSE(fs::exists(path("o") + "/failures.txt")) << env << ": refused before any output";
  }
  // --shard wins over the variables; --shard-count without an index is refused.
  EXPECT_EQ(glparity(sweep + " --shard 0/1", kClean + " CI_NODE_INDEX=9 CI_NODE_TOTAL=2").code, 0);
  const CliRun lone = glparity(sweep + " --shard-count 4", kClean);
  EXPECT_EQ(lone.code, 2) << lone.out;
  EXPECT_NE(lone.out.find("--shard-count"), std::string::npos) << lone.out;
}

}  // namespace
}  // namespace glp
