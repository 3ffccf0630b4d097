// The one evaluator step every command takes: ask an evaluator for its output on a
// scene, and say what became of it in the one outcome vocabulary.
//
//   n/a   the evaluator cannot express the scene (Backend::notApplicable), not rendered;
//   skip  it cannot run here: render() threw BackendUnavailable, or threw BackendError and
//         the evaluator then says it cannot run here (the probe comes after a failure, not
//         before every render: a probe costs a context of its own);
//   fail, crash, timeout
//         render() threw BackendError (its outcome: the isolated process's exit status);
//   pass  the output is there (what it is worth is the comparison's business).
//
// run (samples and mesh mode, and so sweep), explain, timing and stability take this
// step; the comparison and the report come after it. `run --gl-errors` sends calls, not
// renders, through the same step (attempt: no scene, so no n/a).
#pragma once
#include <optional>
#include <string>
#include <utility>
#include "core/backend.hpp"
#include "core/errors.hpp"
#include "core/outcome.hpp"

namespace glp {

template <class Output>
struct Attempt {
  Outcome outcome = Outcome::Pass;  // Pass: `output` holds the render
  std::string reason;               // why not, for every other outcome
  std::optional<Output> output;
  bool rendered() const { return output.has_value(); }
};

/// The step for any request to an evaluator (a render, or the GL calls of
/// `run --gl-errors`): runs `call()`; never throws BackendUnavailable or BackendError.
template <class Output, class Call>
Attempt<Output> attempt(Backend& b, Call&& call) {
  Attempt<Output> a;
  try {
    a.output.emplace(std::forward<Call>(call)());
  } catch (const BackendUnavailable& e) {
    a.outcome = Outcome::Skip;
    a.reason = e.what();
  } catch (const BackendError& e) {
    if (auto why = b.unavailableReason()) {
      a.outcome = Outcome::Skip;
      a.reason = *why;
    } else {
      a.outcome = e.outcome;
      a.reason = e.what();
    }
  }
  return a;
}

/// Runs `render()` (which calls b.render or b.renderMesh) unless the evaluator cannot
/// express `scene`; never throws BackendUnavailable or BackendError.
template <class Output, class Render>
Attempt<Output> attemptRender(Backend& b, const Scene& scene, Render&& render) {
  if (auto why = b.notApplicable(scene)) {
    Attempt<Output> a;
    a.outcome = Outcome::NotApplicable;
    a.reason = *why;
    return a;
  }
  return attempt<Output>(b, std::forward<Render>(render));
}

}  // namespace glp
