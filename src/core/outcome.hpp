// The one result vocabulary of every command: what became of an evaluator on a case,
// or of one term of it. The JSON, JUnit, CSV and failures files spell it with
// outcomeName(); a crash or a timeout is known from the worker's exit status
// (BackendError::outcome), never from a message.
#pragma once
#include <optional>
#include <string>
#include <string_view>

namespace glp {

enum class Outcome {
  Pass,           // compared, within tolerance
  Fail,           // compared, over tolerance (or the render failed with an error)
  Deviation,      // fails as a known, named deviation does
  Crash,          // the isolated render died of a signal, or before reporting a result
  Timeout,        // the isolated render ran past its time and was killed
  Skip,           // the evaluator cannot run here (not built, no context), with the reason
  NotApplicable,  // the evaluator cannot express the scene, with the reason
  Flake,          // failed, then passed when run again (sweep --retry), or a failure a
                  // known-flake pattern names (--flakes): reported, does not fail a sweep
};

/// "pass", "fail", "deviation", "crash", "timeout", "skip", "n/a", "flake".
std::string outcomeName(Outcome o);

/// The outcome outcomeName() spells `text`; nullopt for any other text.
std::optional<Outcome> parseOutcome(std::string_view text);

/// Whether the outcome is a failure: fail, crash or timeout (a known deviation is
/// judged apart: it fails unless allowed).
inline bool isFailure(Outcome o) {
  return o == Outcome::Fail || o == Outcome::Crash || o == Outcome::Timeout;
}

/// Whether values were compared (pass, fail, deviation).
inline bool wasCompared(Outcome o) {
  return o == Outcome::Pass || o == Outcome::Fail || o == Outcome::Deviation;
}

}  // namespace glp
