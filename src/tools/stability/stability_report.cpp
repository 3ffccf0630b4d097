// Text and JSON of `glparity stability`; the plots and tables are stability_plots.cpp,
// the scene files stability_scene_files.cpp.
#include <cmath>
#include <sstream>

#include "tools/stability/stability.hpp"
#include "tools/stability/stability_report_detail.hpp"

namespace glp::stability {

using namespace detail;

namespace {

std::string g3(double v) { return std::isfinite(v) ? fmt("%.2e", v) : (std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf")); }

std::string shortVerdict(Verdict v) {
  switch (v) {
    case Verdict::Ok: return "ok";
    case Verdict::IllConditioned: return "ill";
    case Verdict::Unstable: return "UNST";
    case Verdict::NonFinite: return "NaN!";
    case Verdict::Deviation: return "DEV";
    case Verdict::Undefined: return "undef";
    case Verdict::Skip: return "skip";
    case Verdict::NotApplicable: return "n/a";
    case Verdict::Error: return "ERR";
  }
  return "?";
}

std::string pad(std::string s, size_t w) {
  if (s.size() < w) s.append(w - s.size(), ' ');
  return s;
}

/// JSON number or null (listed in `nonfinite` under `key`).
void put(nlohmann::json& j, const std::string& key, double v) {
  if (std::isfinite(v)) {
    j[key] = v;
  } else {
    j[key] = nullptr;
    j["nonfinite"].push_back(key);
  }
}

}  // namespace

// ---- text ----------------------------------------------------------------------------------------

std::string formatText(const std::vector<CaseResult>& results, const std::vector<RobustPair>& robust) {
  std::ostringstream os;
  const size_t ne = results.empty() ? 0 : results.front().evaluators.size();
  os << "glparity stability: " << results.size() << " cases x " << ne << " evaluators\n\n";
  os << "Bound B a correct float implementation needs, per sample, term and channel (u = 2^-24):\n"
        "  B = max(16 D1, D16, 4 DF, 32u|ref|) + pow + floor, kappa = D1 / (2u |ref|), where D1 / D16 = the largest\n"
        "  change of the double reference when every float input moves by 1 / 16 ULPs (12 random-sign trials),\n"
        "  DF = the reference with float rounding but double range (no overflow/flush) at inputs 1 ULP away,\n"
        "  pow = GLSL/llvmpipe pow precision,\n"
        "  floor = 4 FLT_MIN.  Bwc = 256u|ref| + pow + floor (a well-conditioned input).\n"
        "Verdicts: ok |err| <= Bwc; ill = ill-conditioned, Bwc < |err| <= B (or on a step, either side);\n"
        "  UNST = unstable, |err| > max(B, Bwc); NaN! = non-finite where float(ref) is finite; DEV = a spec rule\n"
        "  broken (x^0 = 1, 0^0 = 1; colours clamped only after lighting); undef = GL leaves it unspecified\n"
        "  (reported, not judged); skip = evaluator unavailable; ERR = the render failed.\n\n";
  os << "Evaluators:\n";
  if (!results.empty())
    for (size_t k = 0; k < ne; ++k) os << "  [" << (k + 1) << "] " << results.front().evaluators[k].id << "\n";
  os << "\n";
  os << pad("case", 31) << pad("d vs ld", 9) << pad("kappa", 9) << pad("B/|ref|", 9) << "|";
  for (size_t k = 0; k < ne; ++k) os << " " << pad(std::to_string(k + 1), 5);
  os << "\n";
  os << std::string(31 + 27 + 1 + 6 * ne, '-') << "\n";
  std::string group;
  for (const CaseResult& c : results) {
    if (c.group != group) {
      group = c.group;
      os << "[" << group << "]\n";
    }
    os << pad(c.name, 31) << pad(g3(c.reference.max_rel_diff), 9) << pad(g3(c.kappa_max), 9)
       << pad(g3(c.bound_max_rel), 9) << "|";
    for (const EvaluatorResult& e : c.evaluators) {
      std::string v = shortVerdict(e.verdict);
      if (e.verdict != Verdict::Undefined && e.counts[size_t(Verdict::Undefined)] > 0) v += "*";
      os << " " << pad(v, 5);
    }
    os << "\n";
  }
  os << "(* = the case also has values GL leaves unspecified; what each evaluator produced there is in the details)\n\n";

  os << "Details (evaluators that are not ok everywhere):\n";
  for (const CaseResult& c : results) {
    os << "\n" << c.name << ": " << c.description << "\n";
    for (const std::string& t : c.notes_text) os << "  note: " << t << "\n";
    os << "  reference: double vs long double max rel " << g3(c.reference.max_rel_diff) << " over "
       << c.reference.compared << " values";
    if (c.reference.undefined) os << ", " << c.reference.undefined << " unspecified";
    if (c.reference.step_flips) os << ", " << c.reference.step_flips << " samples on a step excluded";
    if (c.reference.limited)
      os << ", " << c.reference.limited << " values of reference-limited samples (max rel "
         << g3(c.reference.max_rel_diff_limited) << ")";
    os << ", |d - ld| / bound max " << g3(c.reference.max_diff_over_bound);
    os << "; kappa max " << g3(c.kappa_max) << ", B max " << g3(c.bound_max_abs) << " (" << g3(c.bound_max_rel)
       << " relative)";
    if (!c.scene_file.empty()) os << "; scene " << c.scene_file;
    os << "\n";
    for (const EvaluatorResult& e : c.evaluators) {
      const bool undef_vals = e.counts[size_t(Verdict::Undefined)] > 0;
      if (e.verdict == Verdict::Ok && !undef_vals) continue;
      os << "  " << pad(e.id, 32) << " " << pad(verdictName(e.verdict), 16);
      if (e.verdict == Verdict::Skip || e.verdict == Verdict::NotApplicable || e.verdict == Verdict::Error) {
        os << e.reason.substr(0, 160) << "\n";
        continue;
      }
      os << "max |err| " << g3(e.max_abs_error) << ", err/B " << g3(e.max_error_over_bound);
      if (e.nan || e.inf) os << ", NaN " << e.nan << " Inf " << e.inf;
      if (undef_vals)
        os << "; where unspecified: " << e.undefined_nan << " NaN, " << e.undefined_inf << " Inf, " << e.undefined_finite
           << " finite";
      os << "\n";
      for (const std::string& d : e.deviations) os << "      deviation: " << d << "\n";
      for (const std::string& d : e.deviation_names) os << "      known deviation: " << d << "\n";
      std::string worst_terms;
      for (const auto& t : e.terms)
        if (t.verdict != Verdict::Ok && t.verdict != Verdict::Undefined)
          worst_terms += (worst_terms.empty() ? "" : ", ") + t.label + " " + verdictName(t.verdict);
      if (!worst_terms.empty()) os << "      terms: " << worst_terms << "\n";
    }
  }

  if (!robust.empty()) {
    os << "\nRobust GLSL variant (scaled norms, guarded normalize and pow) against the plain one:\n";
    for (const RobustPair& p : robust) {
      os << "  " << p.robust << " vs " << p.plain << ":\n";
      auto list = [&](const char* what, const std::vector<std::string>& v) {
        os << "    " << what << " (" << v.size() << "):";
        for (const auto& s : v) os << " " << s;
        os << "\n";
      };
      list("repaired", p.repaired);
      list("regressed", p.regressed);
      list("bad in both", p.both_bad);
      if (p.plain_frame_ms >= 0)
        os << "    cost per frame: plain " << fmt("%.3f", p.plain_frame_ms) << " ms, robust "
           << fmt("%.3f", p.robust_frame_ms) << " ms ("
           << (p.plain_frame_ms > 0 ? fmt("%+.0f%%", 100 * (p.robust_frame_ms / p.plain_frame_ms - 1)) : "n/a")
           << "); " << p.cost_note << "\n";
      else if (!p.cost_note.empty())
        os << "    cost: " << p.cost_note << "\n";
    }
  }
  return os.str();
}

// ---- JSON ----------------------------------------------------------------------------------------

nlohmann::json toJson(const std::vector<CaseResult>& results, const std::vector<RobustPair>& robust) {
  using nlohmann::json;
  json j;
  j["kind"] = "stability";
  j["model"] = {
      {"unit_roundoff", constants::kUnit},
      {"backward_ulps", constants::kBackwardUlps},
      {"float_trial_factor", constants::kFloatTrialFactor},
      {"min_relative_u", constants::kMinRelative},
      {"well_conditioned_u", constants::kWellConditioned},
      {"floor_ulps", constants::kFloorUlps},
      {"trials", constants::kTrials},
      {"bound", "B = max(K*D1, DK, 4*DF, 32u|ref|) + pow + floor; Bwc = 256u|ref| + pow + floor"},
  };
  j["cases"] = json::array();
  for (const CaseResult& c : results) {
    json jc;
    jc["name"] = c.name;
    jc["group"] = c.group;
    jc["description"] = c.description;
    jc["axis"] = c.axis;
    jc["axis_log"] = c.axis_log;
    jc["scene_file"] = c.scene_file.empty() ? json(nullptr) : json(c.scene_file);
    jc["samples"] = c.samples;
    jc["terms"] = c.terms;
    jc["notes"] = c.notes_text;
    json rf;
    put(rf, "max_rel_diff_double_vs_long_double", c.reference.max_rel_diff);
    rf["compared"] = c.reference.compared;
    rf["reference_limited_values"] = c.reference.limited;
    put(rf, "max_rel_diff_reference_limited", c.reference.max_rel_diff_limited);
    put(rf, "max_diff_over_bound", c.reference.max_diff_over_bound);
    rf["undefined"] = c.reference.undefined;
    rf["step_flips"] = c.reference.step_flips;
    rf["worst"] = c.reference.worst;
    jc["reference"] = rf;
    json cd;
    put(cd, "kappa_max", c.kappa_max);
    put(cd, "bound_max_abs", c.bound_max_abs);
    put(cd, "bound_max_rel", c.bound_max_rel);
    jc["conditioning"] = cd;
    jc["analysis_ms"] = c.analysis_ms;
    json ss = json::array();
    for (size_t i = 0; i < c.samples; ++i) {
      json s;
      put(s, "axis", c.notes[i].axis);
      s["label"] = c.notes[i].label;
      s["undefined"] = c.sample_undefined[i] != 0;
      if (!c.notes[i].undefined_reason.empty()) s["undefined_reason"] = c.notes[i].undefined_reason;
      json refv = json::array();
      for (double v : c.sample_ref[i]) refv.push_back(std::isfinite(v) ? json(v) : json(nullptr));
      s["reference"] = refv;
      put(s, "kappa", c.sample_kappa[i]);
      put(s, "bound", c.sample_bound[i]);
      put(s, "bound_well_conditioned", c.sample_bound_wc[i]);
      ss.push_back(s);
    }
    jc["sample_table"] = ss;
    json evs = json::array();
    for (const EvaluatorResult& e : c.evaluators) {
      json je;
      je["id"] = e.id;
      je["verdict"] = verdictName(e.verdict);
      if (!e.reason.empty()) je["reason"] = e.reason;
      je["renderer"] = e.renderer;
      put(je, "max_abs_error", e.max_abs_error);
      put(je, "max_error_over_bound", e.max_error_over_bound);
      je["nan"] = e.nan;
      je["inf"] = e.inf;
      je["undefined_produced"] = {{"nan", e.undefined_nan}, {"inf", e.undefined_inf}, {"finite", e.undefined_finite}};
      json counts;
      for (Verdict v : {Verdict::Ok, Verdict::IllConditioned, Verdict::Unstable, Verdict::NonFinite, Verdict::Deviation,
                        Verdict::Undefined})
        counts[verdictName(v)] = e.counts[size_t(v)];
      je["counts"] = counts;
      je["deviations"] = e.deviations;
      je["deviation_names"] = e.deviation_names;
      je["setup_ms"] = e.setup_ms;
      je["render_ms"] = e.render_ms;
      json terms = json::array();
      for (const auto& t : e.terms) {
        json jt;
        jt["label"] = t.label;
        jt["verdict"] = verdictName(t.verdict);
        put(jt, "max_abs_error", t.max_abs_error);
        put(jt, "max_error_over_bound", t.max_error_over_bound);
        jt["nan"] = t.nan;
        jt["inf"] = t.inf;
        terms.push_back(jt);
      }
      je["terms"] = terms;
      json per = json::array();
      for (size_t i = 0; i < e.sample_verdict.size(); ++i) {
        json s;
        s["verdict"] = verdictName(e.sample_verdict[i]);
        put(s, "error", e.sample_error[i]);
        json val = json::array();
        for (float v : e.sample_value[i]) val.push_back(std::isfinite(v) ? json(double(v)) : json(nullptr));
        s["value"] = val;
        per.push_back(s);
      }
      je["samples"] = per;
      evs.push_back(je);
    }
    jc["evaluators"] = evs;
    j["cases"].push_back(jc);
  }
  json jr = json::array();
  for (const RobustPair& p : robust) {
    json x;
    x["plain"] = p.plain;
    x["robust"] = p.robust;
    x["repaired"] = p.repaired;
    x["regressed"] = p.regressed;
    x["bad_in_both"] = p.both_bad;
    if (p.plain_frame_ms >= 0) {
      x["plain_frame_ms"] = p.plain_frame_ms;
      x["robust_frame_ms"] = p.robust_frame_ms;
    }
    x["frame_samples"] = p.frame_samples;
    x["cost_note"] = p.cost_note;
    jr.push_back(x);
  }
  j["robust"] = jr;
  // Verdict matrix for quick consumption: case -> evaluator -> verdict.
  json m;
  for (const CaseResult& c : results)
    for (const EvaluatorResult& e : c.evaluators) m[c.name][e.id] = verdictName(e.verdict);
  j["verdicts"] = m;
  return j;
}

}  // namespace glp::stability
