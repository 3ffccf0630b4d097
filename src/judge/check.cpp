#include "judge/check.hpp"

#include <chrono>
#include <mutex>
#include <optional>

#include "core/parallel.hpp"
#include "judge/deviations.hpp"
#include "judge/evaluate.hpp"
#include "judge/tolerance.hpp"

namespace glp {

namespace {

/// A case's evaluator-independent part: its samples, reference and tolerances.
struct Prepared {
  CaseResult header;  // everything but the evaluators and their results
  CheckData data;
  CaseTolerance tol;
  std::vector<Pass> passes;
};

void prepare(const Scene& scene, const CheckOptions& options, Prepared& p) {
  using clock = std::chrono::steady_clock;
  CaseResult& cr = p.header;
  cr.scene_name = scene.name;
  cr.scene_path = scene.source_path;
  cr.model = modelName(scene.state.specular_model);
  cr.width = scene.width;
  cr.height = scene.height;
  CheckData& d = p.data;
  d.samples = sceneSamples(scene);
  cr.samples = d.samples.size();
  const auto t0 = clock::now();
  d.reference = ref::evaluateSamples<double>(scene.state, scene.eyeFromObject, d.samples);
  cr.reference_ms = std::chrono::duration<double, std::milli>(clock::now() - t0).count();
  cr.tolerance_profile = profileName(options.profile);
  // The float bound under the profile's model; each evaluator is judged with it laid
  // under the profile for its read-back (judgedTolerance).
  p.tol = deriveTolerances(scene, d.samples, d.reference, toleranceModelFor(options.profile));
  p.passes = makePasses(scene.state);
  if (options.observer) cr.images_dir = options.observer->reference(scene, d.samples, d.reference);
}

/// One evaluator's part of a case.
struct One {
  BackendStatus bs;
  std::vector<TermComparison> results;
  std::optional<RenderOutput> out;
};

/// One evaluator's step: render, compare, classify, show the observer.
One evaluate(const Scene& scene, const Prepared& p, Backend* b, const CheckOptions& options) {
  const CheckData& d = p.data;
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
  const CaseTolerance& base = conv ? conv->tol : p.tol;
  const std::vector<Pass>& ps = conv ? conv->passes : p.passes;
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
}

/// The case's result, the evaluators in order.
CaseResult assemble(Prepared& p, std::vector<One>& done, CheckData* data) {
  CaseResult cr = std::move(p.header);
  for (One& o : done) {
    if (o.out) p.data.outputs.emplace_back(o.bs.id, std::move(*o.out));
    cr.backends.push_back(std::move(o.bs));
    for (auto& r : o.results) cr.results.push_back(std::move(r));
  }
  if (data) *data = std::move(p.data);
  return cr;
}

}  // namespace

CaseResult checkScene(const Scene& scene, const std::vector<Backend*>& backends,
                      const CheckOptions& options, CheckData* data) {
  Prepared p;
  prepare(scene, options, p);
  // The evaluators are independent (each GL one renders in its own child process), so up
  // to options.jobs of them run side by side; their results are put together in order.
  std::vector<One> done(backends.size());
  parallelFor(backends.size(), options.jobs, [&](size_t i) { done[i] = evaluate(scene, p, backends[i], options); });
  return assemble(p, done, data);
}

std::vector<CaseResult> checkScenes(const std::vector<Scene>& scenes, const std::vector<Backend*>& backends,
                                    const CheckOptions& options, const std::function<void(size_t)>& progress) {
  std::vector<Prepared> prepared(scenes.size());
  for (size_t k = 0; k < scenes.size(); ++k) prepare(scenes[k], options, prepared[k]);
  // One task per evaluator, its cases in order (an evaluator's persistent worker renders
  // one case at a time, as checkScene's would). The longest chains start first, so that
  // none begins last: the softpipe evaluators (the slowest by far), then the others, each
  // group from the end of the list (the GLSL ones, per fragment last, take longer than the
  // fixed-function ones). The order of work changes no result.
  std::vector<size_t> order;
  for (int pass = 0; pass < 2; ++pass)
    for (size_t i = backends.size(); i-- > 0;)
      if ((backends[i]->traits().driver == GalliumDriver::Softpipe) == (pass == 0)) order.push_back(i);
  std::vector<std::vector<One>> done(scenes.size(), std::vector<One>(backends.size()));
  std::mutex m;
  size_t finished = 0;
  parallelFor(order.size(), options.jobs, [&](size_t t) {
    const size_t i = order[t];
    for (size_t k = 0; k < scenes.size(); ++k) {
      done[k][i] = evaluate(scenes[k], prepared[k], backends[i], options);
      if (progress) {
        std::lock_guard<std::mutex> lock(m);
        progress(++finished);
      }
    }
  });
  std::vector<CaseResult> r;
  r.reserve(scenes.size());
  for (size_t k = 0; k < scenes.size(); ++k) r.push_back(assemble(prepared[k], done[k], nullptr));
  return r;
}

}  // namespace glp
