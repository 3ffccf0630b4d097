#include "compare.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <stdexcept>

namespace glp {

namespace {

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
  for (int c = 0; c < r.channel_count; ++c) {
    ChannelStats& st = r.channels[c];
    for (size_t i = 0; i < n; ++i) {
      const double ref_v = want[4 * i + c];
      const double v = got[4 * i + c];
      if (!std::isfinite(ref_v)) { ++st.undefined; continue; }
      const bool bad = !std::isfinite(v);
      // NaN or Inf is legal only where a light factor leaves the float range (GL 2.1
      // §2.1.1); next to a step either side is legal, but not a non-number.
      if (bad && (amb[i] & kFloatRange)) { ++st.ambiguous; continue; }
      if (bad) {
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
      if (amb[i] && !range_judged) { ++st.ambiguous; continue; }
      const double err = range_judged ? std::max({0.0, std::min(0.0, ref_v) - v, v - std::max(0.0, ref_v)})
                                      : std::abs(v - ref_v);
      ++st.counted;
      sum2[c] += err * err;
      st.max_ulp = std::max(st.max_ulp, err / ulpOfReference(ref_v));
      if (err > st.tolerance) ++st.over;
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
  if (nonfinite) {
    r.status = Status::Fail;
    r.reason = std::to_string(r.nan_count) + " NaN, " + std::to_string(r.inf_count) +
               " Inf where the reference is finite";
  } else if (r.over) {
    r.status = Status::Fail;
    r.reason = std::to_string(r.over) + " sample-channels over tolerance";
  } else {
    r.status = Status::Pass;
  }
}

}  // namespace

std::string statusName(Status s) {
  switch (s) {
    case Status::Pass: return "pass";
    case Status::Fail: return "fail";
    case Status::Skip: return "skip";
    case Status::NotApplicable: return "n/a";
  }
  return "?";
}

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
      r.status = Status::Fail;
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
    fail = fail || r.status == Status::Fail;
    pass = pass || r.status == Status::Pass;
    na = na && r.status == Status::NotApplicable;
  }
  if (fail) return Status::Fail;
  if (pass) return Status::Pass;
  return any && na ? Status::NotApplicable : Status::Skip;
}

}  // namespace glp
