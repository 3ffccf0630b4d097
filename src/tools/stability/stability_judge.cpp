// Judging one evaluator's render of a stability case against the case's analysis:
// verdicts per value, sample and term, and the named deviations (model: stability.hpp).
#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "judge/deviations.hpp"
#include "tools/stability/stability.hpp"
#include "tools/stability/stability_analysis_detail.hpp"

namespace glp::stability {

using namespace detail;

namespace {

/// Rank for "worst of": ok < ill-conditioned < unstable < deviation < non-finite.
int rank(Verdict v) {
  switch (v) {
    case Verdict::Ok: return 0;
    case Verdict::IllConditioned: return 1;
    case Verdict::Unstable: return 2;
    case Verdict::Deviation: return 3;
    case Verdict::NonFinite: return 4;
    default: return -1;
  }
}
Verdict worse(Verdict a, Verdict b) { return rank(b) > rank(a) ? b : a; }

}  // namespace

// ---- judging one evaluator ---------------------------------------------------------------------

EvaluatorResult judge(const Case& c, const CaseAnalysis& a, const RenderOutput& out, const std::string& id,
                      const EvaluatorTraits& evaluator) {
  EvaluatorResult r;
  r.id = id;
  r.renderer = out.renderer;
  r.setup_ms = out.setup_ms;
  r.render_ms = out.render_ms;
  const size_t T = a.d.terms.size(), n = a.n;
  r.sample_verdict.assign(n, Verdict::Undefined);
  r.sample_error.assign(n, 0.0);
  r.sample_value.assign(n, {0, 0, 0, 0});
  if (out.passes.size() != T) {
    r.verdict = Verdict::Error;
    r.reason = "rendered " + std::to_string(out.passes.size()) + " passes, expected " + std::to_string(T);
    return r;
  }
  for (size_t t = 0; t < T; ++t)
    if (out.passes[t].size() != 4 * n) {
      r.verdict = Verdict::Error;
      r.reason = "pass " + std::to_string(t) + " holds " + std::to_string(out.passes[t].size()) + " floats, expected " +
                 std::to_string(4 * n);
      return r;
    }
  std::set<std::string> devs;
  bool any_defined = false;
  Verdict overall = Verdict::Ok;
  std::vector<uint8_t> sample_defined(n, 0);
  std::vector<Verdict> sample_worst(n, Verdict::Ok);
  struct Value {
    Verdict v = Verdict::Ok;
    double err = 0;
    bool defined = false, alt_match = false, distinguishing = false;
  };
  std::vector<Value> vals(4 * n);
  for (size_t t = 0; t < T; ++t) {
    const TermId& tid = a.d.terms[t];
    EvaluatorResult::Term term;
    term.label = tid.label();
    bool term_defined = false;
    Verdict tv = Verdict::Ok;
    // Pass 1: every value on its own.
    for (size_t i = 0; i < n; ++i) {
      for (int k = 0; k < channelsOf(tid); ++k) {
        const size_t j = 4 * i + size_t(k);
        Value& val = vals[j];
        val = Value{};
        const double v = out.passes[t][j];
        const double ref = a.d.values[t][j];
        if (a.undefined[t][i]) {
          val.v = Verdict::Undefined;
          ++r.counts[size_t(Verdict::Undefined)];
          if (std::isnan(v)) ++r.undefined_nan;
          else if (std::isinf(v)) ++r.undefined_inf;
          else ++r.undefined_finite;
          continue;
        }
        val.defined = term_defined = true;
        sample_defined[i] = 1;
        const float fr = float(ref);  // ±Inf when the truth exceeds the float range
        const double beff = std::max(a.bound[t][j], a.bound_wc[t][j]);
        if (!a.alt.empty() && std::isfinite(a.alt[t][j])) {
          const double tol = std::max(beff, 1e-6 * std::abs(a.alt[t][j]));
          val.distinguishing = std::abs(a.alt[t][j] - ref) > tol;
          val.alt_match = std::isfinite(v) && std::abs(v - a.alt[t][j]) <= tol;
        }
        if (!std::isfinite(v)) {
          if (std::isinf(fr) && double(v) == double(fr)) {
            val.err = 0;  // overflow expected: the truth is beyond FLT_MAX
          } else {
            val.v = Verdict::NonFinite;
            if (std::isnan(v)) { ++r.nan; ++term.nan; }
            else { ++r.inf; ++term.inf; }
          }
        } else if (std::isinf(fr)) {
          val.err = HUGE_VAL;
          val.v = Verdict::Unstable;
        } else {
          val.err = std::abs(v - ref);
          if (val.err <= a.bound_wc[t][j]) val.v = Verdict::Ok;
          else if (val.err <= a.bound[t][j]) val.v = Verdict::IllConditioned;
          else if (a.rule[t][i] & kRuleShininess0) {
            val.v = Verdict::Deviation;
            devs.insert("x^0 = 1 with shininess 0 (0^0 = 1 where n.h <= 0; GL 2.1 section 2.1.1)");
          } else if (a.rule[t][i] & kRuleSpotExponent0) {
            val.v = Verdict::Deviation;
            devs.insert("x^0 = 1 for the spot factor with spot exponent 0 (GL 2.1 section 2.1.1)");
          } else if (a.step[t][i] && val.err <= a.bound[t][j] + 2 * a.peak[t][size_t(k)]) {
            val.v = Verdict::IllConditioned;  // on a step: either side is legal
          } else {
            val.v = Verdict::Unstable;
          }
          if (std::isfinite(val.err)) {
            r.max_abs_error = std::max(r.max_abs_error, val.err);
            term.max_abs_error = std::max(term.max_abs_error, val.err);
          }
          const double ratio = beff > 0 ? val.err / beff : (val.err > 0 ? HUGE_VAL : 0);
          r.max_error_over_bound = std::max(r.max_error_over_bound, ratio);
          term.max_error_over_bound = std::max(term.max_error_over_bound, ratio);
        }
      }
    }
    // Pass 2: "colours are clamped only after lighting" is broken when the clamped-input
    // model explains every failing value of the term and every value where the two differ.
    if (!a.alt.empty()) {
      bool any_unstable = false, consistent = true;
      for (size_t i = 0; i < n; ++i)
        for (int k = 0; k < channelsOf(tid); ++k) {
          const Value& val = vals[4 * i + size_t(k)];
          if (!val.defined) continue;
          if (val.v == Verdict::Unstable) {
            any_unstable = true;
            consistent = consistent && val.alt_match;
          }
          if (val.distinguishing) consistent = consistent && val.alt_match;
        }
      if (any_unstable && consistent) {
        for (size_t i = 0; i < n; ++i)
          for (int k = 0; k < channelsOf(tid); ++k) {
            Value& val = vals[4 * i + size_t(k)];
            if (val.defined && val.v == Verdict::Unstable) val.v = Verdict::Deviation;
          }
        devs.insert("colours clamped to [0,1] before lighting (GL 2.1: colours are unrestricted, clamped after lighting)");
      }
    }
    // Pass 3: a known, named deviation (the core check's rules) that explains every
    // deviating and unstable value of the term names them, and its unstable values
    // become deviations.
    {
      std::vector<FailingValue> failing;
      for (size_t i = 0; i < n; ++i)
        for (int k = 0; k < channelsOf(tid); ++k) {
          const size_t j = 4 * i + size_t(k);
          const Value& val = vals[j];
          if (!val.defined || !(val.v == Verdict::Deviation || val.v == Verdict::Unstable)) continue;
          failing.push_back({i, k, double(out.passes[t][j]), a.d.values[t][j], std::max(a.bound[t][j], a.bound_wc[t][j])});
        }
      const std::string name = explainDeviation(c.scene, c.samples, a.d, t, failing, evaluator);
      if (!name.empty()) {
        for (size_t i = 0; i < n; ++i)
          for (int k = 0; k < channelsOf(tid); ++k) {
            Value& val = vals[4 * i + size_t(k)];
            if (val.defined && val.v == Verdict::Unstable) val.v = Verdict::Deviation;
          }
        if (std::find(r.deviation_names.begin(), r.deviation_names.end(), name) == r.deviation_names.end())
          r.deviation_names.push_back(name);
      }
    }
    // Aggregate.
    for (size_t i = 0; i < n; ++i) {
      for (int k = 0; k < channelsOf(tid); ++k) {
        const Value& val = vals[4 * i + size_t(k)];
        if (!val.defined) continue;
        ++r.counts[size_t(val.v)];
        tv = worse(tv, val.v);
        sample_worst[i] = worse(sample_worst[i], val.v);
        if (int(t) == a.focus) {
          double& se = r.sample_error[i];
          if (val.v == Verdict::NonFinite) se = std::numeric_limits<double>::quiet_NaN();
          else if (!std::isnan(se)) se = std::max(se, val.err);
        }
      }
      if (int(t) == a.focus)
        for (int k = 0; k < 4; ++k) r.sample_value[i][size_t(k)] = out.passes[t][4 * i + size_t(k)];
    }
    term.verdict = term_defined ? tv : Verdict::Undefined;
    if (term_defined) {
      any_defined = true;
      overall = worse(overall, tv);
    }
    r.terms.push_back(term);
  }
  for (size_t i = 0; i < n; ++i) r.sample_verdict[i] = sample_defined[i] ? sample_worst[i] : Verdict::Undefined;
  r.verdict = any_defined ? overall : Verdict::Undefined;
  r.deviations.assign(devs.begin(), devs.end());
  return r;
}

}  // namespace glp::stability
