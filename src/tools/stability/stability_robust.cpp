// Robust vs plain GLSL: which cases the robust variant repairs, and its cost per frame.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <glm/gtc/matrix_transform.hpp>

#include "core/errors.hpp"
#include "tools/stability/stability.hpp"
#include "gl/selection.hpp"

namespace glp::stability {

namespace {

bool bad(Verdict v) { return v == Verdict::Unstable || v == Verdict::NonFinite || v == Verdict::Deviation; }
bool good(Verdict v) { return v == Verdict::Ok || v == Verdict::IllConditioned; }


}  // namespace

std::vector<RobustPair> compareRobust(const std::vector<CaseResult>& results) {
  std::vector<RobustPair> pairs;
  if (results.empty()) return pairs;
  const auto& evs = results.front().evaluators;
  for (const EvaluatorResult& e : evs) {
    const std::string plain = gl::plainVariantOf(e.id);
    if (plain.empty()) continue;
    if (std::none_of(evs.begin(), evs.end(), [&](const EvaluatorResult& x) { return x.id == plain; })) continue;
    RobustPair p;
    p.plain = plain;
    p.robust = e.id;
    for (const CaseResult& c : results) {
      Verdict pv = Verdict::Skip, rv = Verdict::Skip;
      for (const EvaluatorResult& x : c.evaluators) {
        if (x.id == plain) pv = x.verdict;
        if (x.id == e.id) rv = x.verdict;
      }
      if (bad(pv) && good(rv)) p.repaired.push_back(c.name);
      else if (good(pv) && bad(rv)) p.regressed.push_back(c.name);
      else if (bad(pv) && bad(rv)) p.both_bad.push_back(c.name);
    }
    pairs.push_back(std::move(p));
  }
  return pairs;
}

void measureRobustCost(std::vector<RobustPair>& pairs, const std::vector<Backend*>& backends, int size, int frames,
                       int repeats) {
  // The benchmark scene: a sphere filling the image, a positional attenuated spot
  // light and a directional light, local viewer, specular.
  Scene sc;
  sc.name = "robust-cost";
  sc.width = sc.height = size;
  sc.mesh = makeSphere(24);
  sc.eyeFromObject = glm::lookAt(dvec3(0, 0, 3.5), dvec3(0), dvec3(0, 1, 0));
  sc.clipFromEye = glm::perspective(glm::radians(30.0), 1.0, 1.0, 10.0);
  LightingState& st = sc.state;
  st = defaultLightingState();
  st.model.local_viewer = true;
  st.front.specular = {0.9, 0.9, 0.9, 1};
  st.front.shininess = 32;
  st.back = st.front;
  Light& a = st.lights[0];
  a.enabled = true;
  a.ambient = {0.1, 0.1, 0.1, 1};
  a.position = {2, 2, 2, 1};
  a.spot_direction = {-1, -1, -1};
  a.spot_cutoff = 40;
  a.spot_exponent = 8;
  a.constant_attenuation = 1;
  a.linear_attenuation = 0.05;
  a.quadratic_attenuation = 0.01;
  Light& b = st.lights[1];
  b = a;
  b.position = {-1, 0.5, 1, 0};
  b.spot_cutoff = 180;
  b.constant_attenuation = 1;
  b.linear_attenuation = b.quadratic_attenuation = 0;
  st.eyeFromLight = sc.eyeFromObject;
  const SampleSet samples = rasterizeSamples(sc.mesh, sc.eyeFromObject, sc.clipFromEye, size, size);
  const Pass sum = makePasses(st).back();
  auto find = [&](const std::string& id) -> Backend* {
    for (Backend* x : backends)
      if (x->id() == id) return x;
    return nullptr;
  };
  // The backends' timing mode (Backend::setTiming): the Sum pass drawn again `frames`
  // times in the same context after a warm-up, each frame timed (state, clear, draw,
  // finish). The cost is the median frame; plain and robust are measured alternately,
  // `repeats` times, keeping the smallest median (the machine's other load only adds).
  for (RobustPair& p : pairs) {
    Backend* pb = find(p.plain);
    Backend* rb = find(p.robust);
    p.frame_samples = samples.size();
    if (!pb || !rb || pb->unavailableReason() || rb->unavailableReason()) {
      p.cost_note = "not measured: an evaluator of the pair is unavailable";
      continue;
    }
    const bool slow = pb->traits().driver == GalliumDriver::Softpipe;  // ~0.2 s per frame
    const int n_frames = slow ? std::max(3, frames / 4) : frames;
    auto median = [&](Backend* be) {
      be->setTiming(2, n_frames);
      RenderOutput o;
      try {
        o = be->render(sc, samples, {sum});
      } catch (...) {
        be->setTiming(0, 0);
        throw;
      }
      be->setTiming(0, 0);
      std::vector<double> f = o.frame_draw_ms;
      if (f.empty()) throw std::runtime_error(be->id() + " returned no frame times (no timing mode)");
      std::sort(f.begin(), f.end());
      return f[f.size() / 2];
    };
    const int reps = slow ? 1 : repeats;
    try {
      double bp = -1, br = -1;
      for (int r = 0; r < reps; ++r) {
        const double ep = median(pb), er = median(rb);
        bp = bp < 0 ? ep : std::min(bp, ep);
        br = br < 0 ? er : std::min(br, er);
      }
      p.plain_frame_ms = bp;
      p.robust_frame_ms = br;
      p.cost_note = std::to_string(samples.size()) + " samples (" + std::to_string(3 * samples.size()) +
                    " vertices), one full-state pass per frame; median of " + std::to_string(n_frames) +
                    " frames after 2 warm-up frames in one context, best of " + std::to_string(reps) +
                    " alternating runs (CPU rasterizers on a shared machine: small differences are noise)";
    } catch (const std::exception& e) {
      p.plain_frame_ms = p.robust_frame_ms = -1;
      p.cost_note = std::string("not measured: ") + e.what();
    }
  }
}

}  // namespace glp::stability
