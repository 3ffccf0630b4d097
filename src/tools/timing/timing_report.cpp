// `glparity timing`: the text table, CSV, JSON and gnuplot plots (see timing.hpp).
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "core/format.hpp"
#include "tools/timing/timing.hpp"

extern char** environ;

namespace glp::timing {

namespace {

std::string fmt(const char* f, double v) { return fmt::formatted(v, f); }
/// Milliseconds with 3 significant digits ("-" for 0 when `dash`).
std::string ms(double v, bool dash = true) {
  if (dash && v == 0) return "-";
  if (v >= 1000) return fmt("%.0f", v);
  return fmt("%.3g", v);
}
std::string err(double v) {
  if (std::isinf(v)) return "inf";
  if (std::isnan(v)) return "nan";
  if (v == 0) return "0";
  return fmt("%.2e", v);
}
std::string rate(double samples_per_s) {
  if (samples_per_s <= 0) return "-";
  return fmt("%.3g", samples_per_s * 1e-6);
}
std::string pad(const std::string& s, size_t w) {
  // UTF-8 aware enough for the ASCII we print.
  return s.size() >= w ? s + " " : s + std::string(w - s.size(), ' ');
}

std::string caseHeader(const CaseTiming& c, const TimingReport& r) {
  std::ostringstream o;
  o << "timing: " << c.scene << " (" << c.scene_path << "), " << c.width << "x" << c.height << ", " << c.samples
    << " samples; per frame = median of " << r.options.repeats << " frames after " << r.options.warmup
    << " warm-up, every pass drawn and read back in the same context (setup and the first frame apart)\n";
  return o.str();
}

std::string machineLine(const Machine& m) {
  std::ostringstream o;
  o << "machine: " << (m.cpu.empty() ? "unknown CPU" : m.cpu) << ", " << m.hardware_threads << " hardware threads, "
    << m.kernel << ", reference kernel " << m.kernel_isa;
  if (!m.gl_renderer.empty()) o << ", GL " << m.gl_renderer << ", Mesa shader cache " << m.shader_cache;
  o << "; 1-minute system load " << fmt("%.2f", m.load_start) << " at the start, " << fmt("%.2f", m.load_end) << " at the end\n";
  return o.str();
}

void timeTable(std::ostringstream& o, const std::vector<const VariantResult*>& rows, bool mesh) {
  o << pad("variant", mesh ? 40 : 30);
  if (mesh) o << pad("triangles", 10) << pad("pixels", 8);
  o << pad("status", 7) << pad("setup", 8) << pad("compile", 8) << pad("1st frame", 10) << pad("frame", 9)
    << pad("draw", 9) << pad("readback", 9) << pad("Msamples/s", 11) << pad("sum max", 10) << pad("sum rms", 10)
    << pad("parity", 7) << (mesh ? "" : "front") << "\n";
  for (const VariantResult* v : rows) {
    o << pad(v->variant, mesh ? 40 : 30);
    if (mesh) o << pad(std::to_string(v->triangles), 10) << pad(std::to_string(v->samples), 8);
    o << pad(v->status, 7);
    if (v->status != "ok") {
      std::string why = v->reason;
      if (why.find('\n') != std::string::npos) why = why.substr(0, why.find('\n')) + " ...";
      o << why << "\n";
      continue;
    }
    const TermError* s = v->sum();
    o << pad(ms(v->setup_ms), 8) << pad(ms(v->compile_ms), 8) << pad(ms(v->first_frame_ms), 10)
      << pad(ms(v->frame_ms, false), 9) << pad(ms(v->draw_ms), 9) << pad(ms(v->readback_ms), 9)
      << pad(rate(v->samples_per_s), 11) << pad(s ? err(s->max_abs) : "-", 10) << pad(s ? err(s->rms) : "-", 10)
      << pad(v->parity.empty() ? "-" : v->parity, 7) << (v->pareto ? "*" : "") << "\n";
  }
}

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}
std::string num(double v) { return fmt::formatted(v, "%.9g"); }

nlohmann::json jnum(double v, const std::string& key, nlohmann::json& nonfinite) {
  if (std::isfinite(v)) return v;
  nonfinite.push_back(key);
  return nullptr;
}

/// gnuplot single-quoted string.
std::string gq(const std::string& s) {
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("''") : std::string(1, ch);
  return q + "'";
}
/// Text safe inside a gnuplot double-quoted datablock field.
std::string gtext(std::string s) {
  for (char& ch : s)
    if (ch == '"' || ch == '\\' || ch == '\n') ch = ' ';
  return s;
}

/// Two lines (gnuplot's \n inside a double-quoted string).
std::string plotTitle(const CaseTiming& c, const Machine& m, const std::string& what) {
  const std::string first = what + ": " + c.scene + ", " + std::to_string(c.width) + "x" +
                            std::to_string(c.height) + ", " + std::to_string(c.samples) + " samples";
  std::string second = (m.cpu.empty() ? "" : m.cpu + ", ") + std::to_string(m.hardware_threads) +
                       " hardware threads, 1-minute system load " + fmt("%.1f", m.load_start) + " at the start, " +
                       fmt("%.1f", m.load_end) + " at the end";
  if (!m.gl_renderer.empty()) second += "; " + m.gl_renderer;
  return gtext(first) + "\\n" + gtext(second);
}

const char* groupColor(const std::string& group) {
  if (group == "reference") return "#2ca02c";
  if (group == "fixed-function") return "#1f77b4";
  if (group == "glsl") return "#ff7f0e";
  if (group == "glsl-uber") return "#9467bd";
  return "#7f7f7f";
}

}  // namespace

