#include "judge/deviations.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>

#include "judge/tolerance.hpp"
#include "reference/evaluate_samples.hpp"

namespace glp {

namespace {


/// Why one over-tolerance sample is explained (or not) by a deviation.
struct SampleContext {
  const Scene& scene;
  const SampleSet& samples;
  const ref::SampleEvaluation<double>& ev;
  size_t term;      // index into ev.terms
  size_t sample;
  int channel;
  double value, reference;
  double tolerance;  // what a correct float implementation is allowed at this value
  double half_step;  // FailingValue::half_step
  /// The reference lit with the scene's integer normals and colours converted by GL 4.2's
  /// signed rule instead of GL 2.1's (for rules with needs_gl42_inputs; else null).
  const ref::SampleEvaluation<double>* gl42 = nullptr;
  /// The reference lit with every sample back facing (for rules with needs_back_facing).
  const ref::SampleEvaluation<double>* back = nullptr;
};

struct Rule {
  KnownDeviation info;
  /// Whether the deviation can apply to this evaluator and state at all.
  std::function<bool(const Scene&, const EvaluatorTraits& evaluator)> applies;
  /// Whether it explains this failing sample.
  std::function<bool(const SampleContext&)> explains;
  /// Whether its wrong values may be NaN or ±Inf. Only such a rule explains a non-finite
  /// value; every other rule's model is a finite number, which NaN never matches.
  bool non_finite = false;
  /// Whether `explains` reads SampleContext::gl42.
  bool needs_gl42_inputs = false;
  /// Whether `explains` reads SampleContext::back.
  bool needs_back_facing = false;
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

/// Mesa's ffvertex_prog.c gives light i a computed attenuation (spot and/or distance)
/// when its cutoff is not 180, or when it is positional with (k0, k1, k2) != (1, 0, 0)
/// (the state key's light_attenuated); only then does the shininess-0 program run LIT.
bool mesaAttenuated(const Light& L) {
  const bool distance = L.position.w != 0 &&
                        !(L.constant_attenuation == 1 && L.linear_attenuation == 0 && L.quadratic_attenuation == 0);
  return L.spot_cutoff != 180 || distance;
}

/// What Mesa's fixed function produces with shininess 0 for an attenuated or spot light:
/// build_lighting() writes n·VP into all four components of `dots` (DP3 without a write
/// mask) and LIT then takes dots.w = n·VP as the exponent, so the specular factor is
/// (n·VP)^(n·VP) instead of 0^0 = x^0 = 1. Returns the modelled value of the sample's term
/// and channel (the reference's value for terms the deviation leaves alone) and, in *slack,
/// the extra error the model itself carries: pow's polynomial (kPowPolyRel) and the
/// sensitivity of x^x, (1 + |ln x|) per unit of n·VP, to a few ULPs in n·VP.
double mesaLitExponentModel(const SampleContext& c, double* slack) {
  using tolerance_constants::kPowPolyRel;
  constexpr double u = 0x1p-24;
  constexpr double kDotUlps = 8;  // n·VP of float-normalized vectors: a few roundings
  const Scene& s = c.scene;
  const TermId& t = c.ev.terms[c.term];
  *slack = 0;
  auto factor = [&](size_t k, double* sl) {
    const double x = c.ev.n_dot_vp[k][c.sample];
    if (!(x > 0)) return 1.0;  // no specular at all: LIT's select gives 0 either way
    const double f = std::pow(x, x);
    *sl = f * (kPowPolyRel + kDotUlps * u * (1 + std::abs(std::log(x))));
    return f;
  };
  auto affected = [&](int light) { return mesaAttenuated(s.state.lights[size_t(light)]); };
  if (t.kind == TermKind::Specular) {
    for (size_t k = 0; k < c.ev.lights.size(); ++k)
      if (c.ev.lights[k] == t.light && affected(t.light)) {
        double sl = 0;
        const double f = factor(k, &sl);
        *slack = std::abs(c.reference) * sl;
        return c.reference * f;
      }
    return c.reference;
  }
  if (t.kind != TermKind::Sum || c.channel == 3) return c.reference;  // alpha is the diffuse alpha
  // The Sum: clamp(clamp(primary) + clamp(secondary)) (or unclamped), with each affected
  // light's specular term scaled by its factor.
  double primary = 0, secondary = 0;
  for (size_t u_ = 0; u_ + 1 < c.ev.terms.size(); ++u_) {
    const TermId& o = c.ev.terms[u_];
    double v = c.ev.values[u_][4 * c.sample + size_t(c.channel)];
    if (o.kind == TermKind::Specular) {
      for (size_t k = 0; k < c.ev.lights.size(); ++k)
        if (c.ev.lights[k] == o.light && affected(o.light)) {
          double sl = 0;
          const double f = factor(k, &sl);
          *slack += std::abs(v) * sl;
          v *= f;
        }
      (s.state.model.separate_specular ? secondary : primary) += v;
    } else {
      primary += v;
    }
  }
  if (!s.state.clamp_color) return primary + secondary;
  auto cl = [](double x) { return std::min(1.0, std::max(0.0, x)); };
  return cl(cl(primary) + cl(secondary));
}

/// The value agrees with the model, and the deviation is what moved it: the model is
/// further from the reference than the value is from the model. (Not "the model alone
/// exceeds the tolerance": where the deviation moves a value by just under the tolerance,
/// the float error of a correct implementation may carry it over; seen in the Sum of sweep
/// cases random.s20261213.05542 and .04783.) A fixed-point read-back holds the clamped
/// value, rounded by up to half a step. `slack`: the model's own error.
bool agreesWithModel(const SampleContext& c, double model, double slack) {
  double reference = c.reference;
  if (c.half_step > 0) {
    model = std::clamp(model, 0.0, 1.0);
    reference = std::clamp(reference, 0.0, 1.0);
  }
  const double moved = std::abs(model - reference), left = std::abs(c.value - model);
  return left <= c.tolerance + slack && moved + c.half_step > left;
}

bool mesaLitExponentAt(const SampleContext& c) {
  const bool front = c.samples.front_facing[c.sample] != 0;
  if (shininessAt(c.scene, front) != 0 || c.scene.state.front.shininess != 0) return false;
  double slack = 0;
  const double model = mesaLitExponentModel(c, &slack);
  return agreesWithModel(c, model, slack);
}

/// Mesa converts signed normalized normals and colours by GL 4.2's rule: the value is the
/// reference lit with those inputs (SampleContext::gl42). The model's own float error is
/// that of the reference it is (the tolerance covers it).
bool signedGl42At(const SampleContext& c) {
  if (c.gl42 == nullptr || c.term >= c.gl42->values.size()) return false;
  const double model = c.gl42->values[c.term][4 * c.sample + size_t(c.channel)];
  return std::isfinite(model) && agreesWithModel(c, model, 0);
}

/// softpipe's GL core path gives points gl_FrontFacing = false: the value is the sample lit
/// as a back face (SampleContext::back).
bool softpipePointBackAt(const SampleContext& c) {
  if (c.back == nullptr || c.term >= c.back->values.size()) return false;
  const double model = c.back->values[c.term][4 * c.sample + size_t(c.channel)];
  // The tolerance is the front face's, which may be 0 where the front is unlit; the back
  // face's own float error is that of a lit value: pow's relative error (2^-18 on
  // llvmpipe's model, kPowPolyRel) times a few, and some ULPs. The deviation moves the
  // values by far more (the whole back-face lighting).
  const double slack = 8 * tolerance_constants::kPowPolyRel * std::abs(model) + 64 * 0x1p-24;
  return std::isfinite(model) && agreesWithModel(c, model, slack);
}


/// What llvmpipe reads from a GL_FIXED vertex array: its vertex fetch (gallivm,
/// lp_build_extract_soa_chan) scales a 32-bit fixed-point channel by 1/(2^16 - 1) instead
/// of 1/2^16, fl(fl(k) * fl(1/65535)). `v` is a value the fixed-point evaluator sent as the
/// GLfixed k = v * 65536 (a multiple of 2^-16: the judge lights the converted scene).
float llvmpipeFixedFetch(float v) {
  const double k = std::nearbyint(double(v) * 65536.0);
  return float(double(float(k)) * double(float(1.0 / 65535.0)));
}

/// The sample's term and channel lit with its position, normal and colour as llvmpipe
/// fetches them from the GL_FIXED arrays (everything else, the state and the matrices,
/// goes through glLightxv, glMaterialxv, glLoadMatrixx, which convert k / 65536 exactly).
double llvmpipeFixedArrayModel(const SampleContext& c) {
  const SampleSet& s = c.samples;
  const size_t i = c.sample;
  SampleSet one = s.cutOut(i);
  for (int k = 0; k < 3; ++k) {
    one.pos_obj[k][0] = llvmpipeFixedFetch(one.pos_obj[k][0]);
    one.nrm_obj[k][0] = llvmpipeFixedFetch(one.nrm_obj[k][0]);
    one.tri_a_obj[k][0] = llvmpipeFixedFetch(one.tri_a_obj[k][0]);
    one.tri_b_obj[k][0] = llvmpipeFixedFetch(one.tri_b_obj[k][0]);
  }
  for (int k = 0; k < 4; ++k) one.color[k][0] = llvmpipeFixedFetch(one.color[k][0]);
  const auto ev = ref::evaluateSamples<double>(c.scene.state, c.scene.eyeFromObject, one, 1);
  if (c.term >= ev.terms.size() || !(ev.terms[c.term] == c.ev.terms[c.term])) return c.reference;
  return ev.values[c.term][size_t(c.channel)];
}

bool llvmpipeFixedArrayAt(const SampleContext& c) {
  // The model moves a value by a few 1e-6: only one next to a rounding boundary of the
  // 8-bit buffer shows it.
  return agreesWithModel(c, llvmpipeFixedArrayModel(c), 0);
}

const std::vector<Rule>& rules() {
  static const std::vector<Rule> r = {
      {{"mesa-color-material-back-only",
        "Mesa's fixed-function vertex program lights back faces wrongly when glColorMaterial "
        "tracks GL_BACK alone (two-sided lighting): measured on Mesa 22.3 softpipe as a doubled "
        "scene and light ambient, on llvmpipe as unrelated values that change from run to run "
        "(at times NaN or 1e26: data never written); GL_FRONT and GL_FRONT_AND_BACK are right"},
       [](const Scene& s, const EvaluatorTraits& e) {
         return e.kind == EvaluatorKind::FixedFunction && s.state.color_material.enabled &&
                s.state.color_material.face == Face::Back && s.state.model.two_side;
       },
       [](const SampleContext& c) { return c.samples.front_facing[c.sample] == 0; },
       /*non_finite=*/true},
      {{"llvmpipe-pow-0-0",
        "llvmpipe computes pow(0, 0) as exp2(0 * log2 0) = 0, so with shininess 0 the specular "
        "term vanishes where n.h <= 0 < n.VP; GL 2.1 section 2.1.1 says 0^0 = 1 (GLSL leaves "
        "pow(0, 0) undefined, so a GLSL lighting shader must not rely on it)"},
       [](const Scene& s, const EvaluatorTraits& e) {
         // Mesa's own lighting (fixed function, the project's GLSL); a user's shader that
         // relies on pow(0, 0) is the shader's mistake, not the driver's.
         return e.driver == GalliumDriver::Llvmpipe && e.kind != EvaluatorKind::UserGlsl &&
                (s.state.front.shininess == 0 || s.state.back.shininess == 0);
       },
       [](const SampleContext& c) {
         // The produced value lacks the 0^0 = 1 contribution: it is below the reference.
         return powZeroZeroAt(c) && c.value < c.reference;
       }},
      {{"mesa-ff-shininess0-lit-exponent",
        "Mesa's fixed-function vertex program with shininess 0 and an attenuated or spot light "
        "writes n.VP into every component of its LIT operand, so LIT's exponent is n.VP: the "
        "specular factor is (n.VP)^(n.VP) (0.69 at n.VP = 1/e) instead of x^0 = 1; directional "
        "and unattenuated lights take a special-cased path and are right (measured on Mesa 22.3 "
        "llvmpipe and softpipe)"},
       [](const Scene& s, const EvaluatorTraits& e) {
         if (e.kind != EvaluatorKind::FixedFunction || s.state.front.shininess != 0) return false;
         for (const Light& L : s.state.lights)
           if (L.enabled && mesaAttenuated(L)) return true;
         return false;
       },
       mesaLitExponentAt},
      {{"mesa-signed-normalized-gl42-rule",
        "Mesa converts normals and colours given as GL_BYTE, GL_SHORT or GL_INT by GL 4.2's rule "
        "max(c / (2^(b-1) - 1), -1), in every API it offers, instead of the (2c + 1) / (2^b - 1) of GL 2.1 "
        "Table 2.9 (the rule of GL up to 4.1, GLES 1.1 and GLES 2.0): a byte 0 is 0 instead of 1/255, and "
        "127 and -127 are 1 and -1 instead of 1 and -0.992 (measured on Mesa 22.3 llvmpipe and softpipe, "
        "fixed function, GLSL attributes and GLES 1.1)"},
       [](const Scene& s, const EvaluatorTraits& e) {
         // A user's GLSL shader renders on Mesa llvmpipe too, and reads Mesa's vertex fetch.
         return e.kind != EvaluatorKind::Reference && (e.onMesaDriver() || e.kind == EvaluatorKind::UserGlsl) &&
                (isSignedInteger(s.state.normal_type) || isSignedInteger(s.state.color_type));
       },
       signedGl42At, /*non_finite=*/false, /*needs_gl42_inputs=*/true},
      {{"softpipe-glsl-points-back-facing",
        "softpipe's core-profile path gives the fragments of points gl_FrontFacing = false, so a GLSL "
        "shader that picks the face by it lights points as back faces under two-sided lighting; GL "
        "3.3 section 3.4 and GLSL 3.30 section 7.1 make points front facing (measured on Mesa 22.3 "
        "softpipe; llvmpipe and softpipe's fixed function are right)"},
       [](const Scene& s, const EvaluatorTraits& e) {
         return e.kind == EvaluatorKind::Glsl && e.driver == GalliumDriver::Softpipe && s.mesh.point_size > 0 &&
                s.state.model.two_side;
       },
       softpipePointBackAt, /*non_finite=*/false, /*needs_gl42_inputs=*/false, /*needs_back_facing=*/true},
      {{"llvmpipe-gl-fixed-array-scale",
        "llvmpipe reads a GL_FIXED vertex array (glNormalPointer, glColorPointer, glVertexPointer "
        "with GL_FIXED) as k / 65535 instead of the 16.16 value k / 65536: every fixed-point "
        "normal, colour and position is 1.0000153 times too large, which moves a lit value by a "
        "few 1e-6 and so a byte next to a rounding boundary by one step (measured on Mesa 22.3 "
        "llvmpipe; softpipe reads k / 65536)"},
       [](const Scene& s, const EvaluatorTraits& e) {
         (void)s;
         return e.kind == EvaluatorKind::FixedFunction && e.fixed_point && e.driver == GalliumDriver::Llvmpipe;
       },
       llvmpipeFixedArrayAt},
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

std::string deviationDescription(const std::string& name) {
  // "a+b": several deviations together, each explaining part of the failing values.
  std::string out;
  size_t start = 0;
  while (start <= name.size()) {
    const size_t plus = std::min(name.find('+', start), name.size());
    const std::string one = name.substr(start, plus - start);
    std::string d;
    for (const Rule& r : rules())
      if (r.info.name == one) d = r.info.description;
    if (d.empty()) return "";
    out += (out.empty() ? "" : "; and ") + d;
    start = plus + 1;
  }
  return out;
}

std::string explainDeviation(const Scene& scene, const SampleSet& samples, const ref::SampleEvaluation<double>& ev,
                             size_t term, const std::vector<FailingValue>& failing,
                             const EvaluatorTraits& evaluator) {
  if (failing.empty() || term >= ev.terms.size()) return "";
  std::vector<const Rule*> applicable;
  bool need_gl42 = false, need_back = false;
  for (const Rule& rule : rules())
    if (rule.applies(scene, evaluator)) {
      applicable.push_back(&rule);
      need_gl42 = need_gl42 || rule.needs_gl42_inputs;
      need_back = need_back || rule.needs_back_facing;
    }
  std::optional<ref::SampleEvaluation<double>> back;
  if (need_back) {
    SampleSet turned = samples;
    for (auto& f : turned.front_facing) f = 0;
    back = ref::evaluateSamples<double>(scene.state, scene.eyeFromObject, turned);
  }
  std::optional<ref::SampleEvaluation<double>> gl42;
  if (need_gl42) {
    SampleSet converted = samples;
    applyAttribTypes(scene.state.normal_type, scene.state.color_type, converted, SignedRule::Gl42);
    gl42 = ref::evaluateSamples<double>(scene.state, scene.eyeFromObject, converted);
  }
  // explained[k][f]: rule k explains failing value f.
  std::vector<std::vector<bool>> explained(applicable.size(), std::vector<bool>(failing.size(), false));
  for (size_t k = 0; k < applicable.size(); ++k) {
    bool all = true;
    for (size_t f = 0; f < failing.size(); ++f) {
      const FailingValue& v = failing[f];
      explained[k][f] = (std::isfinite(v.value) || applicable[k]->non_finite) &&
                        applicable[k]->explains(SampleContext{scene, samples, ev, term, v.sample, v.channel,
                                                              v.value, v.reference, v.tolerance, v.half_step,
                                                              gl42 ? &*gl42 : nullptr, back ? &*back : nullptr});
      all = all && explained[k][f];
    }
    if (all) return applicable[k]->info.name;  // one deviation explains everything
  }
  // Several together: every failing value explained by at least one of them, and each
  // one named explains at least one value (in rule order, e.g. two-sided colour
  // material on the back faces and the shininess-0 LIT exponent on the front ones).
  std::string names;
  std::vector<bool> covered(failing.size(), false);
  for (size_t k = 0; k < applicable.size(); ++k) {
    bool used = false;
    for (size_t f = 0; f < failing.size(); ++f)
      if (explained[k][f]) {
        used = true;
        covered[f] = true;
      }
    if (used) names += (names.empty() ? "" : "+") + applicable[k]->info.name;
  }
  for (bool c : covered)
    if (!c) return "";
  return names;
}

void classifyDeviations(const Scene& scene, const SampleSet& samples,
                        const ref::SampleEvaluation<double>& ev, const CaseTolerance& tol,
                        const RenderOutput& out, const std::string& backend_id,
                        const EvaluatorTraits& evaluator, std::vector<TermComparison>& results) {
  if (out.passes.size() != ev.terms.size()) return;
  const size_t n = samples.size();
  for (TermComparison& r : results) {
    // NaN and Inf are failing values too; only a rule marked non_finite explains them.
    if (r.status != Outcome::Fail || r.backend != backend_id) continue;
    size_t t = 0;
    while (t < ev.terms.size() && !(ev.terms[t] == r.term)) ++t;
    if (t == ev.terms.size() || out.passes[t].size() != 4 * n) continue;
    std::vector<FailingValue> failing;
    const int bits = r.tolerance.readback_bits;
    const double half_step = bits > 0 ? 0.5 / (std::ldexp(1.0, bits) - 1.0) : 0.0;
    for (size_t s_ = 0; s_ < n; ++s_) {
      if (t < tol.ambiguous.size() && s_ < tol.ambiguous[t].size() && tol.ambiguous[t][s_]) continue;
      for (int ch = 0; ch < r.channel_count; ++ch) {
        const double ref = ev.values[t][4 * s_ + ch];
        const double val = out.passes[t][4 * s_ + ch];
        if (!std::isfinite(ref)) continue;
        if (std::fabs(val - (half_step > 0 ? std::clamp(ref, 0.0, 1.0) : ref)) <= r.channels[ch].tolerance) continue;
        failing.push_back({s_, ch, val, ref, r.channels[ch].tolerance, half_step});
      }
    }
    const std::string name = explainDeviation(scene, samples, ev, t, failing, evaluator);
    if (!name.empty()) {
      r.deviation = name;
      const std::string non_finite = r.nan_count || r.inf_count
                                         ? " (" + std::to_string(r.nan_count) + " NaN and " +
                                               std::to_string(r.inf_count) + " Inf among them)"
                                         : "";
      r.reason = "known deviation " + name + " explains all " + std::to_string(failing.size()) +
                 " failing sample-channels" + non_finite + ": " + deviationDescription(name);
    }
  }
}

}  // namespace glp
