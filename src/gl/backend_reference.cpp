#include "gl/backend_reference.hpp"

#include <chrono>

#include "reference/evaluate_samples.hpp"

namespace glp {
namespace {

template <class T> class ReferenceBackend final : public Backend {
 public:
  explicit ReferenceBackend(std::string id, std::string precision)
      : id_(std::move(id)), precision_(std::move(precision)) {}
  std::string id() const override { return id_; }
  EvaluatorKind kind() const override { return EvaluatorKind::Reference; }
  std::string description() const override {
    return "reference evaluator (C++, " + precision_ + ")";
  }
  RenderOutput render(const Scene& scene, const SampleSet& samples,
                      const std::vector<Pass>& passes) override {
    using clock = std::chrono::steady_clock;
    const auto t0 = clock::now();
    // The equation is evaluated term by term directly from the full state; by
    // linearity this equals rendering each pass (tests/unit/reference/test_terms.cpp checks it).
    const ref::SampleEvaluation<T> ev =
        ref::evaluateSamples<T>(scene.state, scene.eyeFromObject, samples);
    RenderOutput out;
    out.renderer = "glparity reference (" + precision_ + ")";
    out.passes.resize(passes.size());
    for (size_t p = 0; p < passes.size(); ++p) {
      size_t t = 0;
      while (t < ev.terms.size() && !(ev.terms[t] == passes[p].term)) ++t;
      if (t == ev.terms.size()) throw BackendError(id_, "pass " + passes[p].term.label() + " has no term");
      out.passes[p].assign(ev.values[t].begin(), ev.values[t].end());
    }
    out.render_ms = std::chrono::duration<double, std::milli>(clock::now() - t0).count();
    // Timing mode (Backend::setTiming): the evaluation again, warm-up then repeats.
    for (int r = 0; timing_repeats_ > 0 && r < timing_warmup_ + timing_repeats_; ++r) {
      const auto t1 = clock::now();
      const ref::SampleEvaluation<T> again = ref::evaluateSamples<T>(scene.state, scene.eyeFromObject, samples);
      const double ms = std::chrono::duration<double, std::milli>(clock::now() - t1).count();
      if (r >= timing_warmup_) {
        out.frame_draw_ms.push_back(ms);
        out.frame_readback_ms.push_back(0);
      }
    }
    return out;
  }

 private:
  std::string id_, precision_;
};

}  // namespace

std::vector<std::unique_ptr<Backend>> makeReferenceBackends() {
  std::vector<std::unique_ptr<Backend>> v;
  v.push_back(std::make_unique<ReferenceBackend<float>>("reference-float", "float"));
  return v;
}

std::vector<std::unique_ptr<Backend>> makeOptInReferenceBackends() {
  std::vector<std::unique_ptr<Backend>> v;
  v.push_back(std::make_unique<ReferenceBackend<long double>>("reference-long-double", "long double"));
  return v;
}

}  // namespace glp
