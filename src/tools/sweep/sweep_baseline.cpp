#include "tools/sweep/sweep_baseline.hpp"

#include <map>
#include <regex>
#include <sstream>

#include "core/errors.hpp"
#include "tools/sweep/test_names.hpp"

namespace glp::sweep {
namespace {

/// Whether a failing result is one a retry or a flake pattern may explain: not a known
/// deviation (deterministic, and named).
bool retriable(Outcome o) { return o == Outcome::Fail || o == Outcome::Crash || o == Outcome::Timeout; }

const char* deqpStatus(Outcome o) {
  switch (o) {
    case Outcome::Crash: return "Crash";
    case Outcome::Timeout: return "Timeout";
    default: return "Fail";
  }
}

}  // namespace

bool isDeqpFailuresPath(const std::string& path) {
  return path.size() > 4 && path.compare(path.size() - 4, 4, ".csv") == 0;
}

std::string deqpFailuresText(const SweepResult& r) {
  std::ostringstream o;
  for (const CaseOutcome& c : r.cases)
    for (const EvaluatorResult& e : c.evaluators)
      if (failsSweep(e.outcome, false))
        o << cases::testNameOf(c.name, e.evaluator).full() << "," << deqpStatus(e.outcome) << "\n";
  return o.str();
}

std::vector<FailureEntry> parseDeqpFailures(const std::string& text, const std::string& path) {
  static const std::map<std::string, const char*> kStatus = {
      {"Fail", "fail"},          {"Crash", "crash"},        {"Timeout", "timeout"}, {"Missing", "fail"},
      {"UnexpectedPass", "fail"}, {"Pass", nullptr},        {"Skip", nullptr},      {"Flake", nullptr},
      {"KnownFlake", nullptr},   {"Warn", nullptr},         {"ExpectedFail", nullptr}};
  std::vector<FailureEntry> out;
  std::istringstream in(text);
  std::string line;
  for (size_t n = 1; std::getline(in, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    const size_t comma = line.rfind(',');
    const std::string where = "line " + std::to_string(n);
    if (comma == std::string::npos || comma == 0)
      throw InputError(path, where, "expected test,status (a deqp-runner failures.csv line)");
    const std::string test = line.substr(0, comma), status = line.substr(comma + 1);
    const auto st = kStatus.find(status);
    if (st == kStatus.end())
      throw InputError(path, where, "unknown status \"" + status + "\" (deqp-runner's: Fail, Crash, Timeout, Flake, ...)");
    const std::optional<cases::CaseAndEvaluator> ce = cases::parseTestName(test);
    if (!ce)
      throw InputError(path, where, "\"" + test + "\" is not a glparity-cases test name (docs/runners.md, Test names)");
    if (st->second) out.push_back({ce->case_name, ce->evaluator, st->second, status});
  }
  return out;
}

std::string failuresFileText(const SweepResult& r, const std::string& path) {
  return isDeqpFailuresPath(path) ? deqpFailuresText(r) : failuresText(r);
}

std::vector<FailureEntry> parseFailuresFile(const std::string& text, const std::string& path) {
  return isDeqpFailuresPath(path) ? parseDeqpFailures(text, path) : parseFailures(text, path);
}

std::vector<FlakePattern> parseFlakes(const std::string& text, const std::string& path) {
  std::vector<FlakePattern> out;
  std::istringstream in(text);
  std::string line;
  for (size_t n = 1; std::getline(in, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    try {
      std::regex check(line);
    } catch (const std::regex_error& e) {
      throw InputError(path, "line " + std::to_string(n), "not a regular expression: " + std::string(e.what()));
    }
    out.push_back({line, path + ":" + std::to_string(n)});
  }
  return out;
}

size_t applyKnownFlakes(SweepResult& r, const std::vector<FlakePattern>& flakes) {
  if (flakes.empty()) return 0;
  std::vector<std::regex> res;
  for (const FlakePattern& f : flakes) res.emplace_back(f.text);
  size_t n = 0;
  for (CaseOutcome& c : r.cases)
    for (EvaluatorResult& e : c.evaluators) {
      if (!retriable(e.outcome)) continue;
      const std::string test = cases::testNameOf(c.name, e.evaluator).full(), plain = c.name + " [" + e.evaluator + "]";
      for (size_t k = 0; k < res.size(); ++k)
        if (std::regex_search(test, res[k]) || std::regex_search(plain, res[k])) {
          e.reason = "known flake (" + flakes[k].text + ", " + flakes[k].where + "): " + outcomeName(e.outcome) + ": " +
                     e.reason;
          e.outcome = Outcome::Flake;
          ++n;
          break;
        }
    }
  return n;
}

size_t retryFailures(SweepResult& r, const std::vector<cases::Case>& cases, const std::vector<Backend*>& evaluators,
                     const SweepOptions& options, int retries) {
  if (retries <= 0) return 0;
  std::map<std::string, const cases::Case*> by_name;
  for (const cases::Case& c : cases) by_name[c.name] = &c;
  std::map<std::string, Backend*> by_id;
  for (Backend* b : evaluators) by_id[b->id()] = b;
  SweepOptions o = options;
  o.reduce = "none";
  o.max_image_cases = 0;
  o.progress = nullptr;
  o.coverage = false;
  o.jobs = 1;
  size_t flakes = 0;
  for (CaseOutcome& c : r.cases)
    for (EvaluatorResult& e : c.evaluators) {
      if (!retriable(e.outcome) || !by_name.count(c.name) || !by_id.count(e.evaluator)) continue;
      for (int k = 1; k <= retries; ++k) {
        const SweepResult again = runSweep({*by_name.at(c.name)}, {by_id.at(e.evaluator)}, o);
        const Outcome now = again.cases.at(0).evaluators.at(0).outcome;
        if (now == Outcome::Pass) {
          e.reason = outcomeName(e.outcome) + " (" + e.reason + "), then passed on retry " + std::to_string(k);
          e.outcome = Outcome::Flake;
          ++flakes;
          break;
        }
        if (k == retries)
          e.reason += " (again on " + std::to_string(retries) + " retr" + (retries == 1 ? "y" : "ies") + ")";
      }
    }
  return flakes;
}

}  // namespace glp::sweep
