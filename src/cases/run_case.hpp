// One test of glparity-cases: one sweep case on one evaluator, through the sweep's own
// check (judge/check.hpp checkScene, tools/sweep/sweep.hpp evaluatorResults), so that a
// test fails exactly where `glparity sweep` reports a failure. Never prints: main.cpp
// turns the verdict into gtest's pass, failure or skip.
#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/backend.hpp"
#include "tools/sweep/cases.hpp"

namespace glp::cases {

struct CaseVerdict {
  Outcome outcome = Outcome::Pass;  // the sweep's outcome of the case on the evaluator
  bool fails = false;               // whether it fails (sweep::failsSweep)
  /// For a failure: the case, the evaluator, the outcome, every failing term (its max
  /// error against its tolerance and worst pixel), the reproducer and the replay command.
  /// For a skip or n/a: the reason. For an allowed known deviation: which one.
  std::string message;
  std::string reproducer;           // the reproducer written ("" = none)
  std::string replay;               // the glparity command that replays it
};

class CaseRunner {
 public:
  struct Options {
    std::string out_dir = "glparity-cases";
    bool allow_known_deviations = false;
    double timeout_s = 60;
  };
  CaseRunner(std::vector<std::unique_ptr<Backend>> evaluators, Options options);

  const std::vector<std::unique_ptr<Backend>>& evaluators() const { return evaluators_; }

  /// Why evaluator `k` cannot run here, nullopt when it can: asked once per evaluator, on
  /// its first test.
  const std::optional<std::string>& unavailable(size_t k);
  /// What is wrong with what the user gave for evaluator `k` (a user's shader that does not
  /// compile: Backend::checkUsable), nullopt when nothing: asked once, after unavailable().
  const std::optional<std::string>& unusable(size_t k);

  /// Checks case `c` on evaluator `k`; writes the reproducer under OUT/repro/ when the
  /// result fails (temporary name, then renamed). Throws InputError when it cannot write it.
  CaseVerdict run(const Case& c, size_t k);

 private:
  std::vector<std::unique_ptr<Backend>> evaluators_;
  Options options_;
  std::vector<std::optional<std::optional<std::string>>> probed_, checked_;
};

}  // namespace glp::cases
