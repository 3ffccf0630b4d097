// What the stability analysis (stability_analysis.cpp) shares with the judging
// (stability_judge.cpp) and the catalogue run (stability_run.cpp).
#pragma once
#include <cstdint>

#include "tools/stability/stability.hpp"

namespace glp::stability::detail {

/// Channels a term's values carry: RGBA for the Sum, RGB for the single terms.
inline int channelsOf(const TermId& t) { return t.kind == TermKind::Sum ? 4 : 3; }

/// The bits of CaseAnalysis::rule: the GL rules that apply to a value.
enum RuleBits : uint8_t { kRuleShininess0 = 1, kRuleSpotExponent0 = 2 };

}  // namespace glp::stability::detail