std::string formatTimingText(const TimingReport& r) {
  std::ostringstream o;
  o << machineLine(r.machine);
  for (const CaseTiming& c : r.cases) {
    o << "\n" << caseHeader(c, r);
    o << "times in ms; error = the Sum's max |value - reference| and RMS against the double reference over the "
         "counted samples; front = on the error/time Pareto front\n";
    std::vector<const VariantResult*> scene, sizes, mesh;
    for (const VariantResult& v : c.variants) {
      if (v.section == "scene") scene.push_back(&v);
      if (v.section == "size") sizes.push_back(&v);
      if (v.section == "mesh") mesh.push_back(&v);
    }
    timeTable(o, scene, false);

    // Per-term errors of the scene's variants.
    std::vector<std::string> terms;
    for (const VariantResult* v : scene)
      for (const TermError& e : v->terms)
        if (std::find(terms.begin(), terms.end(), e.term) == terms.end()) terms.push_back(e.term);
    if (!terms.empty()) {
      o << "\nper-term error against the double reference, max |err| / RMS:\n" << pad("variant", 30);
      for (const std::string& t : terms) o << pad(t, 22);
      o << "\n";
      for (const VariantResult* v : scene) {
        if (v->status != "ok") continue;
        o << pad(v->variant, 30);
        for (const std::string& t : terms) {
          const TermError* e = nullptr;
          for (const TermError& x : v->terms)
            if (x.term == t) e = &x;
          o << pad(e ? err(e->max_abs) + " / " + err(e->rms) : "-", 22);
        }
        o << "\n";
      }
    }

    if (!sizes.empty()) {
      std::vector<int> ns;
      std::vector<std::string> evals;
      std::map<std::pair<std::string, int>, const VariantResult*> at;
      for (const VariantResult* v : sizes) {
        if (std::find(ns.begin(), ns.end(), v->width) == ns.end()) ns.push_back(v->width);
        if (std::find(evals.begin(), evals.end(), v->variant) == evals.end()) evals.push_back(v->variant);
        at[{v->variant, v->width}] = v;
      }
      o << "\nimage sizes: per-frame ms (Msamples/s)\n" << pad("variant", 30);
      for (int n : ns) o << pad(std::to_string(n) + "^2", 17);
      o << "\n" << pad("samples", 30);
      for (int n : ns) {
        size_t samples = 0;
        for (const VariantResult* v : sizes)
          if (v->width == n) samples = v->samples;
        o << pad(std::to_string(samples), 17);
      }
      o << "\n";
      for (const std::string& e : evals) {
        o << pad(e, 30);
        for (int n : ns) {
          auto it = at.find({e, n});
          if (it == at.end()) {
            o << pad("-", 17);
          } else if (it->second->status != "ok") {
            o << pad(it->second->status, 17);
          } else {
            o << pad(ms(it->second->frame_ms, false) + " (" + rate(it->second->samples_per_s) + ")", 17);
          }
        }
        o << "\n";
      }
    }
    if (!mesh.empty()) {
      o << "\nmesh mode on a sphere fitted to the mesh, by tessellation level; error of the Sum against the "
           "per-pixel reference (per-vertex evaluators: their Gouraud interpolation error):\n";
      timeTable(o, mesh, true);
    }

    const Headline h = headline(c);
    o << "\n";
    if (h.reference_double_samples_per_s > 0) {
      o << "reference double: " << fmt("%.1f", h.reference_double_samples_per_s * 1e-6) << " M samples/s on "
        << h.reference_threads << " threads (" << fmt("%.1f", h.reference_double_1thread_samples_per_s * 1e-6)
        << " M/s on 1 thread; " << fmt("%.1f", h.reference_double_cpu_samples_per_s * 1e-6)
        << " M samples per CPU-second)\n";
    }
    if (h.ff_llvmpipe_ratio > 0)
      o << "fixed function on llvmpipe (" << h.ff_llvmpipe << "): " << ms(h.ff_llvmpipe_frame_ms, false)
        << " ms per frame = " << fmt("%.1f", h.ff_llvmpipe_ratio) << "x reference-double's "
        << ms(h.reference_double_frame_ms, false) << " ms on the same samples\n";
    if (h.uber_vertex_ratio > 0 || h.uber_fragment_ratio > 0) {
      o << "uber-shader / specialized program, per frame:";
      if (h.uber_vertex_ratio > 0) o << " per vertex " << fmt("%.2f", h.uber_vertex_ratio) << "x";
      if (h.uber_fragment_ratio > 0) o << " per fragment " << fmt("%.2f", h.uber_fragment_ratio) << "x";
      if (h.uber_vertex_ratio > 0)
        o << "; compile and link (per vertex): uber " << ms(h.uber_vertex_compile_ms) << " ms, specialized "
          << ms(h.specialized_vertex_compile_ms) << " ms";
      o << "\n";
    }
  }
  o << "\ntotal " << fmt("%.1f", r.wall_s) << " s\n";
  return o.str();
}

