#include "deviations.hpp"

#include <cmath>
#include <functional>

namespace glp {

namespace {

bool contains(const std::string& s, const char* what) { return s.find(what) != std::string::npos; }

/// Why one over-tolerance sample is explained (or not) by a deviation.
struct SampleContext {
  const Scene& scene;
  const SampleSet& samples;
  const ref::SampleEvaluation<double>& ev;
  size_t term;      // index into ev.terms
  size_t sample;
  int channel;
  double value, reference;
};

struct Rule {
  KnownDeviation info;
  /// Whether the deviation can apply to this evaluator and state at all.
  std::function<bool(const Scene&, const std::string& backend)> applies;
  /// Whether it explains this failing sample.
  std::function<bool(const SampleContext&)> explains;
};

double shininessAt(const Scene& s, bool front) {
  return front || !s.state.model.two_side ? s.state.front.shininess : s.state.back.shininess;
}

/// pow(0,0) = 0 on llvmpipe: for some light with shininess 0, n·VP > 0 ≥ n·ĥ at the
/// sample, and the term involves that light's specular.
bool powZeroZeroAt(const SampleContext& c) {
  const TermId& t = c.ev.terms[c.term];
  const bool front = c.samples.front_facing[c.sample] != 0;
  if (shininessAt(c.scene, front) != 0) return false;
  for (size_t k = 0; k < c.ev.lights.size(); ++k) {
    const int light = c.ev.lights[k];
    if (t.kind == TermKind::Specular && t.light != light) continue;
    if (t.kind != TermKind::Specular && t.kind != TermKind::Sum) return false;
    const double ndvp = c.ev.n_dot_vp[k][c.sample], ndh = c.ev.n_dot_h[k][c.sample];
    if (ndvp > 0 && ndh <= 0) return true;
  }
  return false;
}

const std::vector<Rule>& rules() {
  static const std::vector<Rule> r = {
      {{"mesa-color-material-back-only",
        "Mesa's fixed-function vertex program lights back faces wrongly when glColorMaterial "
        "tracks GL_BACK alone (two-sided lighting): measured on Mesa 22.3 softpipe as a doubled "
        "scene and light ambient, on llvmpipe as unrelated values; GL_FRONT and "
        "GL_FRONT_AND_BACK are right"},
       [](const Scene& s, const std::string& b) {
         return b.rfind("ff-", 0) == 0 && s.state.color_material.enabled &&
                s.state.color_material.face == Face::Back && s.state.model.two_side;
       },
       [](const SampleContext& c) { return c.samples.front_facing[c.sample] == 0; }},
      {{"llvmpipe-pow-0-0",
        "llvmpipe computes pow(0, 0) as exp2(0 * log2 0) = 0, so with shininess 0 the specular "
        "term vanishes where n.h <= 0 < n.VP; GL 2.1 section 2.1.1 says 0^0 = 1 (GLSL leaves "
        "pow(0, 0) undefined, so a GLSL lighting shader must not rely on it)"},
       [](const Scene& s, const std::string& b) {
         return contains(b, "llvmpipe") && (s.state.front.shininess == 0 || s.state.back.shininess == 0);
       },
       [](const SampleContext& c) {
         // The produced value lacks the 0^0 = 1 contribution: it is below the reference.
         return powZeroZeroAt(c) && c.value < c.reference;
       }},
  };
  return r;
}

}  // namespace

const std::vector<KnownDeviation>& knownDeviations() {
  static const std::vector<KnownDeviation> v = [] {
    std::vector<KnownDeviation> out;
    for (const Rule& r : rules()) out.push_back(r.info);
    return out;
  }();
  return v;
}

void classifyDeviations(const Scene& scene, const SampleSet& samples,
                        const ref::SampleEvaluation<double>& ev, const CaseTolerance& tol,
                        const RenderOutput& out, const std::string& backend_id,
                        std::vector<TermComparison>& results) {
  if (out.passes.size() != ev.terms.size()) return;
  const size_t n = samples.size();
  for (TermComparison& r : results) {
    if (r.status != Status::Fail || r.backend != backend_id || r.nan_count || r.inf_count) continue;
    size_t t = 0;
    while (t < ev.terms.size() && !(ev.terms[t] == r.term)) ++t;
    if (t == ev.terms.size() || out.passes[t].size() != 4 * n) continue;
    for (const Rule& rule : rules()) {
      if (!rule.applies(scene, backend_id)) continue;
      size_t failing = 0, explained = 0;
      for (size_t s = 0; s < n; ++s) {
        if (t < tol.ambiguous.size() && s < tol.ambiguous[t].size() && tol.ambiguous[t][s]) continue;
        for (int ch = 0; ch < r.channel_count; ++ch) {
          const double ref = ev.values[t][4 * s + ch];
          const double val = out.passes[t][4 * s + ch];
          if (!std::isfinite(ref)) continue;
          if (std::fabs(val - ref) <= r.channels[ch].tolerance) continue;
          ++failing;
          if (rule.explains(SampleContext{scene, samples, ev, t, s, ch, val, ref})) ++explained;
        }
      }
      if (failing > 0 && explained == failing) {
        r.deviation = rule.info.name;
        r.reason = "known deviation " + rule.info.name + " explains all " + std::to_string(failing) +
                   " failing sample-channels: " + rule.info.description;
        break;
      }
    }
  }
}

}  // namespace glp
