// `glparity explain`'s default text: the equation in one line per term, each evaluator's
// value and its difference from the reference, and why the sample lies where it does.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "reference/samples.hpp"
#include "tools/teach/teach_common.hpp"
#include "tools/teach/teach_explain.hpp"

namespace glp::teach {

namespace {

std::string vec(const double* v, int n) {
  std::string s = "(";
  for (int k = 0; k < n; ++k) s += (k ? ", " : "") + num(v[k], 6);
  return s + ")";
}

std::string pad(std::string s, size_t w) {
  size_t cps = 0;
  for (unsigned char ch : s) cps += (ch & 0xC0) != 0x80;
  if (cps < w) s += std::string(w - cps, ' ');
  return s + " ";
}

/// The equation of one term, in the spec's symbols.
std::string equationOf(const TermId& t, const std::string& model) {
  const bool phong = model == "phong";
  const std::string i = t.light >= 0 ? std::to_string(t.light) : "i";
  switch (t.kind) {
    case TermKind::Emission: return "e_cm";
    case TermKind::SceneAmbient: return "a_cm a_cs";
    case TermKind::Ambient: return "att_" + i + " spot_" + i + " a_cm a_cl" + i;
    case TermKind::Diffuse: return "att_" + i + " spot_" + i + " (n ⊙ VP_" + i + ") d_cm d_cl" + i;
    case TermKind::Specular:
      return phong ? "att_" + i + " spot_" + i + " f_" + i + " (R_" + i + " ⊙ VP_e)^s_rm s_cm s_cl" + i +
                         " (the article's Phong)"
                   : "att_" + i + " spot_" + i + " f_" + i + " (n ⊙ ĥ_" + i + ")^s_rm s_cm s_cl" + i;
    case TermKind::Sum: return "clamp(e_cm + a_cm a_cs + Σ_i (ambient_i + diffuse_i + specular_i))";
  }
  return "";
}

}  // namespace

std::string samplePositionText(const Explanation& e) {
  const double off = e.sample_offset;
  std::ostringstream o;
  o << "the sample is the surface point under window (" << num(e.x + off) << ", " << num(e.y + off) << "): ";
  if (off == kSampleOffset)
    o << "each GL evaluator draws, per sample, a tiny flat-shaded triangle whose provoking vertex is the sample at "
         "(X+0.75, Y+0.75) and whose other corners lie at (X+0.75, Y+0.10) and (X+0.10, Y+0.75), so that the pixel "
         "centre (X+0.5, Y+0.5) lies strictly inside it and no other centre does; the pixel then holds the lighting "
         "of exactly that vertex, the point the reference lights too (a sample at the centre would put the vertex on "
         "the edges GL's rasterization rules decide; a scene's \"sample_at\": \"center\" samples there anyway)";
  else
    o << "the scene's \"sample_at\": \"center\" puts it on the pixel centre, where GL rasterizes";
  return o.str();
}

std::string formatShortExplanation(const Explanation& e) {
  std::ostringstream o;
  o << "glparity explain: " << e.scene_name << " (" << std::filesystem::path(e.scene_path).filename().string()
    << "), model " << e.model << ", pixel (" << e.x << "," << e.y << "), sample " << e.sample << ", "
    << (e.front_facing ? "front" : "back") << "-facing\n";
  o << "pixel (X,Y) in GL window coordinates, (0,0) the lower-left pixel; " << samplePositionText(e) << "\n";
  size_t w = 9;
  for (const EvaluatorAtPixel& ep : e.evaluators) w = std::max(w, ep.id.size());
  // The evaluators that rendered nothing here, once, not under every term.
  for (const EvaluatorAtPixel& ep : e.evaluators)
    if (ep.status != "rendered") o << pad(ep.id, w) << ep.status << ": " << ep.reason << "\n";
  for (size_t t = 0; t < e.terms.size(); ++t) {
    const bool sum = e.terms[t].kind == TermKind::Sum;
    const int nc = sum ? 4 : 3;
    const double tol = std::max({e.tolerance[t][0], e.tolerance[t][1], e.tolerance[t][2]});
    const std::string eq = equationOf(e.terms[t], e.model);
    o << (t || !o.str().empty() ? "\n" : "") << e.terms[t].label() << (eq.empty() ? "" : " = " + eq) << "\n";
    if (e.ambiguous[t]) o << "  (the sample is excluded here: " << exclusionReason(e.ambiguous[t]) << ")\n";
    o << "  " << pad("reference", w) << vec(e.reference[t].data(), nc) << "  tolerance " << num(tol, 3) << "\n";
    for (const EvaluatorAtPixel& ep : e.evaluators) {
      if (ep.status != "rendered") continue;
      o << "  " << pad(ep.id, w);
      const auto& val = ep.terms[t];
      double d = 0, over = 0;
      for (int c = 0; c < 3; ++c) {
        const double dc = std::abs(val[size_t(c)] - e.reference[t][size_t(c)]);
        d = std::isnan(dc) ? NAN : std::max(d, dc);
        if (e.tolerance[t][size_t(c)] > 0) over = std::max(over, dc / e.tolerance[t][size_t(c)]);
        else if (dc > 0) over = INFINITY;
      }
      o << vec(val.data(), nc) << "  Δ " << num(d, 3)
        << (std::isnan(d) ? "  NaN" : over <= 1 ? "  within tolerance" : "  OVER tolerance") << "\n";
    }
  }
  return o.str();
}

}  // namespace glp::teach