std::string timingCsv(const TimingReport& r) {
  std::ostringstream o;
  o << "scene,section,variant,evaluator,group,status,parity,width,height,samples,level,triangles,passes,threads,"
       "setup_ms,context_ms,compile_ms,programs_compiled,first_frame_ms,frame_ms,draw_ms,readback_ms,"
       "frame_min_ms,frame_max_ms,frames,cpu_ms,samples_per_s,pareto,error_against,term,max_abs,rms,counted,"
       "renderer,reason\n";
  for (const CaseTiming& c : r.cases) {
    for (const VariantResult& v : c.variants) {
      std::ostringstream head;
      head << csvField(c.scene) << "," << v.section << "," << csvField(v.variant) << "," << csvField(v.evaluator)
           << "," << v.group << "," << v.status << "," << v.parity << "," << v.width << "," << v.height << ","
           << v.samples << "," << v.level << "," << v.triangles << "," << v.passes << "," << v.threads << ","
           << num(v.setup_ms) << "," << num(v.context_ms) << "," << num(v.compile_ms) << "," << v.programs_compiled
           << "," << num(v.first_frame_ms) << "," << num(v.frame_ms) << "," << num(v.draw_ms) << ","
           << num(v.readback_ms) << "," << num(v.frame_min_ms) << "," << num(v.frame_max_ms) << "," << v.frames
           << "," << num(v.cpu_ms) << "," << num(v.samples_per_s) << "," << (v.pareto ? 1 : 0) << ","
           << csvField(v.error_against) << ",";
      const std::string tail = "," + csvField(v.renderer) + "," + csvField(v.reason) + "\n";
      if (v.terms.empty()) {
        o << head.str() << ",,,," << tail.substr(1);
        continue;
      }
      for (const TermError& e : v.terms)
        o << head.str() << csvField(e.term) << "," << num(e.max_abs) << "," << num(e.rms) << "," << e.counted << tail;
    }
  }
  return o.str();
}

