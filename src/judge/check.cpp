#include "judge/check.hpp"

#include <chrono>
#include <optional>

#include "core/parallel.hpp"
#include "judge/deviations.hpp"
#include "judge/evaluate.hpp"
#include "judge/tolerance.hpp"

namespace glp {

CaseResult checkScene(const Scene& scene, const std::vector<Backend*>& backends,
                      const CheckOptions& options, CheckData* data) {
  using clock = std::chrono::steady_clock;
  CaseResult cr;
  cr.scene_name = scene.name;
  cr.scene_path = scene.source_path;
  cr.model = modelName(scene.state.specular_model);
  cr.width = scene.width;
  cr.height = scene.height;

  CheckData local;
  CheckData& d = data ? *data : local;
  d.samples = sceneSamples(scene);
  cr.samples = d.samples.size();
  const auto t0 = clock::now();
  d.reference = ref::evaluateSamples<double>(scene.state, scene.eyeFromObject, d.samples);
  cr.reference_ms = std::chrono::duration<double, std::milli>(clock::now() - t0).count();
  cr.tolerance_profile = profileName(options.profile);
  // The float bound under the profile's model; each evaluator is judged with it laid
  // under the profile for its read-back (judgedTolerance).
  const CaseTolerance tol = deriveTolerances(scene, d.samples, d.reference, toleranceModelFor(options.profile));
  const std::vector<Pass> passes = makePasses(scene.state);

  if (options.observer) cr.images_dir = options.observer->reference(scene, d.samples, d.reference);

  // One evaluator's step: render, compare, classify, show the observer. The evaluators
  // are independent (each GL one renders in its own child process), so up to
  // options.jobs of them run side by side; their results are put together in order.
  struct One {
    BackendStatus bs;
    std::vector<TermComparison> results;
    std::optional<RenderOutput> out;
  };
  auto evaluate = [&](Backend* b) {
    One o;
    BackendStatus& bs = o.bs;
    bs.id = b->id();
    bs.kind = b->kind();
    bs.description = b->description();
    bs.readback_bits = b->colorBits();
    // An evaluator that converts its inputs (Backend::convertsInputs: GLES 1.1's 16.16 values)
    // is judged against the reference of what GL receives from it, and renders those values.
    struct Converted {
      Scene scene;
      SampleSet samples;
      ref::SampleEvaluation<double> reference;
      CaseTolerance tol;
      std::vector<Pass> passes;
    };
    std::optional<Converted> conv;
    if (b->convertsInputs() && !b->notApplicable(scene)) {
      conv.emplace(Converted{scene, d.samples, {}, {}, {}});
      b->convertInputs(conv->scene, conv->samples);
      conv->reference = ref::evaluateSamples<double>(conv->scene.state, conv->scene.eyeFromObject, conv->samples);
      conv->tol = deriveTolerances(conv->scene, conv->samples, conv->reference, toleranceModelFor(options.profile));
      conv->passes = makePasses(conv->scene.state);
    }
    const Scene& sc = conv ? conv->scene : scene;
    const SampleSet& ss = conv ? conv->samples : d.samples;
    const ref::SampleEvaluation<double>& ev = conv ? conv->reference : d.reference;
    const CaseTolerance& base = conv ? conv->tol : tol;
    const std::vector<Pass>& ps = conv ? conv->passes : passes;
    Attempt<RenderOutput> at = attemptRender<RenderOutput>(*b, scene, [&] { return b->render(sc, ss, ps); });
    bs.available = at.outcome != Outcome::Skip;
    if (at.rendered()) {
      RenderOutput& out = *at.output;
      bs.renderer = out.renderer;
      bs.version = out.version;
      bs.setup_ms = out.setup_ms;
      bs.render_ms = out.render_ms;
      bs.readback_ms = out.readback_ms;
      const CaseTolerance judged = judgedTolerance(base, options.profile, b->colorBits());
      o.results = compareEvaluator(sc, ss, ev, judged, out, bs.id);
      classifyDeviations(sc, ss, ev, judged, out, bs.id, b->traits(), o.results);
      if (options.observer) options.observer->evaluator(sc, ss, ev, judged, out, bs.id);
      bs.status = overallStatus(o.results, bs.id);
      o.out = std::move(out);
    } else {
      bs.reason = at.reason;
      // The terms of a render that failed, crashed or hung are failures; the evaluator's
      // status says which.
      const bool failed = at.outcome != Outcome::Skip && at.outcome != Outcome::NotApplicable;
      o.results = notCompared(ev, judgedTolerance(base, options.profile, b->colorBits()), bs.id,
                              failed ? Outcome::Fail : at.outcome, at.reason);
      bs.status = at.outcome;
    }
    return o;
  };
  std::vector<One> done(backends.size());
  parallelFor(backends.size(), options.jobs, [&](size_t i) { done[i] = evaluate(backends[i]); });
  for (One& o : done) {
    if (o.out) d.outputs.emplace_back(o.bs.id, std::move(*o.out));
    cr.backends.push_back(std::move(o.bs));
    for (auto& r : o.results) cr.results.push_back(std::move(r));
  }
  return cr;
}

}  // namespace glp
