// The plots (gnuplot scripts and data, rendered when gnuplot is on PATH) and the
// per-case tables of `glparity stability`.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/shell_word.hpp"
#include "tools/stability/stability.hpp"
#include "tools/stability/stability_report_detail.hpp"

namespace glp::stability {

namespace fs = std::filesystem;
using namespace detail;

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

}  // namespace glp::stability
