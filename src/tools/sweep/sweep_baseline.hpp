// Baselines the way CI runners keep them: the failures file in deqp-runner's
// `failures.csv` form (`test,status`, the tests named as glparity-cases names them), a
// list of known flakes (regular expressions, as deqp-runner's --flakes), and --retry,
// which runs a failing result again to tell a flake (it passes) from a failure.
#pragma once
#include <string>
#include <vector>
#include "tools/sweep/sweep.hpp"
#include "tools/sweep/sweep_output.hpp"

namespace glp::sweep {

/// Whether `path` names a failures file in deqp-runner's form (it ends in ".csv").
bool isDeqpFailuresPath(const std::string& path);

/// The failures in deqp-runner's form: `Suite.test,Fail` (`Crash`, `Timeout`) per failing
/// result, the test named as glparity-cases names it (test_names.hpp); a known deviation
/// is a `Fail` (it fails unless allowed). No header, as deqp-runner writes it.
std::string deqpFailuresText(const SweepResult& r);

/// Reads a deqp-runner failures file: `test,status` per line ('#' comments, blank lines
/// skipped). A status deqp-runner counts as a success (Pass, Skip, Flake, KnownFlake,
/// Warn, ExpectedFail) leaves the test out. Throws InputError naming the line for a line
/// that is not `test,status`, a test name glparity-cases never gives, or a status
/// deqp-runner does not know.
std::vector<FailureEntry> parseDeqpFailures(const std::string& text, const std::string& path);

/// A failures file in the form its path says: deqp-runner's for ".csv", else glparity's
/// (sweep_output.hpp failuresText / parseFailures).
std::string failuresFileText(const SweepResult& r, const std::string& path);
std::vector<FailureEntry> parseFailuresFile(const std::string& text, const std::string& path);

/// A known flake: a regular expression (ECMAScript, searched, as deqp-runner's --flakes
/// are) matched against a result's glparity-cases test name and against "<case>
/// [<evaluator>]".
struct FlakePattern {
  std::string text, where;  // the pattern, and "FILE:LINE"
};

/// Reads a flakes file: one pattern per line, '#' comments and blank lines skipped.
/// Throws InputError naming the line of a pattern that is not a regular expression.
std::vector<FlakePattern> parseFlakes(const std::string& text, const std::string& path);

/// Every failing result (fail, crash, timeout; not a known deviation, which is
/// deterministic and named) that a pattern matches becomes Outcome::Flake, its reason
/// saying which pattern. Returns how many.
size_t applyKnownFlakes(SweepResult& r, const std::vector<FlakePattern>& flakes);

/// Runs every failing result (fail, crash, timeout) again, up to `retries` times, with
/// the options of the sweep (no reduction, no images): one that passes becomes
/// Outcome::Flake, its reason saying what it did first and on which try it passed; one
/// that fails every time keeps its first outcome (its reason notes the tries). Returns
/// how many became flakes. `cases` and `evaluators` are the sweep's.
size_t retryFailures(SweepResult& r, const std::vector<cases::Case>& cases, const std::vector<Backend*>& evaluators,
                     const SweepOptions& options, int retries);

}  // namespace glp::sweep
