// What a test says of a failing term: a term of an evaluator whose render crashed, hung
// or failed says so, with the outcome and the evaluator, so a timeout never reads as a
// value that no known deviation explains.
#pragma once
#include <string>

#include "core/outcome.hpp"
#include "judge/result.hpp"

namespace glp {

/// "" when the term's evaluator rendered (its values were compared); otherwise
/// "<evaluator> did not render: <outcome> (<reason>)".
inline std::string renderFailureText(const CaseResult& cr, const TermComparison& r) {
  for (const BackendStatus& bs : cr.backends) {
    if (bs.id != r.backend) continue;
    const bool rendered = wasCompared(bs.status) && bs.reason.empty();
    if (rendered) return "";
    return bs.id + " did not render: " + outcomeName(bs.status) + (bs.reason.empty() ? "" : " (" + bs.reason + ")");
  }
  return "";
}

/// Why a failing term fails, for a test's message: the render's failure when there was
/// one, else the deviation that names it (or that none does).
inline std::string termFailureText(const CaseResult& cr, const TermComparison& r) {
  const std::string render = renderFailureText(cr, r);
  if (!render.empty()) return render;
  return r.deviation.empty() ? "fails with no known deviation" : "fails with the unpinned deviation " + r.deviation;
}

}  // namespace glp
