#include "judge/compare.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <stdexcept>

#include "core/format.hpp"
#include "judge/tolerance_profile.hpp"

namespace glp {

namespace {

std::string num(double v) { return fmt::formatted(v, "%.3g"); }

/// The channel that best shows how far the counted samples are from the tolerance:
/// the largest max_abs / tolerance among the channels with samples over (or among all).
int telltaleChannel(const TermComparison& r) {
  int best = 0;
  double best_q = -1;
  for (int pass = 0; pass < 2 && best_q < 0; ++pass)
    for (int c = 0; c < r.channel_count; ++c) {
      const ChannelStats& st = r.channels[size_t(c)];
      if (pass == 0 && !st.over) continue;
      const double q = st.tolerance > 0 ? st.max_abs / st.tolerance : (st.max_abs > 0 ? INFINITY : 0);
      if (q > best_q) { best_q = q; best = c; }
    }
  return best;
}

/// The failure reason of a compared term: what was non-finite, then how far the finite
/// values are from the tolerance.
std::string failureReason(const TermComparison& r) {
  const ChannelStats& st = r.channels[size_t(telltaleChannel(r))];
  size_t counted = 0;
  for (int c = 0; c < r.channel_count; ++c) counted = std::max(counted, r.channels[size_t(c)].counted);
  const std::string over = r.over ? " (" + std::to_string(r.over) + " sample-channels over)" : "";
  if (r.nan_count || r.inf_count) {
    std::string s = nonFiniteText(r.nan_count, r.inf_count) + "; ";
    if (!counted) return s + "no finite value to compare";
    return s + "worst finite |err| " + num(st.max_abs) + (r.over ? " > " : " within ") + "tolerance " +
           num(st.tolerance) + over;
  }
  return "max |err| " + num(st.max_abs) + " > tolerance " + num(st.tolerance) + over;
}

double ulpOfReference(double r) {
  const float f = std::max(static_cast<float>(std::abs(r)), FLT_MIN);
  return static_cast<double>(std::nextafter(f, INFINITY) - f);
}

int slotOf(const ref::SampleEvaluation<double>& ev, int light) {
  for (size_t l = 0; l < ev.lights.size(); ++l)
    if (ev.lights[l] == light) return static_cast<int>(l);
  return -1;
}

/// The light whose diagnostics explain sample i of term t: the term's own light, or
/// for the Sum (and light-free terms) the light with the largest specular there
/// (falling back to the largest of any of its terms).
int explainingLight(const ref::SampleEvaluation<double>& ev, size_t t, size_t i) {
  if (ev.terms[t].light >= 0) return ev.terms[t].light;
  int best = -1;
  double best_v = -1;
  for (int pass = 0; pass < 2 && best_v <= 0; ++pass) {
    for (size_t k = 0; k + 1 < ev.terms.size(); ++k) {
      const TermId& id = ev.terms[k];
      if (id.light < 0 || (pass == 0 && id.kind != TermKind::Specular)) continue;
      const double* v = &ev.values[k][4 * i];
      const double m = std::max({std::abs(v[0]), std::abs(v[1]), std::abs(v[2])});
      if (m > best_v) { best_v = m; best = id.light; }
    }
  }
  if (best < 0 && !ev.lights.empty()) best = ev.lights.front();
  return best;
}

void fillDiagnostics(WorstSample& w, const ref::SampleEvaluation<double>& ev, size_t t) {
  w.light = explainingLight(ev, t, w.sample);
  const int slot = slotOf(ev, w.light);
  if (slot < 0) return;
  w.has_diagnostics = true;
  w.n_dot_vp = ev.n_dot_vp[slot][w.sample];
  w.n_dot_h = ev.n_dot_h[slot][w.sample];
  w.spot_cos = ev.spot_cos[slot][w.sample];
}

TermComparison blank(const ref::SampleEvaluation<double>& ev, const CaseTolerance& tol, size_t t,
                     const std::string& backend) {
  TermComparison r;
  r.term = ev.terms[t];
  r.backend = backend;
  r.samples = ev.values[t].size() / 4;
  r.tolerance = tol.terms[t];
  r.channel_count = tol.terms[t].channel_count;
  for (int c = 0; c < r.channel_count; ++c) r.channels[c].tolerance = tol.terms[t].abs[c];
  return r;
}

void compareTerm(TermComparison& r, const SampleSet& s, const ref::SampleEvaluation<double>& ev,
                 const std::vector<uint8_t>& amb, size_t t, const std::vector<float>& got) {
  const std::vector<double>& want = ev.values[t];
  const size_t n = r.samples;
  std::array<double, 4> sum2{};
  bool nonfinite = false;
  std::vector<uint8_t> bad_sample(n, 0);
  const ToleranceInfo::Rule rule = r.tolerance.rule;
  const int bits = r.tolerance.readback_bits;
  for (int c = 0; c < r.channel_count; ++c) {
    ChannelStats& st = r.channels[c];
    for (size_t i = 0; i < n; ++i) {
      const double ref_v = want[4 * i + c];
      const double v = got[4 * i + c];
      if (!std::isfinite(ref_v)) { ++st.undefined; continue; }
      const bool bad = !std::isfinite(v);
      // NaN or Inf is legal only where a light factor leaves the float range (GL 2.1
      // §2.1.1); next to a step either side is legal, but not a non-number.
      if (bad && (amb[i] & kFloatRange)) {
        ++st.ambiguous;
        r.ambiguous_bits |= amb[i];
        continue;
      }
      if (bad) {
        bad_sample[i] = 1;
        if (std::isnan(v)) ++st.nan_count; else ++st.inf_count;
        if (!st.worst.valid || std::isfinite(st.worst.abs_error)) {
          st.worst = WorstSample{};
          st.worst.valid = true;
          st.worst.sample = i;
          st.worst.channel = c;
          st.worst.value = v;
          st.worst.reference = ref_v;
          st.worst.abs_error = std::abs(v - ref_v);  // NaN or Inf
        }
        continue;
      }
      // Flushing a partial product moves the term towards 0 and no further
      // (kFloatUnderflow): the sample is judged by its distance from [0, reference].
      const bool range_judged = amb[i] == kFloatUnderflow && r.term.kind != TermKind::Sum;
      if (amb[i] && !range_judged) {
        ++st.ambiguous;
        r.ambiguous_bits |= amb[i];
        continue;
      }
      double err;
      bool over;
      if (rule == ToleranceInfo::Rule::Float) {
        err = range_judged ? std::max({0.0, std::min(0.0, ref_v) - v, v - std::max(0.0, ref_v)})
                           : std::abs(v - ref_v);
        over = err > st.tolerance;
      } else {
        // A b-bit read-back holds clamp(value, 0, 1) rounded to k/(2^b - 1) (GL 2.1
        // §2.14.9): the error is the distance from the clamped reference (or range).
        const double lo_ref = range_judged ? std::min(0.0, ref_v) : ref_v;
        const double hi_ref = range_judged ? std::max(0.0, ref_v) : ref_v;
        err = std::max({0.0, std::clamp(lo_ref, 0.0, 1.0) - v, v - std::clamp(hi_ref, 0.0, 1.0)});
        if (rule == ToleranceInfo::Rule::Quantized) {
          // The stored value must be one of those [lo - b, hi + b] rounds to; where a
          // single reference value rounds to two, either is right: ambiguous.
          const double b = r.tolerance.float_bound[size_t(c)];
          const long klo = quantize(lo_ref - b, bits), khi = quantize(hi_ref + b, bits);
          if (!range_judged && klo != khi) {
            ++st.ambiguous;
            r.ambiguous_bits |= kNearRoundingBoundary;
            continue;
          }
          const long k = quantize(v, bits);
          over = k < klo || k > khi;
        } else {
          over = err > st.tolerance;
        }
      }
      ++st.counted;
      sum2[c] += err * err;
      st.max_ulp = std::max(st.max_ulp, err / ulpOfReference(ref_v));
      if (over) ++st.over;
      const bool worst_is_finite = !st.worst.valid || std::isfinite(st.worst.abs_error);
      if (worst_is_finite && (!st.worst.valid || err > st.worst.abs_error)) {
        st.worst.valid = true;
        st.worst.sample = i;
        st.worst.channel = c;
        st.worst.value = v;
        st.worst.reference = ref_v;
        st.worst.abs_error = err;
      }
      st.max_abs = std::max(st.max_abs, err);
    }
    st.rms = st.counted ? std::sqrt(sum2[c] / static_cast<double>(st.counted)) : 0;
    st.max_steps8 = st.max_abs * 255;
    if (st.worst.valid) {
      st.worst.x = s.px[st.worst.sample];
      st.worst.y = s.py[st.worst.sample];
      fillDiagnostics(st.worst, ev, t);
    }
    nonfinite = nonfinite || st.nan_count || st.inf_count;
  }
  // Over channels: max of maxima, RMS over every counted (sample, channel).
  double total2 = 0;
  size_t total_n = 0;
  for (int c = 0; c < r.channel_count; ++c) {
    const ChannelStats& st = r.channels[c];
    r.max_abs = std::max(r.max_abs, st.max_abs);
    r.max_ulp = std::max(r.max_ulp, st.max_ulp);
    r.over += st.over;
    r.nan_count += st.nan_count;
    r.inf_count += st.inf_count;
    r.ambiguous = std::max(r.ambiguous, st.ambiguous);
    r.undefined = std::max(r.undefined, st.undefined);
    total2 += sum2[c];
    total_n += st.counted;
    const WorstSample& w = st.worst;
    const bool w_bad = w.valid && !std::isfinite(w.abs_error);
    const bool cur_bad = r.worst.valid && !std::isfinite(r.worst.abs_error);
    if (w.valid && (!r.worst.valid || (w_bad && !cur_bad) || (!cur_bad && w.abs_error > r.worst.abs_error)))
      r.worst = w;
  }
  r.rms = total_n ? std::sqrt(total2 / static_cast<double>(total_n)) : 0;
  r.max_steps8 = r.max_abs * 255;
  for (size_t i = 0; i < n; ++i)
    if (bad_sample[i]) r.nonfinite_samples.push_back(i);
  if (nonfinite || r.over) {
    r.status = Outcome::Fail;
    r.reason = failureReason(r);
  } else {
    r.status = Outcome::Pass;
  }
}

}  // namespace

std::vector<TermComparison> compareEvaluator(const Scene&, const SampleSet& samples,
                                             const ref::SampleEvaluation<double>& ev,
                                             const CaseTolerance& tol, const RenderOutput& out,
                                             const std::string& backend_id) {
  std::vector<TermComparison> results;
  const size_t n = samples.size();
  // A malformed output (wrong number of passes, or a pass of the wrong size) means
  // the passes cannot be trusted to be ev.terms: every term fails with the reason.
  std::string shape_error;
  if (out.passes.size() != ev.terms.size()) {
    shape_error = "render output has " + std::to_string(out.passes.size()) + " passes, expected " +
                  std::to_string(ev.terms.size());
  } else {
    for (size_t t = 0; t < out.passes.size() && shape_error.empty(); ++t)
      if (out.passes[t].size() != 4 * n)
        shape_error = "pass " + std::to_string(t) + " (" + ev.terms[t].label() + ") has " +
                      std::to_string(out.passes[t].size()) + " floats, expected " + std::to_string(4 * n);
  }
  if (tol.terms.size() != ev.terms.size() || tol.ambiguous.size() != ev.terms.size() ||
      ev.values.size() != ev.terms.size())
    throw std::invalid_argument("compareEvaluator: tolerances do not match the evaluation");
  for (size_t t = 0; t < ev.terms.size(); ++t) {
    if (ev.values[t].size() != 4 * n || tol.ambiguous[t].size() != n)
      throw std::invalid_argument("compareEvaluator: evaluation does not match the samples");
    TermComparison r = blank(ev, tol, t, backend_id);
    if (!shape_error.empty()) {
      r.status = Outcome::Fail;
      r.reason = shape_error;
    } else {
      compareTerm(r, samples, ev, tol.ambiguous[t], t, out.passes[t]);
    }
    results.push_back(std::move(r));
  }
  return results;
}

std::vector<TermComparison> compareEvaluator(const Scene& scene, const SampleSet& samples,
                                             const ref::SampleEvaluation<double>& ev,
                                             const RenderOutput& out, const std::string& backend_id) {
  const CaseTolerance tol = deriveTolerances(scene, samples, ev);
  return compareEvaluator(scene, samples, ev, tol, out, backend_id);
}

std::vector<TermComparison> notCompared(const ref::SampleEvaluation<double>& ev, const CaseTolerance& tol,
                                        const std::string& backend_id, Status status,
                                        const std::string& reason) {
  std::vector<TermComparison> results;
  for (size_t t = 0; t < ev.terms.size(); ++t) {
    TermComparison r = blank(ev, tol, t, backend_id);
    r.status = status;
    r.reason = reason;
    results.push_back(std::move(r));
  }
  return results;
}

Status overallStatus(const std::vector<TermComparison>& results, const std::string& backend_id) {
  bool any = false, pass = false, fail = false, na = true;
  for (const TermComparison& r : results) {
    if (r.backend != backend_id) continue;
    any = true;
    fail = fail || r.status == Outcome::Fail;
    pass = pass || r.status == Outcome::Pass;
    na = na && r.status == Outcome::NotApplicable;
  }
  if (fail) return Outcome::Fail;
  if (pass) return Outcome::Pass;
  return any && na ? Outcome::NotApplicable : Outcome::Skip;
}

}  // namespace glp

