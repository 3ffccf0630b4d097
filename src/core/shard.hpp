// Which shard of a sharded run this process is: from a flag, or from the variables a CI
// system sets on each of its parallel jobs. One reading for `glparity sweep` and
// `glparity-cases` (docs/runners.md "Shards"). The first source that is set wins:
//
//   1. the flag (`--shard I/N`, I from 0)
//   2. GTEST_SHARD_INDEX / GTEST_TOTAL_SHARDS      (gtest, ctest, gtest-parallel; 0-based)
//   3. CI_NODE_INDEX / CI_NODE_TOTAL                (GitLab `parallel:`; 1-based)
//   4. JOB_COMPLETION_INDEX with the total from the count flag (`--shard-count N`) or
//      GLP_SHARD_COUNT                              (Kubernetes Indexed Job; 0-based)
//
// A variable counts as set when it is set and not empty. GitLab sets CI_NODE_TOTAL=1 on
// a job without `parallel:` and no CI_NODE_INDEX: that is no shard, not an error.
#pragma once
#include <cstddef>
#include <functional>
#include <optional>
#include <string>

namespace glp {

struct Shard {
  size_t index = 0, count = 1;  // 0 <= index < count
  /// Where it came from: "--shard", "GTEST_SHARD_INDEX/GTEST_TOTAL_SHARDS",
  /// "CI_NODE_INDEX/CI_NODE_TOTAL", "JOB_COMPLETION_INDEX/--shard-count",
  /// "JOB_COMPLETION_INDEX/GLP_SHARD_COUNT"; "" when nothing asked for a shard.
  std::string source;
  /// Whether the item at `position` (0-based, in the run's order) is in this shard: the
  /// positions index, index + count, ... Every position is in exactly one shard.
  bool contains(size_t position) const { return position % count == index; }
};

/// A variable of the environment, or nullopt when unset.
using Environment = std::function<std::optional<std::string>(const std::string& name)>;
/// This process's environment (getenv).
std::optional<std::string> processEnvironment(const std::string& name);

/// The names under which `resolveShard` reports its two flags in messages and sources.
struct ShardFlags {
  std::string shard;        // the value of the shard flag ("2/4"; "" = not given)
  std::string shard_count;  // the value of the count flag ("" = not given)
  std::string shard_name = "--shard", count_name = "--shard-count";
};

/// The shard of this process (see the top of this file). Throws InputError naming the
/// flag or the variable for a bad value: not a non-negative integer, an index at or past
/// the total, a total of 0, one variable of a pair without the other, JOB_COMPLETION_INDEX
/// without a total, a count flag with nothing to count (no JOB_COMPLETION_INDEX).
Shard resolveShard(const ShardFlags& flags, const Environment& env = processEnvironment);

/// "shard 2/4 (from CI_NODE_INDEX/CI_NODE_TOTAL)", with the index 0-based as everywhere
/// in glparity; "no shard" for a whole run.
std::string shardText(const Shard& s);

}  // namespace glp