nlohmann::json timingJson(const TimingReport& r) {
  using nlohmann::json;
  json j;
  const Machine& m = r.machine;
  j["machine"] = {{"cpu", m.cpu}, {"hardware_threads", m.hardware_threads}, {"kernel", m.kernel},
                  {"reference_kernel_isa", m.kernel_isa}, {"system_load_start", m.load_start},
                  {"system_load_end", m.load_end}, {"gl_renderer", m.gl_renderer},
                  {"mesa_shader_cache", m.shader_cache}};
  const TimingOptions& o = r.options;
  j["options"] = {{"warmup", o.warmup}, {"repeats", o.repeats}, {"threads", o.threads},
                  {"backends", o.backends}, {"sizes", o.sizes}, {"size_backends", o.size_backends},
                  {"levels", o.levels}, {"mesh_backends", o.mesh_backends}, {"sweep_case", o.sweep_case}};
  j["wall_s"] = r.wall_s;
  j["cases"] = json::array();
  for (const CaseTiming& c : r.cases) {
    json jc = {{"scene", c.scene}, {"scene_path", c.scene_path}, {"width", c.width}, {"height", c.height},
               {"samples", c.samples}, {"sweeps", c.sweeps}};
    const Headline h = headline(c);
    jc["headline"] = {{"reference_double_samples_per_s", h.reference_double_samples_per_s},
                      {"reference_double_1thread_samples_per_s", h.reference_double_1thread_samples_per_s},
                      {"reference_double_cpu_samples_per_s", h.reference_double_cpu_samples_per_s},
                      {"reference_threads", h.reference_threads},
                      {"reference_double_frame_ms", h.reference_double_frame_ms},
                      {"ff_llvmpipe", h.ff_llvmpipe},
                      {"ff_llvmpipe_frame_ms", h.ff_llvmpipe_frame_ms},
                      {"ff_llvmpipe_over_reference_double", h.ff_llvmpipe_ratio},
                      {"uber_over_specialized_vertex", h.uber_vertex_ratio},
                      {"uber_over_specialized_fragment", h.uber_fragment_ratio},
                      {"uber_vertex_compile_ms", h.uber_vertex_compile_ms},
                      {"specialized_vertex_compile_ms", h.specialized_vertex_compile_ms}};
    jc["variants"] = json::array();
    for (const VariantResult& v : c.variants) {
      json nonfinite = json::array();
      json jv = {{"section", v.section}, {"variant", v.variant}, {"evaluator", v.evaluator}, {"group", v.group},
                 {"status", v.status}, {"reason", v.reason}, {"parity", v.parity}, {"renderer", v.renderer},
                 {"width", v.width}, {"height", v.height}, {"samples", v.samples}, {"level", v.level},
                 {"triangles", v.triangles}, {"passes", v.passes}, {"threads", v.threads},
                 {"setup_ms", v.setup_ms}, {"context_ms", v.context_ms}, {"compile_ms", v.compile_ms},
                 {"programs_compiled", v.programs_compiled}, {"first_frame_ms", v.first_frame_ms},
                 {"frame_ms", v.frame_ms}, {"draw_ms", v.draw_ms}, {"readback_ms", v.readback_ms},
                 {"frame_min_ms", v.frame_min_ms}, {"frame_max_ms", v.frame_max_ms}, {"frames", v.frames},
                 {"cpu_ms", v.cpu_ms}, {"samples_per_s", v.samples_per_s}, {"pareto", v.pareto},
                 {"error_against", v.error_against}};
      json terms = json::array();
      for (const TermError& e : v.terms) {
        json jt = {{"term", e.term}, {"counted", e.counted}};
        json nf = json::array();
        jt["max_abs"] = jnum(e.max_abs, "max_abs", nf);
        jt["rms"] = jnum(e.rms, "rms", nf);
        if (!nf.empty()) jt["nonfinite"] = nf;
        terms.push_back(jt);
      }
      jv["terms"] = terms;
      if (!nonfinite.empty()) jv["nonfinite"] = nonfinite;
      jc["variants"].push_back(jv);
    }
    j["cases"].push_back(jc);
  }
  return j;
}

namespace {

/// The terminal and output of a plot `panels` cases tall.
std::string plotHeader(const std::string& png_path, int panels) {
  return "set terminal pngcairo size 1280," + std::to_string(820 * panels) + " enhanced font 'DejaVu Sans,10'\n" +
         "set output " + gq(png_path) + "\n";
}

/// Drops the first two lines (terminal, output) of a one-case script.
std::string panelOf(const std::string& script) {
  size_t at = script.find('\n');
  at = script.find('\n', at + 1);
  return "reset\n" + script.substr(at + 1);
}

}  // namespace

