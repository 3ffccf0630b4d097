#include "core/outcome.hpp"

namespace glp {

namespace {
constexpr Outcome kAll[] = {Outcome::Pass,    Outcome::Fail, Outcome::Deviation,
                            Outcome::Crash,   Outcome::Timeout, Outcome::Skip,
                            Outcome::NotApplicable, Outcome::Flake};
}

std::string outcomeName(Outcome o) {
  switch (o) {
    case Outcome::Pass: return "pass";
    case Outcome::Fail: return "fail";
    case Outcome::Deviation: return "deviation";
    case Outcome::Crash: return "crash";
    case Outcome::Timeout: return "timeout";
    case Outcome::Skip: return "skip";
    case Outcome::NotApplicable: return "n/a";
    case Outcome::Flake: return "flake";
  }
  return "fail";
}

std::optional<Outcome> parseOutcome(std::string_view text) {
  for (Outcome o : kAll)
    if (outcomeName(o) == text) return o;
  return std::nullopt;
}

}  // namespace glp
