#include "core/shard.hpp"

#include <cstdlib>

#include "core/errors.hpp"

namespace glp {
namespace {

/// A non-negative decimal integer (digits only: no sign, no space, no "0x").
std::optional<size_t> parseIndex(const std::string& text) {
  if (text.empty() || text.size() > 18 || text.find_first_not_of("0123456789") != std::string::npos)
    return std::nullopt;
  return size_t(std::stoull(text));
}

size_t number(const std::string& name, const std::string& text, const char* what) {
  const std::optional<size_t> v = parseIndex(text);
  if (!v) throw InputError(name, text, std::string("expected ") + what);
  return *v;
}

std::optional<std::string> setVariable(const Environment& env, const std::string& name) {
  std::optional<std::string> v = env(name);
  if (v && v->empty()) return std::nullopt;
  return v;
}

Shard checked(size_t index, size_t count, const std::string& index_name, const std::string& index_text,
              const std::string& count_name, std::string source) {
  if (count == 0) throw InputError(count_name, "0", "the number of shards must be at least 1");
  if (index >= count)
    throw InputError(index_name, index_text,
                     "the shard index must be below the number of shards (" + count_name + " = " +
                         std::to_string(count) + "): indices run from 0 to " + std::to_string(count - 1));
  return Shard{index, count, std::move(source)};
}

}  // namespace

std::optional<std::string> processEnvironment(const std::string& name) {
  const char* v = std::getenv(name.c_str());
  if (!v) return std::nullopt;
  return std::string(v);
}

Shard resolveShard(const ShardFlags& f, const Environment& env) {
  // 1. The flag: I/N.
  if (!f.shard.empty()) {
    const size_t slash = f.shard.find('/');
    const std::optional<size_t> i = slash == std::string::npos ? std::nullopt : parseIndex(f.shard.substr(0, slash));
    const std::optional<size_t> n = slash == std::string::npos ? std::nullopt : parseIndex(f.shard.substr(slash + 1));
    if (!i || !n) throw InputError(f.shard_name, f.shard, "expected I/N (I from 0 to N-1)");
    if (*n == 0) throw InputError(f.shard_name, f.shard, "the number of shards must be at least 1");
    if (*i >= *n)
      throw InputError(f.shard_name, f.shard,
                       "shard indices run from 0: with " + std::to_string(*n) + " shards, I is 0 to " +
                           std::to_string(*n - 1) + (*i == *n ? " (for a 1-based index such as GitLab's CI_NODE_INDEX, give " +
                                                                    std::to_string(*i - 1) + "/" + std::to_string(*n) +
                                                                    ", or leave " + f.shard_name +
                                                                    " out and set CI_NODE_INDEX and CI_NODE_TOTAL)"
                                                              : ""));
    return Shard{*i, *n, f.shard_name};
  }
  // 2. gtest's pair, as ctest and gtest-parallel set it (gtest refuses one without the other).
  {
    const auto index = setVariable(env, "GTEST_SHARD_INDEX"), total = setVariable(env, "GTEST_TOTAL_SHARDS");
    if (index && !total) throw InputError("GTEST_TOTAL_SHARDS", "", "unset while GTEST_SHARD_INDEX is set");
    if (total && !index) throw InputError("GTEST_SHARD_INDEX", "", "unset while GTEST_TOTAL_SHARDS is set");
    if (index && total)
      return checked(number("GTEST_SHARD_INDEX", *index, "a non-negative integer"), number("GTEST_TOTAL_SHARDS", *total, "a positive integer"),
                     "GTEST_SHARD_INDEX", *index, "GTEST_TOTAL_SHARDS", "GTEST_SHARD_INDEX/GTEST_TOTAL_SHARDS");
  }
  // 3. GitLab's parallel jobs: CI_NODE_INDEX from 1 to CI_NODE_TOTAL.
  {
    const auto index = setVariable(env, "CI_NODE_INDEX"), total = setVariable(env, "CI_NODE_TOTAL");
    if (index && !total) throw InputError("CI_NODE_TOTAL", "", "unset while CI_NODE_INDEX is set");
    // A job without `parallel:` has CI_NODE_TOTAL=1 and no index: not sharded.
    if (total && !index && number("CI_NODE_TOTAL", *total, "a positive integer") > 1)
      throw InputError("CI_NODE_INDEX", "", "unset while CI_NODE_TOTAL is " + *total);
    if (index && total) {
      const size_t i = number("CI_NODE_INDEX", *index, "an integer from 1 (GitLab counts its jobs from 1)");
      const size_t n = number("CI_NODE_TOTAL", *total, "a positive integer");
      if (i == 0) throw InputError("CI_NODE_INDEX", *index, "GitLab counts its parallel jobs from 1: expected 1 to CI_NODE_TOTAL");
      if (n > 0 && i > n)
        throw InputError("CI_NODE_INDEX", *index, "above CI_NODE_TOTAL (" + *total + "): expected 1 to CI_NODE_TOTAL");
      return checked(i - 1, n, "CI_NODE_INDEX", *index, "CI_NODE_TOTAL", "CI_NODE_INDEX/CI_NODE_TOTAL");
    }
  }
  // 4. A Kubernetes Indexed Job: JOB_COMPLETION_INDEX from 0, the total given to us.
  const auto job = setVariable(env, "JOB_COMPLETION_INDEX");
  if (job) {
    std::string count_name = f.count_name, count_text = f.shard_count;
    if (count_text.empty()) {
      if (const auto c = setVariable(env, "GLP_SHARD_COUNT")) {
        count_name = "GLP_SHARD_COUNT";
        count_text = *c;
      }
    }
    if (count_text.empty())
      throw InputError("JOB_COMPLETION_INDEX", *job,
                       "set, but no number of shards: give " + f.count_name +
                           " N or GLP_SHARD_COUNT (the Indexed Job's completions)");
    return checked(number("JOB_COMPLETION_INDEX", *job, "a non-negative integer"),
                   number(count_name, count_text, "a positive integer"), "JOB_COMPLETION_INDEX", *job, count_name,
                   "JOB_COMPLETION_INDEX/" + count_name);
  }
  if (!f.shard_count.empty())
    throw InputError(f.count_name, f.shard_count,
                     "is the number of shards of a Kubernetes Indexed Job, but JOB_COMPLETION_INDEX is unset "
                     "(use " + f.shard_name + " I/N to pick a shard yourself)");
  return Shard{};
}

std::string shardText(const Shard& s) {
  if (s.source.empty()) return "no shard";
  return "shard " + std::to_string(s.index) + "/" + std::to_string(s.count) + " (from " + s.source + ")";
}

}  // namespace glp