std::string errorTimePlotScript(const std::vector<CaseTiming>& cases, const Machine& m, const std::string& png_path) {
  if (cases.size() == 1) return errorTimePlotScript(cases.front(), m, png_path);
  std::string o = plotHeader(png_path, int(cases.size())) + "set multiplot layout " + std::to_string(cases.size()) + ",1\n";
  for (const CaseTiming& c : cases) o += panelOf(errorTimePlotScript(c, m, png_path));
  return o + "unset multiplot\n";
}

std::string sizePlotScript(const std::vector<CaseTiming>& cases, const Machine& m, const std::string& png_path) {
  std::vector<std::string> panels;
  for (const CaseTiming& c : cases)
    if (std::string s = sizePlotScript(c, m, png_path); !s.empty()) panels.push_back(s);
  if (panels.size() <= 1) return panels.empty() ? "" : panels.front();
  std::string o = plotHeader(png_path, int(panels.size())) + "set multiplot layout " + std::to_string(panels.size()) + ",1\n";
  for (const std::string& p : panels) o += panelOf(p);
  return o + "unset multiplot\n";
}

std::string errorTimePlotScript(const CaseTiming& c, const Machine& m, const std::string& png_path) {
  // Points: the scene's variants that ran (x = per-frame ms, y = the Sum's max error).
  // Each is numbered; the key, outside the plot on the right, names every number, so
  // that no name is written into the plot where it could cover another. Points that
  // would sit within a label's size of each other share one label ("3,4").
  struct P {
    double x, y;
    std::string label, group;
    bool zero, front;
    int number = 0;
  };
  std::vector<P> pts, mesh;
  double min_nonzero = INFINITY;
  for (const VariantResult& v : c.variants) {
    if (v.status != "ok" || !v.sum() || !(v.frame_ms > 0) || !std::isfinite(v.sum()->max_abs)) continue;
    if (v.sum()->max_abs > 0) min_nonzero = std::min(min_nonzero, v.sum()->max_abs);
  }
  const double floor_y = std::isfinite(min_nonzero) ? min_nonzero / 30 : 1e-18;
  for (const VariantResult& v : c.variants) {
    if (v.status != "ok" || !v.sum() || !(v.frame_ms > 0) || !std::isfinite(v.sum()->max_abs)) continue;
    const bool zero = v.sum()->max_abs == 0;
    P p{v.frame_ms, zero ? floor_y : v.sum()->max_abs, v.variant + (zero ? " (error 0)" : ""), v.group, zero,
        v.pareto};
    if (v.section == "scene") pts.push_back(p);
    if (v.section == "mesh") {
      p.label = "L" + std::to_string(v.level);
      p.group = v.evaluator;
      mesh.push_back(p);
    }
  }
  std::sort(pts.begin(), pts.end(), [](const P& a, const P& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  for (size_t i = 0; i < pts.size(); ++i) pts[i].number = int(i + 1);
  std::ostringstream o;
  o << "set terminal pngcairo size 1280,820 enhanced font 'DejaVu Sans,10'\n"
    << "set output " << gq(png_path) << "\n"
    << "set encoding utf8\nset logscale xy\nset grid xtics ytics mxtics mytics lc rgb '#dddddd'\n"
    << "set format x '10^{%L}'\nset format y '10^{%L}'\n"
    << "set xlabel 'per-frame time, ms (median; every pass drawn and read back, setup excluded)'\n"
    << "set ylabel 'max |error| of the Sum'\n"
    << "set title \"" << plotTitle(c, m, "error against run time") << "\" noenhanced\n"
    << "set rmargin at screen 0.64\n"
    << "set key at screen 0.655, graph 1 left top vertical Left reverse box spacing 1.1 font ',9'\n";
  if (pts.empty() && mesh.empty()) {
    o << "set label 1 'no variant ran' at graph 0.5, 0.5 center\nset xrange [1:10]\nset yrange [1:10]\n"
      << "plot NaN notitle\n";
    return o.str();
  }
  // The ranges, set here so that where a label lands on the page is known.
  double x0 = INFINITY, x1 = 0, y0 = INFINITY, y1 = 0;
  for (const std::vector<P>* v : {&pts, &mesh})
    for (const P& p : *v) x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  x0 /= 2, x1 *= 2, y0 /= 10, y1 *= 10;
  o << "set xrange [" << num(x0) << ":" << num(x1) << "]\nset yrange [" << num(y0) << ":" << num(y1) << "]\n";
  // The plot area is about 780 x 640 pixels; a label about 28 x 14.
  const double lx0 = std::log10(x0), lxs = std::log10(x1) - lx0, ly0 = std::log10(y0), lys = std::log10(y1) - ly0;
  auto px = [&](const P& p) { return 780 * (std::log10(p.x) - lx0) / lxs; };
  auto py = [&](const P& p) { return 640 * (std::log10(p.y) - ly0) / lys; };
  std::vector<bool> labelled(pts.size(), false);
  int label_id = 10;
  for (size_t i = 0; i < pts.size(); ++i) {
    if (labelled[i]) continue;
    std::string text = std::to_string(pts[i].number);
    for (size_t k = i + 1; k < pts.size(); ++k)
      if (!labelled[k] && std::abs(px(pts[k]) - px(pts[i])) < 28 && std::abs(py(pts[k]) - py(pts[i])) < 14) {
        labelled[k] = true;
        text += "," + std::to_string(pts[k].number);
      }
    labelled[i] = true;
    o << "set label " << label_id++ << " '" << text << "' at " << num(pts[i].x) << "," << num(pts[i].y)
      << " offset char 0.7,0.7 font ',8' tc rgb '#222222' front\n";
  }
  auto block = [&](const std::string& name, const std::vector<P>& v) {
    o << "$" << name << " << EOD\n";
    for (const P& p : v) o << num(p.x) << " " << num(p.y) << " \"" << gtext(p.label) << "\"\n";
    o << "EOD\n";
  };
  std::vector<std::string> plots;
  std::vector<P> front;
  for (const P& p : pts)
    if (p.front) front.push_back(p);
  if (!front.empty()) {
    block("front", front);
    plots.push_back("$front using 1:2 with steps lw 2 dt 2 lc rgb '#d62728' title 'Pareto front'");
    plots.push_back("$front using 1:2 with points pt 6 ps 2.6 lw 2 lc rgb '#d62728' notitle");
  }
  for (const P& p : pts) {
    const std::string name = "p" + std::to_string(p.number);
    block(name, {p});
    plots.push_back("$" + name + " using 1:2 with points pt 7 ps 1.4 lc rgb '" + groupColor(p.group) + "' title '" +
                    std::to_string(p.number) + "  " + gtext(p.label) + " (" + gtext(p.group) + ")'");
  }
  std::set<std::string> mesh_evals;
  for (const P& p : mesh) mesh_evals.insert(p.group);
  int k = 0;
  const char* mesh_colors[] = {"#8c564b", "#e377c2", "#17becf", "#bcbd22", "#7f7f7f"};
  for (const std::string& e : mesh_evals) {
    std::vector<P> v;
    for (const P& p : mesh)
      if (p.group == e) v.push_back(p);
    const std::string name = "m" + std::to_string(k);
    block(name, v);
    plots.push_back("$" + name + " using 1:2 with linespoints pt 5 ps 0.9 lw 1.5 lc rgb '" + mesh_colors[k % 5] +
                    "' title 'mesh mode, sphere: " + gtext(e) + " (L = subdivision level)'");
    plots.push_back("$" + name + " using 1:2:3 with labels right offset char -0.5,-0.5 font ',7' tc rgb '" +
                    mesh_colors[k % 5] + "' notitle");
    ++k;
  }
  bool any_zero = false;
  for (const P& p : pts) any_zero = any_zero || p.zero;
  if (any_zero)
    o << "set label 2 'error 0 (the reference itself) drawn at " << fmt("%.1e", floor_y)
      << "' at graph 0.01, graph 0.03 font ',8'\n";
  o << "plot ";
  for (size_t i = 0; i < plots.size(); ++i) o << (i ? ", \\\n     " : "") << plots[i];
  o << "\n";
  return o.str();
}

std::string sizePlotScript(const CaseTiming& c, const Machine& m, const std::string& png_path) {
  std::map<std::string, std::vector<const VariantResult*>> by;
  std::vector<std::string> order;
  for (const VariantResult& v : c.variants) {
    if (v.section != "size" || v.status != "ok" || !(v.frame_ms > 0)) continue;
    if (!by.count(v.variant)) order.push_back(v.variant);
    by[v.variant].push_back(&v);
  }
  if (order.empty()) return "";
  int minw = 1 << 30, maxw = 0;
  for (auto& [name, rows] : by)
    for (const VariantResult* v : rows) minw = std::min(minw, v->width), maxw = std::max(maxw, v->width);
  std::ostringstream o;
  o << "set terminal pngcairo size 1280,820 enhanced font 'DejaVu Sans,10'\n"
    << "set output " << gq(png_path) << "\n"
    << "set encoding utf8\nset logscale xy\nset grid xtics ytics mxtics mytics lc rgb '#dddddd'\n"
    << "set format y '10^{%L}'\n"
    << "set xlabel 'samples lit per frame (images " << minw << "^2 to " << maxw
    << "^2)'\nset ylabel 'per-frame time, ms (median)'\n"
    << "set title \"" << plotTitle(c, m, "cost against work") << "\" noenhanced\n"
    << "set key outside right top box\n";
  std::vector<std::string> plots;
  const char* colors[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2",
                          "#7f7f7f", "#bcbd22", "#17becf", "#000000", "#aec7e8", "#ffbb78", "#98df8a"};
  for (size_t i = 0; i < order.size(); ++i) {
    auto& v = by[order[i]];
    std::sort(v.begin(), v.end(), [](const VariantResult* a, const VariantResult* b) { return a->samples < b->samples; });
    o << "$s" << i << " << EOD\n";
    for (const VariantResult* p : v) o << p->samples << " " << num(p->frame_ms) << "\n";
    o << "EOD\n";
    plots.push_back("$s" + std::to_string(i) + " using 1:2 with linespoints pt 7 ps 0.8 lw 1.5 lc rgb '" +
                    colors[i % 14] + "' title '" + gtext(order[i]) + "'");
  }
  o << "plot ";
  for (size_t i = 0; i < plots.size(); ++i) o << (i ? ", \\\n     " : "") << plots[i];
  o << "\n";
  return o.str();
}

namespace {

/// Runs gnuplot with `script` on stdin; returns (exit status, stderr).
std::pair<int, std::string> spawnGnuplot(const std::string& script) {
  int in[2], errp[2];
  if (pipe2(in, O_CLOEXEC) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  if (pipe2(errp, O_CLOEXEC) != 0) {
    close(in[0]);
    close(in[1]);
    throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  }
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, in[0], 0);
  posix_spawn_file_actions_adddup2(&fa, errp[1], 2);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  char arg0[] = "gnuplot";
  char* argv[] = {arg0, nullptr};
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, "gnuplot", &fa, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&fa);
  close(in[0]);
  close(errp[1]);
  if (rc != 0) {
    close(in[1]);
    close(errp[0]);
    throw std::runtime_error(std::string("cannot start gnuplot: ") + std::strerror(rc));
  }
  size_t off = 0;
  while (off < script.size()) {
    const ssize_t w = write(in[1], script.data() + off, script.size() - off);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) break;  // gnuplot died: its stderr says why
    off += size_t(w);
  }
  close(in[1]);
  std::string err;
  char buf[4096];
  for (;;) {
    const ssize_t n = read(errp[0], buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    err.append(buf, size_t(n));
  }
  close(errp[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0), err};
}

bool onPath(const std::string& exe) {
  const char* path = std::getenv("PATH");
  std::string p = path ? path : "/usr/bin:/bin";
  size_t start = 0;
  while (start <= p.size()) {
    size_t colon = p.find(':', start);
    if (colon == std::string::npos) colon = p.size();
    const std::string dir = p.substr(start, colon - start);
    if (!dir.empty() && access((dir + "/" + exe).c_str(), X_OK) == 0) return true;
    start = colon + 1;
  }
  return false;
}

}  // namespace

std::optional<std::string> gnuplotUnavailable() {
  if (!onPath("gnuplot")) return "gnuplot not found in PATH (Debian: apt-get install gnuplot-nox)";
  const auto [status, err] = spawnGnuplot("set terminal pngcairo\n");
  if (status != 0)
    return "gnuplot cannot write PNG (its pngcairo terminal is missing?): " + err.substr(0, err.find('\n'));
  return std::nullopt;
}

void runGnuplot(const std::string& script) {
  const auto [status, err] = spawnGnuplot(script);
  if (status != 0) throw std::runtime_error("gnuplot failed (status " + std::to_string(status) + "): " + err);
}

}  // namespace glp::timing
