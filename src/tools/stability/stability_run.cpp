// Running the stability catalogue: probing the evaluators, the analyses, the renders
// (each in an isolated child) and the verdicts (model: stability.hpp).
#include <algorithm>
#include <atomic>
#include <mutex>
#include <thread>

#include "core/parallel.hpp"
#include "gl/common_isolate.hpp"
#include "judge/evaluate.hpp"
#include "tools/stability/stability.hpp"
#include "tools/stability/stability_analysis_detail.hpp"

namespace glp::stability {

using namespace detail;

// ---- running the catalogue -------------------------------------------------------------------------

namespace {

/// Runs f(0..count-1) on `jobs` threads; 1 in sanitized builds (parallelFor applies
/// kForkUnsafeAllocator).
template <class F> void parallelJobs(size_t count, unsigned jobs, F&& f) {
  parallelFor(count, jobs, f);
}

CaseResult summarize(const Case& c, const CaseAnalysis& a) {
  CaseResult cr;
  cr.name = c.name;
  cr.group = c.group;
  cr.description = c.description;
  cr.axis = c.axis;
  cr.axis_log = c.axis_log;
  cr.scene_file = c.scene_file;
  cr.samples = c.samples.size();
  cr.notes = c.notes;
  cr.notes_text = c.notes_text;
  cr.reference = a.refcheck;
  cr.analysis_ms = a.analysis_ms;
  for (const TermId& t : a.d.terms) cr.terms.push_back(t.label());
  const size_t T = a.d.terms.size(), n = a.n;
  cr.term_bound_max.assign(T, 0.0);
  for (size_t t = 0; t < T; ++t)
    for (size_t i = 0; i < n; ++i) {
      if (a.undefined[t][i]) continue;
      for (int k = 0; k < channelsOf(a.d.terms[t]); ++k)
        cr.term_bound_max[t] = std::max(cr.term_bound_max[t], std::max(a.bound[t][4 * i + size_t(k)], a.bound_wc[t][4 * i + size_t(k)]));
      for (int k = 0; k < channelsOf(a.d.terms[t]); ++k) {
        const size_t j = 4 * i + size_t(k);
        const double r = std::abs(a.d.values[t][j]);
        if (r >= a.peak[t][size_t(k)] * 0x1p-10 && r > 0) {
          cr.kappa_max = std::max(cr.kappa_max, a.kappa[t][j]);
          cr.bound_max_rel = std::max(cr.bound_max_rel, a.bound[t][j] / r);
        }
        cr.bound_max_abs = std::max(cr.bound_max_abs, a.bound[t][j]);
      }
    }
  const size_t f = size_t(a.focus);
  cr.sample_ref.resize(n);
  cr.sample_kappa.assign(n, 0);
  cr.sample_bound.assign(n, 0);
  cr.sample_bound_wc.assign(n, 0);
  cr.sample_undefined.assign(n, 0);
  for (size_t i = 0; i < n; ++i) {
    cr.sample_undefined[i] = a.undefined[f][i];
    cr.undefined_samples += a.undefined[f][i];
    for (int k = 0; k < 4; ++k) cr.sample_ref[i][size_t(k)] = a.d.values[f][4 * i + size_t(k)];
    for (int k = 0; k < channelsOf(a.d.terms[f]); ++k) {
      const size_t j = 4 * i + size_t(k);
      cr.sample_kappa[i] = std::max(cr.sample_kappa[i], a.kappa[f][j]);
      cr.sample_bound[i] = std::max(cr.sample_bound[i], std::max(a.bound[f][j], a.bound_wc[f][j]));
      cr.sample_bound_wc[i] = std::max(cr.sample_bound_wc[i], a.bound_wc[f][j]);
    }
  }
  if (!c.per_light_axis.empty()) {
    for (size_t k = 0; k < c.per_light_axis.size(); ++k) {
      int idx = -1;
      for (size_t t = 0; t < T; ++t)
        if (a.d.terms[t].kind == c.focus && a.d.terms[t].light == int(k)) idx = int(t);
      cr.per_light_axis.push_back(c.per_light_axis[k]);
      cr.per_light_index.push_back(idx);
    }
  }
  return cr;
}

}  // namespace

std::vector<CaseResult> runCatalogue(const std::vector<Case>& cases, const std::vector<Backend*>& backends,
                                     const Options& options) {
  std::mutex mu;
  size_t done = 0;
  auto progress = [&](const std::string& what) {
    if (!options.progress) return;
    std::lock_guard<std::mutex> lock(mu);
    options.progress(what);
  };
  // 1. Which evaluators can run here (each probe is one isolated child).
  std::vector<std::optional<std::string>> unavailable(backends.size());
  parallelJobs(backends.size(), options.jobs, [&](size_t k) {
    try {
      unavailable[k] = backends[k]->unavailableReason();
    } catch (const std::exception& e) {
      unavailable[k] = std::string(e.what());
    }
    progress("probed " + backends[k]->id());
  });
  // 2. The analyses (CPU only; no child processes meanwhile).
  std::vector<std::shared_ptr<CaseAnalysis>> analyses(cases.size());
  parallelJobs(cases.size(), options.jobs, [&](size_t k) {
    analyses[k] = analyze(cases[k], options.trials);
    progress("analysed " + cases[k].name);
  });
  // 3. The renders.
  struct Job {
    size_t c, b;
  };
  std::vector<Job> jobs;
  for (size_t c = 0; c < cases.size(); ++c)
    for (size_t b = 0; b < backends.size(); ++b)
      if (!unavailable[b] && !backends[b]->notApplicable(cases[c].scene)) jobs.push_back({c, b});
  std::vector<std::optional<RenderOutput>> outputs(cases.size() * backends.size());
  std::vector<std::string> errors(cases.size() * backends.size());
  std::vector<uint8_t> skipped(cases.size() * backends.size(), 0);
  parallelJobs(jobs.size(), options.jobs, [&](size_t k) {
    const Job& j = jobs[k];
    const size_t slot = j.c * backends.size() + j.b;
    try {
      Backend& b = *backends[j.b];
      Attempt<RenderOutput> at = attemptRender<RenderOutput>(
          b, cases[j.c].scene, [&] { return b.render(cases[j.c].scene, cases[j.c].samples, analyses[j.c]->passes); });
      if (at.rendered()) {
        outputs[slot] = std::move(*at.output);
      } else {
        skipped[slot] = at.outcome == Outcome::Skip;
        errors[slot] = at.reason;
      }
    } catch (const std::exception& e) {  // anything else the render throws is an error of this case
      errors[slot] = e.what();
    }
    size_t d;
    {
      std::lock_guard<std::mutex> lock(mu);
      d = ++done;
    }
    progress("[" + std::to_string(d) + "/" + std::to_string(jobs.size()) + "] " + cases[j.c].name + " " +
             backends[j.b]->id());
  });
  // 4. Verdicts.
  std::vector<CaseResult> results;
  for (size_t c = 0; c < cases.size(); ++c) {
    CaseResult cr = summarize(cases[c], *analyses[c]);
    for (size_t b = 0; b < backends.size(); ++b) {
      const size_t slot = c * backends.size() + b;
      EvaluatorResult er;
      er.id = backends[b]->id();
      er.description = backends[b]->description();
      if (unavailable[b]) {
        er.verdict = Verdict::Skip;
        er.reason = *unavailable[b];
      } else if (auto why = backends[b]->notApplicable(cases[c].scene)) {
        er.verdict = Verdict::NotApplicable;
        er.reason = *why;
      } else if (outputs[slot]) {
        er = judge(cases[c], *analyses[c], *outputs[slot], er.id, backends[b]->traits());
        er.description = backends[b]->description();
      } else {
        er.verdict = skipped[slot] ? Verdict::Skip : Verdict::Error;
        er.reason = errors[slot];
      }
      cr.evaluators.push_back(std::move(er));
    }
    results.push_back(std::move(cr));
  }
  return results;
}

}  // namespace glp::stability
