#include "cases/run_case.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "core/errors.hpp"
#include "judge/check.hpp"
#include "tools/sweep/sweep.hpp"
#include "tools/sweep/sweep_output.hpp"

namespace glp::cases {
namespace {

namespace fs = std::filesystem;

/// Writes `content` to `path` under a temporary name in the same folder, then renames it:
/// runners run several processes at once, and a reader never sees half a file.
void writeAtomically(const std::string& path, const std::string& content) {
  std::error_code ec;
  const fs::path p(path);
  if (p.has_parent_path()) fs::create_directories(p.parent_path(), ec);
  const std::string tmp = path + ".tmp." + std::to_string(getpid());
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!(f << content) || !f.flush()) {
      fs::remove(tmp, ec);
      throw InputError(path, "", "cannot write the reproducer (--glp-out / GLP_CASES_OUT)");
    }
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw InputError(path, "", "cannot write the reproducer (--glp-out / GLP_CASES_OUT)");
  }
}

}  // namespace

CaseRunner::CaseRunner(std::vector<std::unique_ptr<Backend>> evaluators, Options options)
    : evaluators_(std::move(evaluators)), options_(std::move(options)), probed_(evaluators_.size()),
      checked_(evaluators_.size()) {
  for (auto& b : evaluators_) b->setTimeout(options_.timeout_s);
}

const std::optional<std::string>& CaseRunner::unavailable(size_t k) {
  if (!probed_.at(k)) probed_[k] = evaluators_[k]->unavailableReason();
  return *probed_[k];
}

const std::optional<std::string>& CaseRunner::unusable(size_t k) {
  if (!checked_.at(k)) {
    std::optional<std::string> why;
    try {
      evaluators_[k]->checkUsable(options_.timeout_s);
    } catch (const InputError& e) {
      why = std::string(e.what());
    }
    checked_[k] = std::move(why);
  }
  return *checked_[k];
}

CaseVerdict CaseRunner::run(const Case& c, size_t k) {
  Backend& b = *evaluators_.at(k);
  const Scene scene = materialize(c);
  const CaseResult checked = checkScene(scene, {&b}, CheckOptions{});
  const std::vector<sweep::EvaluatorResult> results = sweep::evaluatorResults(checked);
  if (results.size() != 1) throw std::logic_error("checkScene gave no result for " + b.id());
  const sweep::EvaluatorResult& r = results.front();

  CaseVerdict v;
  v.outcome = r.outcome;
  v.fails = sweep::failsSweep(r.outcome, options_.allow_known_deviations);
  if (r.outcome == Outcome::Skip || r.outcome == Outcome::NotApplicable) {
    v.message = outcomeName(r.outcome) + ": " + r.reason;
    return v;
  }
  if (r.outcome == Outcome::Deviation && !v.fails) {
    v.message = "known deviation " + r.deviation + " (allowed by --glp-allow-known-deviations)";
    return v;
  }
  if (!v.fails) return v;

  v.reproducer = sweep::reproducerPath(c.name, options_.out_dir);
  writeAtomically(v.reproducer, sweep::reproducerScene(c, options_.out_dir).dump(2) + "\n");
  v.replay = sweep::replayCommand(v.reproducer, b);

  std::string m = c.name + " on " + b.id() + ": " + outcomeName(r.outcome);
  if (r.outcome == Outcome::Deviation)
    m += " (known deviation " + r.deviation + "; --glp-allow-known-deviations allows it)";
  m += "\n";
  if (r.failures.empty()) {
    m += "  " + r.reason + "\n";  // a crash, a timeout, a render error
  } else {
    for (const sweep::TermFailure& f : r.failures)
      m += "  " + sweep::failureText(f) + "\n";  // (it names a known deviation that explains the term)
    if (r.reason != sweep::failureText(*sweep::headlineFailure(r))) m += "  " + r.reason + "\n";
  }
  m += "  reproducer: " + v.reproducer + "\n";
  m += "  replay:     " + v.replay;
  v.message = std::move(m);
  return v;
}

}  // namespace glp::cases