namespace glp {

double TermComparison::excludedFraction() const {
  return samples ? static_cast<double>(ambiguous) / static_cast<double>(samples) : 0.0;
}

std::string nonFiniteText(size_t nan_count, size_t inf_count) {
  if (!nan_count && !inf_count) return "";
  std::string s = "gave ";
  if (nan_count) s += std::to_string(nan_count) + " NaN";
  if (nan_count && inf_count) s += " and ";
  if (inf_count) s += std::to_string(inf_count) + " Inf";
  return s + " where the reference is finite";
}

namespace {

std::string labels(const std::vector<TermComparison>& results, const std::vector<size_t>& idx) {
  std::string s;
  for (size_t k : idx) s += (s.empty() ? "" : ", ") + results[k].term.label();
  return s;
}

bool coversSamples(const TermComparison& a, const TermComparison& b) {
  return std::includes(a.nonfinite_samples.begin(), a.nonfinite_samples.end(), b.nonfinite_samples.begin(),
                       b.nonfinite_samples.end());
}

}  // namespace

NonFiniteOrigin nonFiniteOrigin(const std::vector<TermComparison>& results, const std::string& backend_id) {
  NonFiniteOrigin o;
  std::vector<size_t> nf;  // the terms with NaN/Inf, report order
  size_t compared_terms = 0;  // compared terms other than the Sum
  for (size_t k = 0; k < results.size(); ++k) {
    const TermComparison& r = results[k];
    if (r.backend != backend_id || !(r.status == Outcome::Pass || r.status == Outcome::Fail)) continue;
    if (r.term.kind != TermKind::Sum) ++compared_terms;
    if (r.nan_count || r.inf_count) nf.push_back(k);
  }
  if (nf.empty()) return o;
  o.any = true;
  const auto is_light = [&](size_t k) { return results[k].term.light >= 0; };
  const auto is_sum = [&](size_t k) { return results[k].term.kind == TermKind::Sum; };

  // Terms whose NaN/Inf samples include every other term's (the Sum only when alone).
  std::vector<size_t> cand;
  for (size_t a : nf) {
    if (is_sum(a) && nf.size() > 1) continue;
    bool all = true;
    for (size_t b : nf) all = all && coversSamples(results[a], results[b]);
    if (all) cand.push_back(a);
  }
  // Emission and scene ambient carry a light's NaN; a light term covering them is the origin.
  const bool light_cand = std::any_of(cand.begin(), cand.end(), is_light);
  if (light_cand) cand.erase(std::remove_if(cand.begin(), cand.end(), [&](size_t k) { return !is_light(k); }), cand.end());
  bool one_light = !cand.empty();
  for (size_t k : cand) one_light = one_light && results[k].term.light == results[cand.front()].term.light;
  if (light_cand && one_light) {
    o.origin = cand;
  } else if (!light_cand) {
    // No single term covers: the light terms together, if their samples cover the rest.
    std::vector<size_t> lights;
    std::vector<size_t> joined;
    for (size_t k : nf)
      if (is_light(k)) {
        lights.push_back(k);
        std::vector<size_t> u;
        std::set_union(joined.begin(), joined.end(), results[k].nonfinite_samples.begin(),
                       results[k].nonfinite_samples.end(), std::back_inserter(u));
        joined.swap(u);
      }
    bool covered = !lights.empty();
    for (size_t k : nf)
      covered = covered && std::includes(joined.begin(), joined.end(), results[k].nonfinite_samples.begin(),
                                         results[k].nonfinite_samples.end());
    if (covered) o.origin = lights;
    // No light term has NaN/Inf at all: a term that covers the rest is where they arise.
    else if (lights.empty() && cand.size() == 1) o.origin = cand;
  }
  o.attributed = !o.origin.empty();
  if (o.attributed) {
    bool one = true;
    for (size_t k : o.origin) one = one && results[k].term.light == results[o.origin.front()].term.light;
    o.origin_name = o.origin.size() == 1 ? results[o.origin.front()].term.label()
                    : one               ? "light" + std::to_string(results[o.origin.front()].term.light)
                                        : labels(results, o.origin);
  }
  for (size_t k : nf)
    if (std::find(o.origin.begin(), o.origin.end(), k) == o.origin.end()) o.carriers.push_back(k);

  size_t samples_at = 0;  // the most samples any of the named terms is non-finite at
  bool any_inf = false;
  for (size_t k : nf) any_inf = any_inf || results[k].inf_count;
  const char* what = any_inf ? "NaN/Inf" : "NaN";
  if (o.attributed) {
    size_t nan = 0, inf = 0;
    for (size_t k : o.origin) {
      samples_at = std::max(samples_at, results[k].nonfinite_samples.size());
      nan = std::max(nan, results[k].nan_count);
      inf = std::max(inf, results[k].inf_count);
    }
    o.text = std::string(what) + " arise" + (any_inf ? "" : "s") + " in " + labels(results, o.origin) + " (" +
             (o.origin.size() == 1 ? nonFiniteText(nan, inf)
                                   : "at " + std::to_string(samples_at) + " samples") +
             ")";
    if (!o.carriers.empty()) {
      bool only_sum = true;
      for (size_t k : o.carriers) only_sum = only_sum && is_sum(k);
      o.text += "; " + labels(results, o.carriers) + (o.carriers.size() == 1 ? " carries" : " carry") + " it" +
                (only_sum ? "" : " (every pass still evaluates the enabled lights, and 0 \u00b7 NaN = NaN)");
    }
    return o;
  }
  for (size_t k : nf) samples_at = std::max(samples_at, results[k].nonfinite_samples.size());
  bool same = true;
  for (size_t k : nf)
    same = same && results[k].nonfinite_samples == results[nf.front()].nonfinite_samples;
  size_t nf_terms = 0;
  for (size_t k : nf) nf_terms += !is_sum(k);
  if (same && nf_terms == compared_terms)
    o.text = std::string("every term is ") + (any_inf ? "NaN or Inf" : "NaN") + " at the same " +
             std::to_string(samples_at) + " samples: which light it arises in cannot be told";
  else if (same)
    o.text = std::string(what) + " at the same " + std::to_string(samples_at) + " samples in " + labels(results, nf) +
             ": which light it arises in cannot be told";
  else
    o.text = std::string(what) + " in " + labels(results, nf) + ", which no light's terms account for";
  return o;
}

}  // namespace glp
