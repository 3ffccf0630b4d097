// Text, JSON, plots and scene files of `glparity stability`.
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "core/shell_word.hpp"
#include "tools/stability/stability.hpp"

namespace glp::stability {

namespace fs = std::filesystem;

namespace {

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}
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
  j["command"] = "stability";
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

// ---- plots -----------------------------------------------------------------------------------------

namespace {

void writeText(const fs::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  if (!f) throw std::runtime_error("cannot write " + p.string());
  f << text;
  if (!f) throw std::runtime_error("writing " + p.string() + " failed");
}

std::string findOnPath(const std::string& exe) {
  const char* path = std::getenv("PATH");
  if (!path) return "";
  std::stringstream ss(path);
  std::string dir;
  while (std::getline(ss, dir, ':')) {
    if (dir.empty()) continue;
    const fs::path p = fs::path(dir) / exe;
    if (::access(p.c_str(), X_OK) == 0) return p.string();
  }
  return "";
}

/// Error plotted on a log axis: non-finite at 1e2 (the NaN/Inf band), below 1e-12 at 1e-12.
std::string yval(double e) {
  if (std::isnan(e) || std::isinf(e)) return "1e2";
  return fmt("%.6e", std::max(e, 1e-12));
}

/// sign(d)·(log10|d| + 9) for |d| >= 1e-9, 0 at 0: a symmetric log axis for signed distances.
double symlog(double d) {
  if (d == 0 || !std::isfinite(d)) return 0;
  const double m = std::max(std::log10(std::abs(d)) + 9, 0.0);
  return d > 0 ? m : -m;
}

struct Plot {
  std::string name, title, xlabel;
  bool xlog = true, xsym = false;
  // rows: x, bound, per-evaluator error
  std::vector<std::vector<std::string>> rows;
};

std::string gpScript(const Plot& p, const std::vector<std::string>& ids) {
  std::ostringstream g;
  g << "# " << p.title << "\n"
    << "set terminal pngcairo size 1100,650 enhanced font 'DejaVu Sans,10'\n"
    << "set output '" << p.name << ".png'\n"
    << "set title \"" << p.title << "\"\n"
    << "set xlabel \"" << p.xlabel << "\"\n"
    << "set ylabel '|error| of the focus term (max over channels)'\n"
    << "set logscale y\nset yrange [1e-13:1e3]\nset format y '10^{%L}'\n"
    << "set grid\nset key outside right top\n"
    << "set datafile missing 'NaN'\n"
    << "set arrow from graph 0, first 50 to graph 1, first 50 nohead dt 3 lc rgb 'red'\n"
    << "set label 'NaN / Inf' at graph 0.01, first 150 tc rgb 'red'\n";
  if (p.xsym) {
    g << "set xtics ('-1e-2' -7, '-1e-4' -5, '-1e-6' -3, '-1e-8' -1, '0' 0, '1e-8' 1, '1e-6' 3, '1e-4' 5, '1e-2' 7)\n"
      << "set arrow from 0, graph 0 to 0, graph 1 nohead dt 2 lc rgb 'gray'\n";
  } else if (p.xlog) {
    g << "set logscale x\nset format x '10^{%L}'\n";
  }
  g << "plot '" << p.name << ".dat' using 1:2 with lines lw 2 dt 2 lc rgb 'black' title 'bound max(B, Bwc)'";
  for (size_t k = 0; k < ids.size(); ++k)
    g << ", '' using 1:" << (k + 3) << " with linespoints pt " << (k % 12 + 1) << " title '" << ids[k] << "'";
  g << "\n";
  return g.str();
}

}  // namespace

std::vector<std::string> writePlots(const std::vector<CaseResult>& results, const std::string& dir) {
  std::vector<std::string> lines;
  if (results.empty()) return lines;
  const fs::path root(dir), pdir = root / "plots";
  std::error_code ec;
  fs::create_directories(pdir, ec);
  if (ec) throw std::runtime_error("cannot create " + pdir.string() + ": " + ec.message());
  std::vector<std::string> ids;
  for (const EvaluatorResult& e : results.front().evaluators) ids.push_back(e.id);
  auto find = [&](const std::string& name) -> const CaseResult* {
    for (const CaseResult& c : results)
      if (c.name == name) return &c;
    return nullptr;
  };
  auto errOf = [](const EvaluatorResult& e, size_t i) -> std::string {
    if (e.sample_verdict.size() <= i || e.verdict == Verdict::Skip || e.verdict == Verdict::Error ||
        e.verdict == Verdict::NotApplicable)
      return "NaN";
    return yval(e.sample_error[i]);
  };
  std::vector<Plot> plots;
  // Per-sample plots of one case against its axis.
  auto perSample = [&](const std::string& name, const std::string& pname, const std::string& title, const std::string& xl,
                       bool sym) {
    const CaseResult* c = find(name);
    if (!c) return;
    Plot p{pname, title, xl, !sym, sym, {}};
    std::vector<size_t> order(c->samples);
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    auto xof = [&](size_t i) { return sym ? symlog(c->notes[i].axis) : std::abs(c->notes[i].axis); };
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return xof(a) < xof(b); });
    for (size_t i : order) {
      if (c->sample_undefined[i]) continue;
      const double x = xof(i);
      if (!sym && !(x > 0)) continue;
      std::vector<std::string> row{fmt("%.9e", x), yval(c->sample_bound[i])};
      for (const EvaluatorResult& e : c->evaluators) row.push_back(errOf(e, i));
      p.rows.push_back(row);
    }
    plots.push_back(std::move(p));
  };
  // Error against shininess: the largest focus error of each exponent case.
  {
    Plot p{"error_vs_shininess", "Specular error against the shininess (largest over the samples of each case)",
           "shininess (0 drawn at 1e-4)", true, false, {}};
    const std::pair<const char*, double> sh[] = {
        {"shininess-0", 1e-4}, {"shininess-1e-3", 1e-3}, {"shininess-1", 1}, {"shininess-64", 64}, {"shininess-128", 128}};
    for (auto [name, x] : sh) {
      const CaseResult* c = find(name);
      if (!c) continue;
      double bmax = 0;
      for (size_t i = 0; i < c->samples; ++i)
        if (!c->sample_undefined[i]) bmax = std::max(bmax, c->sample_bound[i]);
      std::vector<std::string> row{fmt("%.9e", x), yval(bmax)};
      for (const EvaluatorResult& e : c->evaluators) {
        if (e.verdict == Verdict::Skip || e.verdict == Verdict::Error || e.verdict == Verdict::NotApplicable) {
          row.push_back("NaN");
          continue;
        }
        double m = 0;
        bool nf = false;
        for (size_t i = 0; i < e.sample_error.size(); ++i) {
          if (c->sample_undefined[i]) continue;
          if (std::isnan(e.sample_error[i])) nf = true;
          else m = std::max(m, e.sample_error[i]);
        }
        row.push_back(nf ? "1e2" : yval(m));
      }
      p.rows.push_back(row);
    }
    plots.push_back(std::move(p));
  }
  perSample("shininess-128", "error_vs_n_dot_h_shininess_128", "Shininess 128: specular error against n.h", "n.h", false);
  perSample("magnitude-position", "error_vs_position_magnitude", "Diffuse error against |V| (light at the eye, local viewer)",
            "|V|", false);
  perSample("magnitude-normal", "error_vs_normal_magnitude", "Diffuse error against |n| under GL_NORMALIZE", "|n|", false);
  perSample("vertex-at-light", "error_vs_light_distance", "Diffuse error against the distance to the light", "|P - V|", false);
  perSample("attenuation-k2d2-overflow", "error_vs_attenuation_distance",
            "Diffuse error against d with k2 = 1e-36 (d^2 overflows float above 1.8e19)", "d", false);
  perSample("spot-exponent-128-cone-edge", "error_vs_cutoff_distance",
            "Spot exponent 128, cutoff 10: diffuse error against cos - cos(cutoff)", "cos - cos(cutoff) (symmetric log)", true);
  perSample("step-n-dot-vp", "error_vs_n_dot_vp", "Specular error against n.VP (the switch f_i)", "n.VP (symmetric log)", true);
  // Cases with one light per magnitude: one point per light (its focus term's largest error).
  auto perLight = [&](const std::string& name, const std::string& pname, const std::string& title, const std::string& xl) {
    const CaseResult* c = find(name);
    if (!c || c->per_light_index.empty()) return;
    Plot p{pname, title, xl, true, false, {}};
    std::vector<size_t> order(c->per_light_axis.size());
    for (size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return c->per_light_axis[a] < c->per_light_axis[b]; });
    for (size_t k : order) {
      const int t = c->per_light_index[k];
      if (t < 0 || !(c->per_light_axis[k] > 0)) continue;
      std::vector<std::string> row{fmt("%.9e", c->per_light_axis[k]), yval(c->term_bound_max[size_t(t)])};
      for (const EvaluatorResult& e : c->evaluators) {
        if (size_t(t) >= e.terms.size()) {
          row.push_back("NaN");
          continue;
        }
        const auto& term = e.terms[size_t(t)];
        row.push_back(term.nan || term.inf ? "1e2" : yval(term.max_abs_error));
      }
      p.rows.push_back(row);
    }
    plots.push_back(std::move(p));
  };
  perLight("magnitude-light-direction", "error_vs_light_direction_magnitude",
           "Diffuse error against |P| of a directional light (one light per magnitude)", "|P.xyz|");
  perLight("magnitude-light-position", "error_vs_light_position_distance",
           "Diffuse error against the distance of a positional light (one light per distance)", "|P - V|");

  std::vector<std::string> written;
  for (const Plot& p : plots) {
    std::string dat = "# x\tbound";
    for (const auto& id : ids) dat += "\t" + id;
    dat += "\n";
    for (const auto& r : p.rows) {
      for (size_t k = 0; k < r.size(); ++k) dat += (k ? "\t" : "") + r[k];
      dat += "\n";
    }
    writeText(pdir / (p.name + ".dat"), dat);
    writeText(pdir / (p.name + ".gp"), gpScript(p, ids));
    written.push_back(p.name);
  }
  // Per-case sample tables.
  for (const CaseResult& c : results) {
    std::ostringstream t;
    t << "# " << c.name << ": " << c.description << "\n# axis: " << c.axis << "\n";
    t << "sample\tlabel\taxis\tundefined\tref_r\tref_g\tref_b\tref_a\tkappa\tbound\tbound_wc";
    for (const auto& e : c.evaluators) t << "\t" << e.id << ":verdict\t" << e.id << ":error";
    t << "\n";
    for (size_t i = 0; i < c.samples; ++i) {
      t << i << "\t" << c.notes[i].label << "\t" << fmt("%.9g", c.notes[i].axis) << "\t" << int(c.sample_undefined[i]);
      for (double v : c.sample_ref[i]) t << "\t" << fmt("%.9g", v);
      t << "\t" << fmt("%.3g", c.sample_kappa[i]) << "\t" << fmt("%.3g", c.sample_bound[i]) << "\t"
        << fmt("%.3g", c.sample_bound_wc[i]);
      for (const auto& e : c.evaluators) {
        if (i < e.sample_verdict.size())
          t << "\t" << verdictName(e.sample_verdict[i]) << "\t" << fmt("%.3g", e.sample_error[i]);
        else
          t << "\t" << verdictName(e.verdict) << "\t-";
      }
      t << "\n";
    }
    writeText(root / (c.name + ".tsv"), t.str());
  }

  const std::string gnuplot = findOnPath("gnuplot");
  if (gnuplot.empty()) {
    lines.push_back("plots: wrote " + std::to_string(written.size()) + " .dat/.gp pairs to " + pdir.string() +
                    "; gnuplot is not installed, so no PNGs (Debian: apt-get install gnuplot-nox, then "
                    "cd " + pdir.string() + " && gnuplot *.gp)");
    return lines;
  }
  for (const std::string& name : written) {
    const std::string cmd = "cd " + shellWord(pdir.string()) + " && " + shellWord(gnuplot) + " " +
                            shellWord(name + ".gp") + " > " + shellWord(name + ".log") + " 2>&1";
    const int rc = std::system(cmd.c_str());
    std::error_code e2;
    const bool png = fs::is_regular_file(pdir / (name + ".png"), e2) && fs::file_size(pdir / (name + ".png"), e2) > 0;
    if (rc == 0 && png) {
      lines.push_back("plot: " + (pdir / (name + ".png")).string());
      fs::remove(pdir / (name + ".log"), e2);
    } else {
      lines.push_back("plot: gnuplot failed on " + (pdir / (name + ".gp")).string() + " (see " +
                      (pdir / (name + ".log")).string() + "); the .dat file is there");
    }
  }
  return lines;
}

