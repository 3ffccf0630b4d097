// Robust vs plain GLSL: which cases the robust variant repairs, and its cost per frame.
#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

#include "errors.hpp"
#include "stability.hpp"

namespace glp::stability {

namespace {

bool bad(Verdict v) { return v == Verdict::Unstable || v == Verdict::NonFinite || v == Verdict::Deviation; }
bool good(Verdict v) { return v == Verdict::Ok || v == Verdict::IllConditioned; }

/// "glsl-vertex-robust-llvmpipe" → "glsl-vertex-llvmpipe"; "" when not a robust id.
std::string plainOf(const std::string& id) {
  const std::string tag = "-robust-";
  const size_t at = id.find(tag);
  if (id.rfind("glsl-", 0) != 0 || at == std::string::npos) return "";
  return id.substr(0, at) + "-" + id.substr(at + tag.size());
}

}  // namespace

std::vector<RobustPair> compareRobust(const std::vector<CaseResult>& results) {
  std::vector<RobustPair> pairs;
  if (results.empty()) return pairs;
  const auto& evs = results.front().evaluators;
  for (const EvaluatorResult& e : evs) {
    const std::string plain = plainOf(e.id);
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
  // Marginal cost per frame: (t(hi frames) − t(lo frames)) / (hi − lo), which leaves out
  // the context, the compile and the first draw's lazy work. Plain and robust are
  // measured alternately, `repeats` times, and the smallest estimate of each is kept (the
  // machine's other load only ever adds time).
  for (RobustPair& p : pairs) {
    Backend* pb = find(p.plain);
    Backend* rb = find(p.robust);
    p.frame_samples = samples.size();
    if (!pb || !rb || pb->unavailableReason() || rb->unavailableReason()) {
      p.cost_note = "not measured: an evaluator of the pair is unavailable";
      continue;
    }
    const bool slow = p.plain.find("softpipe") != std::string::npos;  // ~0.2 s per frame
    const int lo = 2, hi = lo + (slow ? std::max(2, frames / 4) : frames);
    auto estimate = [&](Backend* be) {
      const RenderOutput o_lo = be->render(sc, samples, std::vector<Pass>(size_t(lo), sum));
      const RenderOutput o_hi = be->render(sc, samples, std::vector<Pass>(size_t(hi), sum));
      return std::max(0.0, (o_hi.render_ms - o_lo.render_ms) / (hi - lo));
    };
    try {
      double bp = -1, br = -1;
      for (int r = 0; r < repeats; ++r) {
        const double ep = estimate(pb), er = estimate(rb);
        bp = bp < 0 ? ep : std::min(bp, ep);
        br = br < 0 ? er : std::min(br, er);
      }
      p.plain_frame_ms = bp;
      p.robust_frame_ms = br;
      p.cost_note = std::to_string(samples.size()) + " samples (" + std::to_string(3 * samples.size()) +
                    " vertices), one full-state pass per frame, marginal time per frame (" + std::to_string(hi) +
                    " vs " + std::to_string(lo) + " frames), best of " + std::to_string(repeats) +
                    " alternating runs; CPU rasterizers on a shared machine: differences under ~20% are noise";
    } catch (const std::exception& e) {
      p.plain_frame_ms = p.robust_frame_ms = -1;
      p.cost_note = std::string("not measured: ") + e.what();
    }
  }
}

}  // namespace glp::stability
