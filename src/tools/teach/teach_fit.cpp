#include "tools/teach/teach_fit.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/errors.hpp"
#include "reference/lighting.hpp"
#include "tools/teach/teach_common.hpp"

namespace glp::teach {

namespace {

LightingState withSpecular(LightingState s, SpecularModel model, double exponent) {
  s.specular_model = model;
  s.front.shininess = exponent;
  s.back.shininess = exponent;
  return s;
}

template <class Fn> void forEachLit(const Scene& scene, const LightingState& st, const SampleSet& samples, Fn fn) {
  const ref::Plan<double> plan = ref::makePlan<double>(st, scene.eyeFromObject);
  for (size_t i = 0; i < samples.size(); ++i) {
    const ref::vec3<double> p(samples.pos_obj[0][i], samples.pos_obj[1][i], samples.pos_obj[2][i]);
    const ref::vec3<double> n(samples.nrm_obj[0][i], samples.nrm_obj[1][i], samples.nrm_obj[2][i]);
    const ref::vec4<double> c(samples.color[0][i], samples.color[1][i], samples.color[2][i], samples.color[3][i]);
    fn(i, plan, ref::evaluate(plan, p, n, c, samples.front_facing[i] != 0));
  }
}

/// S(s) and the statistics, in one pass.
BlinnFit evaluateFit(const HighlightBasis& b, const std::vector<double>& t, double s) {
  std::vector<double> model(3 * b.sample_count, 0.0);
  std::vector<uint8_t> lit(b.sample_count, 0);
  for (size_t k = 0; k < b.x.size(); ++k) {
    const double xs = std::pow(b.x[k], s);  // 0^0 = 1 (GL 2.1 §2.1.1)
    for (int c = 0; c < 3; ++c) model[3 * b.sample[k] + size_t(c)] += b.coef[k][size_t(c)] * xs;
    lit[b.sample[k]] = 1;
  }
  BlinnFit r;
  r.exponent = s;
  double sum = 0, tsum = 0;
  for (size_t i = 0; i < b.sample_count; ++i) {
    if (!lit[i] && t[3 * i] == 0 && t[3 * i + 1] == 0 && t[3 * i + 2] == 0) continue;
    ++r.counted;
    for (int c = 0; c < 3; ++c) {
      const double d = model[3 * i + size_t(c)] - t[3 * i + size_t(c)];
      sum += d * d;
      tsum += t[3 * i + size_t(c)] * t[3 * i + size_t(c)];
      if (std::abs(d) > r.max_abs) {
        r.max_abs = std::abs(d);
        r.worst_sample = i;
      }
    }
  }
  if (r.counted) {
    r.rms = std::sqrt(sum / double(3 * r.counted));
    r.target_rms = std::sqrt(tsum / double(3 * r.counted));
  }
  return r;
}

}  // namespace

HighlightBasis blinnHighlightBasis(const Scene& scene, const SampleSet& samples) {
  HighlightBasis b;
  b.sample_count = samples.size();
  // Shininess 0: the specular term is then att spot f s_cm s_cli · x^0 = the coefficient.
  const LightingState st = withSpecular(scene.state, SpecularModel::Blinn, 0);
  forEachLit(scene, st, samples, [&](size_t i, const ref::Plan<double>& plan, const ref::Lit<double>& lit) {
    for (const ref::LightPlan<double>& lp : plan.lights) {
      const ref::LightEval<double>& e = lit.light[size_t(lp.index)];
      const std::array<double, 3> coef{e.specular.x, e.specular.y, e.specular.z};
      if (coef[0] == 0 && coef[1] == 0 && coef[2] == 0) continue;
      b.sample.push_back(i);
      b.x.push_back(std::max(e.n_dot_h, 0.0));
      b.coef.push_back(coef);
    }
  });
  return b;
}

std::vector<double> specularHighlight(const Scene& scene, const SampleSet& samples, SpecularModel model,
                                      double exponent) {
  std::vector<double> out(3 * samples.size(), 0.0);
  const LightingState st = withSpecular(scene.state, model, exponent);
  forEachLit(scene, st, samples, [&](size_t i, const ref::Plan<double>& plan, const ref::Lit<double>& lit) {
    for (const ref::LightPlan<double>& lp : plan.lights) {
      const ref::LightEval<double>& e = lit.light[size_t(lp.index)];
      out[3 * i] += e.specular.x;
      out[3 * i + 1] += e.specular.y;
      out[3 * i + 2] += e.specular.z;
    }
  });
  return out;
}

BlinnFit blinnResidual(const HighlightBasis& basis, const std::vector<double>& target, double s) {
  if (target.size() != 3 * basis.sample_count) throw std::invalid_argument("fit-blinn: target size does not match the samples");
  return evaluateFit(basis, target, s);
}

BlinnFit fitBlinnExponent(const HighlightBasis& basis, const std::vector<double>& target) {
  if (target.size() != 3 * basis.sample_count) throw std::invalid_argument("fit-blinn: target size does not match the samples");
  if (basis.x.empty()) throw std::invalid_argument("fit-blinn: no sample has a specular highlight");
  auto S = [&](double s) { return evaluateFit(basis, target, s).rms; };
  // Scan: 16 steps per octave from kMinExponent to kMaxExponent (and 0 itself).
  std::vector<double> grid{0.0};
  for (double s = kMinExponent; s <= kMaxExponent * (1 + 1e-12); s *= std::exp2(1.0 / 16)) grid.push_back(s);
  size_t best = 0;
  double best_v = INFINITY;
  for (size_t k = 0; k < grid.size(); ++k) {
    const double v = S(grid[k]);
    if (v < best_v) {
      best_v = v;
      best = k;
    }
  }
  double a = grid[best == 0 ? 0 : best - 1], b = grid[std::min(best + 1, grid.size() - 1)];
  // Golden-section search on [a, b] (S is smooth and unimodal there).
  const double g = (std::sqrt(5.0) - 1) / 2;
  double c = b - g * (b - a), d = a + g * (b - a);
  double fc = S(c), fd = S(d);
  for (int it = 0; it < 200 && (b - a) > 1e-10 * std::max(1.0, b); ++it) {
    if (fc < fd) {
      b = d;
      d = c;
      fd = fc;
      c = b - g * (b - a);
      fc = S(c);
    } else {
      a = c;
      c = d;
      fc = fd;
      d = a + g * (b - a);
      fd = S(d);
    }
  }
  double s = (a + b) / 2;
  if (S(grid[best]) < S(s)) s = grid[best];
  BlinnFit r = evaluateFit(basis, target, s);
  r.at_bound = best == 0 || best + 1 == grid.size();
  return r;
}

PhongFitReport fitBlinnToPhong(const Scene& scene, const SampleSet& samples, double phong_exponent) {
  if (!(phong_exponent >= 0 && phong_exponent <= kGlMaxShininess))
    throw InputError("--phong", num(phong_exponent), "the Phong exponent must be in [0,128], as GL_SHININESS");
  PhongFitReport r;
  r.scene_name = scene.name;
  r.scene_path = scene.source_path;
  r.phong_exponent = phong_exponent;
  r.samples = samples.size();
  const HighlightBasis basis = blinnHighlightBasis(scene, samples);
  if (basis.x.empty())
    throw InputError(scene.source_path, "", "no sample of " + scene.name +
                                                " has a specular highlight (no specular light or material, or "
                                                "every light is behind the surface): nothing to fit");
  const std::vector<double> target = specularHighlight(scene, samples, SpecularModel::Phong, phong_exponent);
  r.fit = fitBlinnExponent(basis, target);
  r.same_exponent = blinnResidual(basis, target, phong_exponent);
  r.article = blinnResidual(basis, target, kArticleBlinn);
  return r;
}

std::string formatFitReport(const PhongFitReport& r, const SampleSet& samples) {
  std::ostringstream o;
  auto at = [&](const BlinnFit& f) {
    return "(" + std::to_string(samples.px[f.worst_sample]) + "," + std::to_string(samples.py[f.worst_sample]) + ")";
  };
  auto line = [&](const std::string& what, const BlinnFit& f) {
    o << "  " << what << ": RMS residual " << num(f.rms, 4) << " (" << num(100 * f.rms / f.target_rms, 3)
      << "% of the highlight's RMS), max |residual| " << num(f.max_abs, 4) << " at pixel " << at(f) << "\n";
  };
  o << "glparity fit-blinn: " << r.scene_name << " (" << r.scene_path << "), " << r.samples << " samples, "
    << r.fit.counted << " of them lit from the front\n";
  o << "target: the article's Phong highlight Σ att spot f (R ⊙ VP_e)^" << num(r.phong_exponent) << " s_cm s_cli\n";
  o << "model:  GL's Blinn highlight Σ att spot f (n ⊙ ĥ)^s s_cm s_cli (GL 2.1 §2.14.1), least squares over the samples (RGB)\n";
  o << "best Blinn exponent: s = " << num(r.fit.exponent, 6) << " (" << num(r.fit.exponent / r.phong_exponent, 4)
    << " × the Phong exponent)\n";
  line("fitted s = " + num(r.fit.exponent, 6), r.fit);
  line("Blinn with the same exponent " + num(r.phong_exponent), r.same_exponent);
  line("Blinn " + num(kArticleBlinn) + " (the article's partner of Phong 23)", r.article);
  if (r.fit.at_bound) o << "note: the minimum lies at the edge of the searched range [" << num(kMinExponent) << ", " << num(kMaxExponent) << "]\n";
  if (r.fit.exponent > kGlMaxShininess)
    o << "note: s > 128 is outside GL_SHININESS's range [0,128] (GL 2.1 §2.14.2): fixed-function GL cannot use it\n";
  if (r.phong_exponent > 0) {
    o << "verdict: Blinn needs a " << (r.fit.exponent > r.phong_exponent ? "HIGHER" : "LOWER")
      << " exponent than Phong to give the same highlight";
    if (r.phong_exponent == kArticlePhong)
      o << (r.fit.exponent > r.phong_exponent
                ? "; the article's claim (Phong 23 ≈ Blinn 6.94, because n·ĥ is smaller than R·V) is inverted: "
                  "n·ĥ = cos(α/2) ≥ cos α = R·V in the plane of incidence, so Blinn's lobe is wider and needs "
                  "about 4× the exponent"
                : "; this agrees with the article's direction (Phong 23 paired with the lower Blinn 6.94)");
    o << ".\n";
  }
  return o.str();
}

}  // namespace glp::teach
