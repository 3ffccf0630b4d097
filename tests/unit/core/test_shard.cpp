// core/shard.hpp: which shard a process is, from the flag or the CI's variables; the
// order of the sources, their bad values, and that the shards of every source are
// disjoint and together the whole run. No GL needed.
#include <map>
#include <set>

#include <gtest/gtest.h>

#include "core/errors.hpp"
#include "core/shard.hpp"

namespace glp {
namespace {

using Vars = std::map<std::string, std::string>;

Environment envOf(const Vars& vars) {
  return [vars](const std::string& name) -> std::optional<std::string> {
    const auto it = vars.find(name);
    if (it == vars.end()) return std::nullopt;
    return it->second;
  };
}

Shard resolve(const Vars& vars, const std::string& flag = "", const std::string& count = "") {
  return resolveShard(ShardFlags{flag, count}, envOf(vars));
}

/// The InputError's `file` (the flag or variable it names), or "" when none is thrown.
std::string refusedFor(const Vars& vars, const std::string& flag = "", const std::string& count = "") {
  try {
    resolve(vars, flag, count);
  } catch (const InputError& e) {
    return e.file;
  }
  return "";
}

TEST(Shard, NothingSetIsTheWholeRun) {
  const Shard s = resolve({});
  EXPECT_EQ(s.index, 0u);
  EXPECT_EQ(s.count, 1u);
  EXPECT_EQ(s.source, "");
  EXPECT_EQ(shardText(s), "no shard");
  EXPECT_EQ(resolve({{"GTEST_SHARD_INDEX", ""}, {"GTEST_TOTAL_SHARDS", ""}}).source, "") << "empty = unset";
}

TEST(Shard, EachSourceAlone) {
  Shard s = resolve({}, "2/5");
  EXPECT_EQ(s.index, 2u);
  EXPECT_EQ(s.count, 5u);
  EXPECT_EQ(s.source, "--shard");
  s = resolve({{"GTEST_SHARD_INDEX", "1"}, {"GTEST_TOTAL_SHARDS", "3"}});
  EXPECT_EQ(s.index, 1u);
  EXPECT_EQ(s.count, 3u);
  EXPECT_EQ(s.source, "GTEST_SHARD_INDEX/GTEST_TOTAL_SHARDS");
  s = resolve({{"CI_NODE_INDEX", "3"}, {"CI_NODE_TOTAL", "4"}});
  EXPECT_EQ(s.index, 2u) << "GitLab counts from 1";
  EXPECT_EQ(s.count, 4u);
  EXPECT_EQ(shardText(s), "shard 2/4 (from CI_NODE_INDEX/CI_NODE_TOTAL)");
  s = resolve({{"JOB_COMPLETION_INDEX", "0"}}, "", "6");
  EXPECT_EQ(s.index, 0u);
  EXPECT_EQ(s.count, 6u);
  EXPECT_EQ(s.source, "JOB_COMPLETION_INDEX/--shard-count");
  s = resolve({{"JOB_COMPLETION_INDEX", "5"}, {"GLP_SHARD_COUNT", "6"}});
  EXPECT_EQ(s.index, 5u);
  EXPECT_EQ(s.source, "JOB_COMPLETION_INDEX/GLP_SHARD_COUNT");
  // A GitLab job without `parallel:` has CI_NODE_TOTAL=1 and no index.
  EXPECT_EQ(resolve({{"CI_NODE_TOTAL", "1"}}).source, "");
}

TEST(Shard, TheFirstSourceSetWins) {
  const Vars all = {{"GTEST_SHARD_INDEX", "1"}, {"GTEST_TOTAL_SHARDS", "2"}, {"CI_NODE_INDEX", "3"},
                    {"CI_NODE_TOTAL", "3"},     {"JOB_COMPLETION_INDEX", "4"}, {"GLP_SHARD_COUNT", "5"}};
  EXPECT_EQ(resolve(all, "0/7").source, "--shard");
  EXPECT_EQ(resolve(all).source, "GTEST_SHARD_INDEX/GTEST_TOTAL_SHARDS");
  Vars no_gtest = all;
  no_gtest.erase("GTEST_SHARD_INDEX");
  no_gtest.erase("GTEST_TOTAL_SHARDS");
  EXPECT_EQ(resolve(no_gtest).source, "CI_NODE_INDEX/CI_NODE_TOTAL");
  Vars job_only = no_gtest;
  job_only.erase("CI_NODE_INDEX");
  job_only.erase("CI_NODE_TOTAL");
  EXPECT_EQ(resolve(job_only).source, "JOB_COMPLETION_INDEX/GLP_SHARD_COUNT");
  EXPECT_EQ(resolve(job_only, "", "9").source, "JOB_COMPLETION_INDEX/--shard-count") << "the flag over GLP_SHARD_COUNT";
  // A source that wins is the only one read: a bad later one does not matter.
  EXPECT_EQ(resolve({{"GTEST_SHARD_INDEX", "0"}, {"GTEST_TOTAL_SHARDS", "2"}, {"CI_NODE_INDEX", "x"}}).source,
            "GTEST_SHARD_INDEX/GTEST_TOTAL_SHARDS");
}

TEST(Shard, BadValuesNameTheFlagOrVariable) {
  EXPECT_EQ(refusedFor({}, "2/2"), "--shard");
  EXPECT_EQ(refusedFor({}, "0/0"), "--shard");
  EXPECT_EQ(refusedFor({}, "x"), "--shard");
  EXPECT_EQ(refusedFor({}, "-1/2"), "--shard");
  EXPECT_EQ(refusedFor({{"GTEST_SHARD_INDEX", "2"}, {"GTEST_TOTAL_SHARDS", "2"}}), "GTEST_SHARD_INDEX");
  EXPECT_EQ(refusedFor({{"GTEST_SHARD_INDEX", "0"}, {"GTEST_TOTAL_SHARDS", "0"}}), "GTEST_TOTAL_SHARDS");
  EXPECT_EQ(refusedFor({{"GTEST_SHARD_INDEX", "one"}, {"GTEST_TOTAL_SHARDS", "2"}}), "GTEST_SHARD_INDEX");
  EXPECT_EQ(refusedFor({{"GTEST_SHARD_INDEX", "0"}}), "GTEST_TOTAL_SHARDS");
  EXPECT_EQ(refusedFor({{"GTEST_TOTAL_SHARDS", "2"}}), "GTEST_SHARD_INDEX");
  EXPECT_EQ(refusedFor({{"CI_NODE_INDEX", "0"}, {"CI_NODE_TOTAL", "2"}}), "CI_NODE_INDEX") << "1-based";
  EXPECT_EQ(refusedFor({{"CI_NODE_INDEX", "3"}, {"CI_NODE_TOTAL", "2"}}), "CI_NODE_INDEX");
  EXPECT_EQ(refusedFor({{"CI_NODE_INDEX", "1"}, {"CI_NODE_TOTAL", "0"}}), "CI_NODE_TOTAL");
  EXPECT_EQ(refusedFor({{"CI_NODE_INDEX", "1"}, {"CI_NODE_TOTAL", "2.5"}}), "CI_NODE_TOTAL");
  EXPECT_EQ(refusedFor({{"CI_NODE_INDEX", "1"}}), "CI_NODE_TOTAL");
  EXPECT_EQ(refusedFor({{"CI_NODE_TOTAL", "3"}}), "CI_NODE_INDEX");
  EXPECT_EQ(refusedFor({{"JOB_COMPLETION_INDEX", "0"}}), "JOB_COMPLETION_INDEX") << "no total";
  EXPECT_EQ(refusedFor({{"JOB_COMPLETION_INDEX", "4"}, {"GLP_SHARD_COUNT", "4"}}), "JOB_COMPLETION_INDEX");
  EXPECT_EQ(refusedFor({{"JOB_COMPLETION_INDEX", "0"}, {"GLP_SHARD_COUNT", "0"}}), "GLP_SHARD_COUNT");
  EXPECT_EQ(refusedFor({{"JOB_COMPLETION_INDEX", "0"}}, "", "x"), "--shard-count");
  EXPECT_EQ(refusedFor({}, "", "4"), "--shard-count") << "a count with no index to go with it";
}

TEST(Shard, EverySourceGivesDisjointShardsThatMakeTheWholeRun) {
  const size_t items = 103;
  for (size_t n : {1u, 2u, 3u, 7u, 16u}) {
    // Each source, for each of its n jobs, the way the CI sets it.
    std::map<std::string, std::vector<Vars>> jobs;
    std::vector<std::string> flags;
    for (size_t i = 0; i < n; ++i) {
      jobs["GTEST"].push_back({{"GTEST_SHARD_INDEX", std::to_string(i)}, {"GTEST_TOTAL_SHARDS", std::to_string(n)}});
      jobs["CI_NODE"].push_back({{"CI_NODE_INDEX", std::to_string(i + 1)}, {"CI_NODE_TOTAL", std::to_string(n)}});
      jobs["JOB_COMPLETION"].push_back({{"JOB_COMPLETION_INDEX", std::to_string(i)}, {"GLP_SHARD_COUNT", std::to_string(n)}});
      flags.push_back(std::to_string(i) + "/" + std::to_string(n));
    }
    std::map<std::string, std::vector<Shard>> shards;
    for (const auto& [source, list] : jobs)
      for (const Vars& v : list) shards[source].push_back(resolve(v));
    for (const std::string& f : flags) shards["--shard"].push_back(resolve({}, f));
    for (const auto& [source, list] : shards) {
      std::vector<int> seen(items, 0);
      for (const Shard& s : list) {
        EXPECT_EQ(s.count, n) << source;
        for (size_t p = 0; p < items; ++p) seen[p] += s.contains(p);
      }
      for (size_t p = 0; p < items; ++p) EXPECT_EQ(seen[p], 1) << source << ": item " << p << " of " << n << " shards";
    }
  }
}

}  // namespace
}  // namespace glp
