#include "judge/result.hpp"

namespace glp {

std::string modelName(SpecularModel m) { return m == SpecularModel::Phong ? "phong" : "blinn"; }

Outcome caseOutcome(const CaseResult& c) {
  bool pass = false;
  for (const TermComparison& r : c.results) {
    if (r.status == Outcome::Fail) return Outcome::Fail;
    pass = pass || r.status == Outcome::Pass;
  }
  return pass ? Outcome::Pass : Outcome::Skip;
}

std::string caseStatusName(const CaseResult& c) { return outcomeName(caseOutcome(c)); }

Outcome overallOutcome(const std::vector<CaseResult>& cases) {
  bool pass = false;
  for (const CaseResult& c : cases) {
    const Outcome o = caseOutcome(c);
    if (o == Outcome::Fail) return Outcome::Fail;
    pass = pass || o == Outcome::Pass;
  }
  return pass ? Outcome::Pass : Outcome::Skip;
}

std::string overallStatusName(const std::vector<CaseResult>& cases) { return outcomeName(overallOutcome(cases)); }

}  // namespace glp
