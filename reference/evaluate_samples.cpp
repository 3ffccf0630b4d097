#include "evaluate_samples.hpp"

#include <algorithm>
#include <thread>

namespace glp::ref {

template <class T>
SampleEvaluation<T> evaluateSamples(const LightingState& state, const dmat4& eyeFromObject,
                                    const SampleSet& s, unsigned threads) {
  const Plan<T> plan = makePlan<T>(state, eyeFromObject);
  SampleEvaluation<T> out;
  out.terms = activeTerms(state);
  const size_t n = s.size();
  out.values.assign(out.terms.size(), std::vector<T>(4 * n, T(0)));
  for (const auto& L : plan.lights) out.lights.push_back(L.index);
  out.n_dot_vp.assign(plan.lights.size(), std::vector<T>(n));
  out.n_dot_h.assign(plan.lights.size(), std::vector<T>(n));
  out.spot_cos.assign(plan.lights.size(), std::vector<T>(n));

  auto work = [&](size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i) {
      const vec3<T> p(T(s.pos_obj[0][i]), T(s.pos_obj[1][i]), T(s.pos_obj[2][i]));
      const vec3<T> nn(T(s.nrm_obj[0][i]), T(s.nrm_obj[1][i]), T(s.nrm_obj[2][i]));
      const vec4<T> c(T(s.color[0][i]), T(s.color[1][i]), T(s.color[2][i]), T(s.color[3][i]));
      const Lit<T> lit = evaluate(plan, p, nn, c, s.front_facing[i] != 0);
      for (size_t t = 0; t < out.terms.size(); ++t) {
        const TermId& id = out.terms[t];
        vec3<T> v(0);
        switch (id.kind) {
          case TermKind::Emission: v = lit.emission; break;
          case TermKind::SceneAmbient: v = lit.scene_ambient; break;
          case TermKind::Ambient: v = lit.light[id.light].ambient; break;
          case TermKind::Diffuse: v = lit.light[id.light].diffuse; break;
          case TermKind::Specular: v = lit.light[id.light].specular; break;
          case TermKind::Sum: v = vec3<T>(lit.color); break;
        }
        T* dst = &out.values[t][4 * i];
        dst[0] = v.x; dst[1] = v.y; dst[2] = v.z;
        dst[3] = id.kind == TermKind::Sum ? lit.color.w : lit.primary.w;
      }
      for (size_t l = 0; l < plan.lights.size(); ++l) {
        const LightEval<T>& e = lit.light[plan.lights[l].index];
        out.n_dot_vp[l][i] = e.n_dot_vp;
        out.n_dot_h[l][i] = e.n_dot_h;
        out.spot_cos[l][i] = glm::dot(-e.vp, plan.lights[l].spot_dir_eye);
      }
    }
  };
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  threads = std::min<unsigned>(threads, std::max<size_t>(1, n / 4096));
  if (threads <= 1) {
    work(0, n);
  } else {
    std::vector<std::thread> pool;
    const size_t chunk = (n + threads - 1) / threads;
    for (unsigned t = 0; t < threads; ++t)
      pool.emplace_back(work, std::min(n, t * chunk), std::min(n, (t + 1) * chunk));
    for (auto& th : pool) th.join();
  }
  return out;
}

template SampleEvaluation<float> evaluateSamples<float>(const LightingState&, const dmat4&, const SampleSet&, unsigned);
template SampleEvaluation<double> evaluateSamples<double>(const LightingState&, const dmat4&, const SampleSet&, unsigned);
template SampleEvaluation<long double> evaluateSamples<long double>(const LightingState&, const dmat4&, const SampleSet&, unsigned);

}  // namespace glp::ref