// ---- scene files -------------------------------------------------------------------------------------

namespace {

/// A JSON object with one line per field; arrays of arrays or objects get one line per
/// element; everything below that is written compactly.
std::string compactPretty(const nlohmann::json& j) {
  std::string out = "{\n";
  size_t k = 0;
  for (auto it = j.begin(); it != j.end(); ++it, ++k) {
    out += "  " + nlohmann::json(it.key()).dump() + ": ";
    const nlohmann::json& v = it.value();
    const bool nested = v.is_array() && !v.empty() && (v[0].is_array() || v[0].is_object());
    if (nested) {
      out += "[\n";
      for (size_t e = 0; e < v.size(); ++e) out += "    " + v[e].dump() + (e + 1 < v.size() ? ",\n" : "\n");
      out += "  ]";
    } else {
      out += v.dump();
    }
    out += k + 1 < j.size() ? ",\n" : "\n";
  }
  return out + "}\n";
}

}  // namespace

std::pair<std::string, std::string> sceneFiles(const Case& c, const std::string& mesh_path) {
  using nlohmann::json;
  if (!c.replayable) throw std::invalid_argument("case " + c.name + " is not replayable: " + c.not_replayable_reason);
  auto num = [](double v) {
    if (!std::isfinite(v)) throw std::invalid_argument("non-finite value in a replayable case");
    return v;
  };
  auto v3 = [&](const dvec3& v) { return json::array({num(v.x), num(v.y), num(v.z)}); };
  auto v4 = [&](const dvec4& v) { return json::array({num(v.x), num(v.y), num(v.z), num(v.w)}); };
  auto m4 = [&](const dmat4& m) {
    json a = json::array();
    for (int col = 0; col < 4; ++col)
      for (int r = 0; r < 4; ++r) a.push_back(num(m[col][r]));
    return a;
  };
  const LightingState& s = c.scene.state;
  json j;
  j["description"] = "glparity stability catalogue (" + c.group + "): " + c.description +
                     ". Generated by `glparity stability --write-scenes`; the mesh holds one tiny triangle per "
                     "hand-placed sample.";
  j["mesh"] = {{"type", "file"}, {"path", mesh_path}};
  j["image"] = {{"width", c.scene.width}, {"height", c.scene.height}};
  j["camera"] = {{"modelview", m4(c.scene.eyeFromObject)}, {"projection", m4(c.scene.clipFromEye)}};
  j["light_modelview"] = m4(s.eyeFromLight);
  json lights = json::array();
  for (int i = 0; i < kMaxLights; ++i) {
    const Light& L = s.lights[size_t(i)];
    if (!L.enabled) continue;
    lights.push_back({{"index", i},
                      {"ambient", v4(L.ambient)},
                      {"diffuse", v4(L.diffuse)},
                      {"specular", v4(L.specular)},
                      {"position", v4(L.position)},
                      {"spot_direction", v3(L.spot_direction)},
                      {"spot_exponent", num(L.spot_exponent)},
                      {"spot_cutoff", num(L.spot_cutoff)},
                      {"constant_attenuation", num(L.constant_attenuation)},
                      {"linear_attenuation", num(L.linear_attenuation)},
                      {"quadratic_attenuation", num(L.quadratic_attenuation)}});
  }
  j["lights"] = lights;
  auto mat = [&](const Material& m) {
    return json{{"ambient", v4(m.ambient)},
                {"diffuse", v4(m.diffuse)},
                {"specular", v4(m.specular)},
                {"emission", v4(m.emission)},
                {"shininess", num(m.shininess)}};
  };
  j["front_material"] = mat(s.front);
  j["back_material"] = mat(s.back);
  j["light_model"] = {{"ambient", v4(s.model.ambient)},
                      {"local_viewer", s.model.local_viewer},
                      {"two_side", s.model.two_side},
                      {"separate_specular", s.model.separate_specular}};
  if (s.color_material.enabled) {
    const char* face = s.color_material.face == Face::Front ? "front" : s.color_material.face == Face::Back ? "back" : "front_and_back";
    const char* mode = "ambient_and_diffuse";
    switch (s.color_material.mode) {
      case ColorMaterialMode::Ambient: mode = "ambient"; break;
      case ColorMaterialMode::Diffuse: mode = "diffuse"; break;
      case ColorMaterialMode::Specular: mode = "specular"; break;
      case ColorMaterialMode::Emission: mode = "emission"; break;
      case ColorMaterialMode::AmbientAndDiffuse: break;
    }
    j["color_material"] = {{"enabled", true}, {"face", face}, {"mode", mode}};
  }
  j["normalize"] = s.normalize;
  j["rescale_normal"] = s.rescale_normal;
  j["clamp_color"] = s.clamp_color;
  j["specular_model"] = s.specular_model == SpecularModel::Phong ? "phong" : "blinn";

  // The mesh: per sample a triangle around its window point, all corners at its depth.
  const dmat4& M = c.scene.eyeFromObject;
  const dmat4& P = c.scene.clipFromEye;
  const dmat4 Minv = glm::inverse(M);
  const double W = c.scene.width, H = c.scene.height;
  json pos = json::array(), nrm = json::array(), col = json::array(), cells = json::array();
  const SampleSet& S = c.samples;
  auto f9 = [](double v) { return double(float(v)); };
  for (size_t i = 0; i < S.size(); ++i) {
    const dvec3 obj(S.pos_obj[0][i], S.pos_obj[1][i], S.pos_obj[2][i]);
    const double z = (M * dvec4(obj, 1.0)).z;
    const double wx = S.px[i] + double(kSampleOffset), wy = S.py[i] + double(kSampleOffset);
    auto eyeAt = [&](double x, double y) {
      const double ex = ((2 * x / W - 1) - P[3][0]) / P[0][0];
      const double ey = ((2 * y / H - 1) - P[3][1]) / P[1][1];
      return dvec3(Minv * dvec4(ex, ey, z, 1.0));
    };
    dvec3 corners[3] = {eyeAt(wx - 0.2, wy - 0.2), eyeAt(wx + 0.2, wy - 0.2), eyeAt(wx, wy + 0.2)};
    if (!S.front_facing[i]) std::swap(corners[1], corners[2]);
    const size_t base = i * 3;
    for (const dvec3& q : corners) {
      pos.push_back(json::array({num(f9(q.x)), num(f9(q.y)), num(f9(q.z))}));
      nrm.push_back(json::array({num(S.nrm_obj[0][i]), num(S.nrm_obj[1][i]), num(S.nrm_obj[2][i])}));
      col.push_back(json::array({num(S.color[0][i]), num(S.color[1][i]), num(S.color[2][i]), num(S.color[3][i])}));
    }
    cells.push_back(json::array({base, base + 1, base + 2}));
  }
  json mesh;
  mesh["positions"] = pos;
  mesh["cells"] = cells;
  mesh["normals"] = nrm;
  mesh["colors"] = col;
  // Numbers print as the shortest decimal that reads back as the same double (the float
  // GL receives); one line per field, one line per light / mesh element.
  return {compactPretty(j), compactPretty(mesh)};
}

}  // namespace glp::stability
