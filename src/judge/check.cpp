#include "judge/check.hpp"

#include <chrono>
#include <optional>

#include "judge/deviations.hpp"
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
  d.samples = rasterizeSamples(scene.mesh, scene.eyeFromObject, scene.clipFromEye, scene.width,
                               scene.height);
  cr.samples = d.samples.size();
  const auto t0 = clock::now();
  d.reference = ref::evaluateSamples<double>(scene.state, scene.eyeFromObject, d.samples);
  cr.reference_ms = std::chrono::duration<double, std::milli>(clock::now() - t0).count();
  const CaseTolerance tol = deriveTolerances(scene, d.samples, d.reference);
  const std::vector<Pass> passes = makePasses(scene.state);

  if (options.observer) cr.images_dir = options.observer->reference(scene, d.samples, d.reference);

  for (Backend* b : backends) {
    BackendStatus bs;
    bs.id = b->id();
    bs.kind = b->kind();
    std::optional<Outcome> render_failed;  // crash / timeout / fail of the render itself
    bs.description = b->description();
    std::vector<TermComparison> results;
    if (auto why = b->notApplicable(scene)) {
      bs.available = true;
      bs.reason = *why;
      results = notCompared(d.reference, tol, bs.id, Outcome::NotApplicable, *why);
    } else {
      // No probe before the render (a probe creates a context of its own in a child, as
      // costly as the render's): an evaluator that cannot run here throws
      // BackendUnavailable from render(), and a render that fails otherwise is probed
      // then, so that one which cannot make a context here is still a skip.
      bs.available = true;
      try {
        RenderOutput out = b->render(scene, d.samples, passes);
        bs.renderer = out.renderer;
        bs.version = out.version;
        bs.setup_ms = out.setup_ms;
        bs.render_ms = out.render_ms;
        bs.readback_ms = out.readback_ms;
        results = compareEvaluator(scene, d.samples, d.reference, tol, out, bs.id);
        classifyDeviations(scene, d.samples, d.reference, tol, out, bs.id, bs.kind, results);
        if (options.observer)
          options.observer->evaluator(scene, d.samples, d.reference, tol, out, bs.id);
        d.outputs.emplace_back(bs.id, std::move(out));
      } catch (const BackendUnavailable& e) {
        bs.available = false;
        bs.reason = e.what();
        results = notCompared(d.reference, tol, bs.id, Outcome::Skip, e.what());
      } catch (const BackendError& e) {
        if (auto why = b->unavailableReason()) {
          bs.available = false;
          bs.reason = *why;
          results = notCompared(d.reference, tol, bs.id, Outcome::Skip, *why);
        } else {
          bs.reason = e.what();
          render_failed = e.outcome;
          results = notCompared(d.reference, tol, bs.id, Outcome::Fail, e.what());
        }
      }
    }
    bs.status = render_failed ? *render_failed : overallStatus(results, bs.id);
    cr.backends.push_back(std::move(bs));
    for (auto& r : results) cr.results.push_back(std::move(r));
  }
  return cr;
}

}  // namespace glp
