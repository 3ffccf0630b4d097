// What a sweep writes: the summary table per group, JUnit XML (one testcase per case x
// evaluator), CSV (every case's figures and timings) and the failures file, which the
// next sweep reads back with --baseline so that CI fails only on new failures and
// reports the fixed ones. Text only: the CLI writes the files.
#pragma once
#include <string>
#include <cstdint>
#include <utility>
#include <vector>
#include "tools/sweep/sweep.hpp"

namespace glp::sweep {

/// What was asked of a sweep, besides its cases: how they were chosen and which shard
/// of them ran.
struct SweepRunInfo {
  std::vector<std::string> include, exclude;
  std::string case_list;
  size_t random = 0;
  uint64_t seed = 0;               // meaningful when random > 0
  size_t selected_cases = 0;       // before sharding
  size_t shard_index = 0, shard_count = 1;
  std::string shard_source;        // where the shard came from ("--shard", "GTEST_*", ...; "" = unsharded)
  std::string out_dir;             // --out: reproducers and images are under it
  std::string baseline;            // the baseline failures file ("" = none)
  bool allow_known_deviations = false;
  std::string tolerance_profile = "strict";  // judge/tolerance_profile.hpp
  std::string started;             // UTC, ISO 8601 ("2026-12-18T15:31:26Z"), when the sweep began
  std::string tool_version, command, host;  // core/provenance.hpp
};


/// One line: "light0.specular: max |err| 3.2e-02 > tolerance 1.1e-06 (12 sample-channels
/// over, 1987 samples), worst pixel (12, 40) G = 0.5103, reference 0.4821"; with NaN/Inf
/// "light0.specular: gave 140 NaN and 2 Inf where the reference is finite; worst finite
/// |err| 1e-07, tolerance 8.34e-08 (0 sample-channels over, 1987 samples), worst pixel ...".
std::string failureText(const TermFailure& f);

/// Pass / fail / deviation / crash / timeout / skip / n/a / total per group (and per
/// evaluator, and for all), counting case x evaluator results.
std::string summaryTable(const SweepResult& r);

/// JUnit XML: a testsuite per group, a testcase per case x evaluator. A failing term
/// is a <failure> whose message names the term and the worst pixel and whose text
/// lists every failing term, the heat maps, the reproducer and the reduced one; a
/// known deviation is a <failure type="deviation"> named after it; a crash or timeout
/// is an <error>; skip and n/a are <skipped>. A testcase's time is its evaluator's
/// (setup, render, read-back), a suite's the sum of its testcases', the whole file's the
/// sum of its suites' (the cases ran side by side: the wall time is the property
/// glparity.wall_s). Every suite carries the start `timestamp` (UTC, as the JUnit schema
/// spells it, without a zone), `hostname`, and <properties>: the tool version, the
/// command line, the seed, the shard and each evaluator's renderer and GL version.
std::string junitXml(const SweepResult& r, const SweepRunInfo& info = {});

/// CSV, one row per case x evaluator, with a header row.
std::string csvText(const SweepResult& r);

/// The failures file: every failing case x evaluator (deviations included), one per
/// line: case, evaluator, outcome, detail (tab-separated); '#' lines are comments.
std::string failuresText(const SweepResult& r);

struct FailureEntry {
  std::string case_name, evaluator, outcome, detail;
};

/// Reads a failures file. Throws InputError naming the line.
std::vector<FailureEntry> parseFailures(const std::string& text, const std::string& path);

/// This sweep against a baseline's failures.
struct BaselineComparison {
  std::vector<std::pair<std::string, std::string>> new_failures;  // (case, evaluator): fail now, not before
  std::vector<std::pair<std::string, std::string>> still_failing;  // in the baseline and failing now
  std::vector<std::pair<std::string, std::string>> fixed;          // in the baseline, run now, passing
};
BaselineComparison compareWithBaseline(const SweepResult& r, const std::vector<FailureEntry>& baseline,
                                       bool allow_known_deviations);

}  // namespace glp::sweep
