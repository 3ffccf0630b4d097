// `glparity timing`: the measurements (see timing.hpp).
#include <fnmatch.h>
#include <sys/resource.h>
#include <sys/utsname.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cmath>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include <thread>

#include "gl/backend_fixed.hpp"
#include "gl/backend_glsl.hpp"
#include "judge/compare.hpp"
#include "judge/evaluate.hpp"
#include "core/errors.hpp"
#include "reference/evaluate_samples_detail.hpp"
#include "judge/mesh_compare.hpp"
#include "tools/timing/timing.hpp"
#include "judge/tolerance.hpp"

namespace glp::timing {

namespace {

using clock_type = std::chrono::steady_clock;

double msBetween(clock_type::time_point a, clock_type::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

double processCpuMs() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return (double(u.ru_utime.tv_sec) + double(u.ru_stime.tv_sec)) * 1e3 +
         (double(u.ru_utime.tv_usec) + double(u.ru_stime.tv_usec)) * 1e-3;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double systemLoad() {
  std::ifstream f("/proc/loadavg");
  double l = -1;
  if (f) f >> l;
  return l;
}

/// One scene at one size: its samples, the double reference, tolerances and passes.
struct CaseRef {
  Scene scene;
  SampleSet samples;
  ref::SampleEvaluation<double> ev;
  CaseTolerance tol;
  std::vector<Pass> passes;
};

CaseRef makeCaseRef(const Scene& scene) {
  CaseRef r;
  r.scene = scene;
  r.samples = sceneSamples(scene);
  r.ev = ref::evaluateSamples<double>(scene.state, scene.eyeFromObject, r.samples);
  r.tol = deriveTolerances(scene, r.samples, r.ev);
  r.passes = makePasses(scene.state);
  return r;
}

/// Per-term error over the counted samples (not ambiguous, finite reference) and the
/// term's channels (RGB; RGBA for the Sum). value(t, k) is term t's value k = 4·i + c.
/// A non-finite value where the reference is finite makes max_abs +Inf.
template <class Get> std::vector<TermError> termErrors(const CaseRef& r, const Get& value) {
  std::vector<TermError> out;
  const size_t n = r.samples.size();
  for (size_t t = 0; t < r.ev.terms.size(); ++t) {
    TermError e;
    e.term = r.ev.terms[t].label();
    const int channels = r.ev.terms[t].kind == TermKind::Sum ? 4 : 3;
    double sum2 = 0;
    for (size_t i = 0; i < n; ++i) {
      if (r.tol.ambiguous[t][i]) continue;
      for (int c = 0; c < channels; ++c) {
        const double ref = r.ev.values[t][4 * i + size_t(c)];
        if (!std::isfinite(ref)) continue;
        const double err = std::abs(double(value(t, 4 * i + size_t(c))) - ref);
        ++e.counted;
        if (!std::isfinite(err)) {
          e.max_abs = std::numeric_limits<double>::infinity();
          continue;
        }
        e.max_abs = std::max(e.max_abs, err);
        sum2 += err * err;
      }
    }
    e.rms = e.counted ? std::sqrt(sum2 / double(e.counted)) : 0;
    out.push_back(e);
  }
  // Sum last (activeTerms() already ends with it).
  return out;
}

void setFrameStats(VariantResult& v, const std::vector<double>& draw, const std::vector<double>& read) {
  std::vector<double> total(draw.size());
  for (size_t i = 0; i < draw.size(); ++i) total[i] = draw[i] + (i < read.size() ? read[i] : 0);
  v.frames = int(total.size());
  v.frame_ms = median(total);
  v.draw_ms = median(draw);
  v.readback_ms = median(read);
  if (!total.empty()) {
    v.frame_min_ms = *std::min_element(total.begin(), total.end());
    v.frame_max_ms = *std::max_element(total.begin(), total.end());
  }
  v.samples_per_s = v.frame_ms > 0 ? double(v.samples) / (v.frame_ms * 1e-3) : 0;
}

template <class T>
VariantResult referenceVariant(const std::string& name, const std::string& precision, const CaseRef& r,
                               const TimingOptions& o, unsigned threads) {
  VariantResult v;
  v.variant = v.evaluator = name;
  v.group = "reference";
  v.status = "ok";
  v.renderer = "glparity reference (" + precision + ", " + ref::evaluateKernelIsa() + ")";
  v.width = r.scene.width;
  v.height = r.scene.height;
  v.samples = r.samples.size();
  v.passes = r.ev.terms.size();
  v.error_against = "double reference";
  v.threads = threads == 0 ? std::max(1u, std::thread::hardware_concurrency()) : threads;
  const LightingState& st = r.scene.state;
  const auto t0 = clock_type::now();
  ref::SampleEvaluation<T> ev = ref::evaluateSamples<T>(st, r.scene.eyeFromObject, r.samples, threads);
  v.first_frame_ms = msBetween(t0, clock_type::now());
  for (int k = 0; k < o.warmup; ++k) ev = ref::evaluateSamples<T>(st, r.scene.eyeFromObject, r.samples, threads);
  std::vector<double> times, cpu;
  for (int k = 0; k < std::max(1, o.repeats); ++k) {
    const double c0 = processCpuMs();
    const auto a = clock_type::now();
    ev = ref::evaluateSamples<T>(st, r.scene.eyeFromObject, r.samples, threads);
    times.push_back(msBetween(a, clock_type::now()));
    cpu.push_back(processCpuMs() - c0);
  }
  setFrameStats(v, times, std::vector<double>(times.size(), 0.0));
  v.cpu_ms = median(cpu);
  v.terms = termErrors(r, [&](size_t t, size_t k) { return ev.values[t][k]; });
  return v;
}

/// Renders once in timing mode (warm-up and repeated frames in the same context), through
/// the one evaluator step (judge/evaluate.hpp), and fills `v`'s status and timings; false
/// when the evaluator was n/a, skipped or failed (status and reason set).
template <class Output, class Render>
bool timedRender(Backend& b, const Scene& scene, const TimingOptions& o, VariantResult& v, Output& out, Render render) {
  b.setTimeout(o.timeout_s);
  b.setTiming(o.warmup, std::max(1, o.repeats));
  Attempt<Output> at = attemptRender<Output>(b, scene, render);
  if (!at.rendered()) {
    v.status = at.outcome == Outcome::Skip ? "skip" : at.outcome == Outcome::NotApplicable ? "n/a" : "error";
    v.reason = at.reason;
    return false;
  }
  out = std::move(*at.output);
  v.status = "ok";
  v.renderer = out.renderer;
  v.setup_ms = out.setup_ms;
  v.context_ms = out.context_ms;
  v.compile_ms = out.compile_ms;
  v.programs_compiled = out.programs_compiled;
  v.first_frame_ms = out.render_ms + out.readback_ms;
  setFrameStats(v, out.frame_draw_ms, out.frame_readback_ms);
  return true;
}

VariantResult glVariant(Backend& b, const CaseRef& r, const TimingOptions& o) {
  VariantResult v;
  v.variant = v.evaluator = b.id();
  v.group = b.timingGroup();
  v.driver = b.traits().driver;
  v.width = r.scene.width;
  v.height = r.scene.height;
  v.samples = r.samples.size();
  v.passes = r.passes.size();
  v.error_against = "double reference";
  RenderOutput out;
  if (!timedRender(b, r.scene, o, v, out, [&] { return b.render(r.scene, r.samples, r.passes); })) return v;
  if (out.passes.size() != r.ev.terms.size()) {
    v.status = "error";
    v.reason = "returned " + std::to_string(out.passes.size()) + " passes for " +
               std::to_string(r.ev.terms.size()) + " terms";
    return v;
  }
  v.terms = termErrors(r, [&](size_t t, size_t k) { return double(out.passes[t][k]); });
  v.parity = outcomeName(overallStatus(compareEvaluator(r.scene, r.samples, r.ev, r.tol, out, b.id()), b.id()));
  return v;
}

VariantResult meshVariant(Backend& b, const Scene& scene, const MeshReference& mref, const std::vector<Pass>& passes,
                          int level, const TimingOptions& o) {
  VariantResult v;
  v.section = "mesh";
  v.evaluator = b.id();
  v.variant = b.id() + "/sphere-" + std::to_string(level);
  v.group = b.timingGroup();
  v.driver = b.traits().driver;
  v.width = scene.width;
  v.height = scene.height;
  v.samples = mref.pixels.size();
  v.level = level;
  v.triangles = scene.mesh.triangles.size();
  v.passes = passes.size();
  v.error_against = "per-pixel reference";
  MeshRenderOutput out;
  if (!timedRender(b, scene, o, v, out, [&] { return b.renderMesh(scene, passes); })) return v;
  const MeshComparison mc = compareMesh(mref, out, b.id());
  v.parity = outcomeName(mc.status);
  for (const MeshTermComparison& tc : mc.terms) {
    const MeshErrorStats& s = mc.per_fragment ? tc.judged_error : tc.other_error;  // the per-pixel side
    TermError e;
    e.term = tc.term.label();
    e.max_abs = s.nan_count + s.inf_count ? std::numeric_limits<double>::infinity() : s.max_abs;
    e.rms = s.rms;
    // No pixel counted (say every one excluded as ambiguous): no error measured, not 0.
    if (s.counted == 0) e.max_abs = e.rms = std::numeric_limits<double>::quiet_NaN();
    e.counted = s.counted;
    v.terms.push_back(e);
  }
  return v;
}

/// The scene's mesh replaced by a sphere of tessellation `level` (makeSphere) with the
/// mesh's bounding sphere (object space): same camera, transform and lighting.
Scene sphereScene(const Scene& scene, int level) {
  glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
  for (const glm::vec3& p : scene.mesh.positions) {
    lo = glm::min(lo, glm::dvec3(p));
    hi = glm::max(hi, glm::dvec3(p));
  }
  const glm::dvec3 c = scene.mesh.positions.empty() ? glm::dvec3(0) : 0.5 * (lo + hi);
  double radius = 0;
  for (const glm::vec3& p : scene.mesh.positions) radius = std::max(radius, glm::length(glm::dvec3(p) - c));
  if (!(radius > 0)) radius = 1;
  Scene s = scene;
  s.mesh = makeSphere(level);
  for (glm::vec3& p : s.mesh.positions) p = glm::vec3(c + radius * glm::dvec3(p));
  s.mesh.colors.assign(s.mesh.positions.size(), glm::vec4(1, 1, 1, 1));
  s.name = scene.name + "@sphere-" + std::to_string(level);
  return s;
}

/// Glob list matching ("" = everything). Unknown items (matching no name in `names`)
/// throw InputError naming `option`.
struct Filter {
  std::vector<std::string> items;
  bool all = true;
  Filter(const std::string& spec, const std::string& option, const std::vector<std::string>& names) {
    size_t start = 0;
    while (start <= spec.size()) {
      size_t comma = spec.find(',', start);
      if (comma == std::string::npos) comma = spec.size();
      std::string item = spec.substr(start, comma - start);
      item.erase(0, item.find_first_not_of(" \t"));
      item.erase(item.find_last_not_of(" \t") + 1);
      if (!item.empty()) items.push_back(item);
      start = comma + 1;
    }
    all = items.empty() || (items.size() == 1 && items[0] == "all");
    if (all) return;
    for (const std::string& item : items) {
      bool any = false;
      for (const std::string& n : names) any = any || fnmatch(item.c_str(), n.c_str(), 0) == 0;
      if (!any) {
        std::string known;
        for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
        throw InputError(option, item, "matches no variant; known: " + known);
      }
    }
  }
  bool operator()(const std::string& name) const {
    if (all) return true;
    for (const std::string& item : items)
      if (fnmatch(item.c_str(), name.c_str(), 0) == 0) return true;
    return false;
  }
};

const char* const kReferenceNames[] = {"reference-float", "reference-double", "reference-double-1thread",
                                       "reference-long-double"};

/// The reference variants of `r` that `keep` selects, in report order.
std::vector<VariantResult> referenceVariants(const CaseRef& r, const TimingOptions& o,
                                             const std::function<bool(const std::string&)>& keep,
                                             const std::function<void(const std::string&)>& say) {
  std::vector<VariantResult> v;
  auto label = [&](const char* n) { return r.scene.name + " " + std::to_string(r.scene.width) + "x" + std::to_string(r.scene.height) + ": " + n; };
  if (keep("reference-float")) {
    say(label("reference-float"));
    v.push_back(referenceVariant<float>("reference-float", "float", r, o, o.threads));
  }
  if (keep("reference-double")) {
    say(label("reference-double"));
    v.push_back(referenceVariant<double>("reference-double", "double", r, o, o.threads));
  }
  if (keep("reference-double-1thread")) {
    say(label("reference-double-1thread"));
    v.push_back(referenceVariant<double>("reference-double-1thread", "double, 1 thread", r, o, 1));
  }
  if (keep("reference-long-double")) {
    say(label("reference-long-double"));
    v.push_back(referenceVariant<long double>("reference-long-double", "long double", r, o, o.threads));
  }
  return v;
}

void markPareto(CaseTiming& c) {
  std::vector<size_t> idx;
  std::vector<double> x, y;
  for (size_t i = 0; i < c.variants.size(); ++i) {
    const VariantResult& v = c.variants[i];
    if (v.section != "scene" || v.status != "ok" || !v.sum()) continue;
    idx.push_back(i);
    x.push_back(v.frame_ms);
    y.push_back(v.sum()->max_abs);
  }
  for (size_t k : paretoFront(x, y)) c.variants[idx[k]].pareto = true;
}

}  // namespace

std::vector<size_t> paretoFront(const std::vector<double>& x, const std::vector<double>& y) {
  std::vector<size_t> front;
  for (size_t i = 0; i < x.size(); ++i) {
    if (std::isnan(x[i]) || std::isnan(y[i])) continue;
    bool dominated = false;
    for (size_t j = 0; j < x.size() && !dominated; ++j) {
      if (j == i || std::isnan(x[j]) || std::isnan(y[j])) continue;
      dominated = x[j] <= x[i] && y[j] <= y[i] && (x[j] < x[i] || y[j] < y[i]);
    }
    if (!dominated) front.push_back(i);
  }
  return front;
}

Machine describeMachine() {
  Machine m;
  std::ifstream cpu("/proc/cpuinfo");
  for (std::string line; std::getline(cpu, line);) {
    if (line.rfind("model name", 0) == 0) {
      m.cpu = line.substr(line.find(':') + 2);
      break;
    }
  }
  m.hardware_threads = std::thread::hardware_concurrency();
  utsname u{};
  if (uname(&u) == 0) m.kernel = std::string(u.sysname) + " " + u.release;
  m.kernel_isa = ref::evaluateKernelIsa();
  m.load_start = m.load_end = systemLoad();
  const char* off = std::getenv("MESA_SHADER_CACHE_DISABLE");
  m.shader_cache = off && std::string(off) != "false" && std::string(off) != "0" ? "off" : "on";
  return m;
}

Headline headline(const CaseTiming& c) {
  Headline h;
  const VariantResult* rd = nullptr;
  const VariantResult* spec_v = nullptr;
  const VariantResult* spec_f = nullptr;
  const VariantResult* uber_v = nullptr;
  const VariantResult* uber_f = nullptr;
  const VariantResult* ff = nullptr;
  for (const VariantResult& v : c.variants) {
    if (v.section != "scene" || v.status != "ok") continue;
    if (v.variant == "reference-double") rd = &v;
    if (v.variant == "reference-double-1thread") h.reference_double_1thread_samples_per_s = v.samples_per_s;
    if (v.variant == "glsl-vertex-llvmpipe") spec_v = &v;
    if (v.variant == "glsl-fragment-llvmpipe") spec_f = &v;
    if (v.variant == "glsl-vertex-uber-llvmpipe") uber_v = &v;
    if (v.variant == "glsl-fragment-uber-llvmpipe") uber_f = &v;
    if (v.group == "fixed-function" && v.driver == GalliumDriver::Llvmpipe &&
        (!ff || v.frame_ms < ff->frame_ms))
      ff = &v;
  }
  if (rd) {
    h.reference_double_samples_per_s = rd->samples_per_s;
    h.reference_double_frame_ms = rd->frame_ms;
    h.reference_threads = rd->threads;
    h.reference_double_cpu_samples_per_s = rd->cpu_ms > 0 ? double(rd->samples) / (rd->cpu_ms * 1e-3) : 0;
  }
  if (ff) {
    h.ff_llvmpipe = ff->variant;
    h.ff_llvmpipe_frame_ms = ff->frame_ms;
    if (rd && rd->frame_ms > 0) h.ff_llvmpipe_ratio = ff->frame_ms / rd->frame_ms;
  }
  if (spec_v && uber_v && spec_v->frame_ms > 0) {
    h.uber_vertex_ratio = uber_v->frame_ms / spec_v->frame_ms;
    h.uber_vertex_compile_ms = uber_v->compile_ms;
    h.specialized_vertex_compile_ms = spec_v->compile_ms;
  }
  if (spec_f && uber_f && spec_f->frame_ms > 0) h.uber_fragment_ratio = uber_f->frame_ms / spec_f->frame_ms;
  return h;
}

TimingReport runTiming(const std::vector<Scene>& scenes, const TimingOptions& o,
                       const std::function<void(const std::string&)>& progress) {
  const auto t_start = clock_type::now();
  auto say = [&](const std::string& s) {
    if (progress) progress(s);
  };
  TimingReport report;
  report.options = o;
  report.machine = describeMachine();
  if (o.repeats < 1) throw InputError("--repeats", std::to_string(o.repeats), "must be at least 1");
  if (o.warmup < 0) throw InputError("--warmup", std::to_string(o.warmup), "must be at least 0");
  for (int s : o.sizes)
    if (s < 1 || s > 4096) throw InputError("--sizes", std::to_string(s), "sizes must be in [1, 4096]");
  for (int l : o.levels)
    if (l < 1 || l > 512) throw InputError("--levels", std::to_string(l), "levels must be in [1, 512]");

  std::vector<std::unique_ptr<Backend>> gl;
  for (auto* make : {&makeFixedFunctionBackends, &makeGlslBackends, &makeUberGlslBackends})
    for (auto& b : make()) gl.push_back(std::move(b));
  std::vector<std::string> names(std::begin(kReferenceNames), std::end(kReferenceNames));
  for (auto& b : gl) names.push_back(b->id());
  const Filter keep(o.backends, "--backends", names);
  const Filter keep_size(o.size_backends, "--size-backends", names);
  const Filter keep_mesh(o.mesh_backends, "--mesh-backends", names);

  // The case the sweeps run on.
  size_t sweep = scenes.empty() ? 0 : scenes.size();
  if (!o.sweep_case.empty()) {
    for (size_t i = 0; i < scenes.size() && sweep == scenes.size(); ++i)
      if (scenes[i].name == o.sweep_case) sweep = i;
    if (sweep == scenes.size()) {
      std::string known;
      for (const Scene& s : scenes) known += (known.empty() ? "" : ", ") + s.name;
      throw InputError("--sweep-case", o.sweep_case, "no such case; the cases are " + known);
    }
  } else {
    for (size_t i = 0; i < scenes.size() && sweep == scenes.size(); ++i) {
      bool all = true;
      for (auto& b : gl) all = all && !(keep(b->id()) && b->notApplicable(scenes[i]));
      if (all) sweep = i;
    }
    if (sweep == scenes.size()) sweep = 0;
  }

  for (size_t ci = 0; ci < scenes.size(); ++ci) {
    const Scene& scene = scenes[ci];
    CaseTiming c;
    c.scene = scene.name;
    c.scene_path = scene.source_path;
    c.width = scene.width;
    c.height = scene.height;
    c.sweeps = ci == sweep && (!o.sizes.empty() || !o.levels.empty());
    say(scene.name + ": samples and the double reference");
    const CaseRef r = makeCaseRef(scene);
    c.samples = r.samples.size();

    for (VariantResult& v : referenceVariants(r, o, keep, say)) {
      v.section = "scene";
      c.variants.push_back(std::move(v));
    }
    for (auto& b : gl) {
      if (!keep(b->id())) continue;
      say(scene.name + ": " + b->id());
      VariantResult v = glVariant(*b, r, o);
      v.section = "scene";
      if (v.status == "ok" && report.machine.gl_renderer.empty()) {
        report.machine.gl_renderer = v.renderer;
      }
      c.variants.push_back(std::move(v));
    }
    markPareto(c);

    if (c.sweeps) {
      // Image sizes: the same scene at N x N (the projection is kept).
      const size_t scene_rows = c.variants.size();
      for (int n : o.sizes) {
        if (n == scene.width && n == scene.height) {
          for (size_t i = 0; i < scene_rows; ++i) {
            const VariantResult& v = c.variants[i];
            if (!keep_size(v.variant)) continue;
            VariantResult s = v;
            s.section = "size";
            s.pareto = false;
            c.variants.push_back(s);
          }
          continue;
        }
        Scene sn = scene;
        sn.width = sn.height = n;
        say(scene.name + " " + std::to_string(n) + "x" + std::to_string(n) + ": samples and the double reference");
        const CaseRef rn = makeCaseRef(sn);
        const auto keep_both = [&](const std::string& id) { return keep(id) && keep_size(id); };
        for (VariantResult& v : referenceVariants(rn, o, keep_both, say)) {
          v.section = "size";
          c.variants.push_back(std::move(v));
        }
        for (auto& b : gl) {
          if (!keep_both(b->id())) continue;
          say(scene.name + " " + std::to_string(n) + "x" + std::to_string(n) + ": " + b->id());
          VariantResult v = glVariant(*b, rn, o);
          v.section = "size";
          c.variants.push_back(std::move(v));
        }
      }
      // Mesh mode on a sphere at several tessellation levels.
      for (int level : o.levels) {
        const Scene sm = sphereScene(scene, level);
        say(scene.name + " sphere level " + std::to_string(level) + ": mesh-mode reference");
        const MeshReference mref = buildMeshReference(sm);
        const std::vector<Pass> passes = makePasses(sm.state);
        for (auto& b : gl) {
          if (!keep(b->id()) || !keep_mesh(b->id())) continue;
          say(scene.name + " sphere level " + std::to_string(level) + ": " + b->id());
          c.variants.push_back(meshVariant(*b, sm, mref, passes, level, o));
        }
      }
    }
    report.cases.push_back(std::move(c));
  }
  report.machine.load_end = systemLoad();
  report.wall_s = std::chrono::duration<double>(clock_type::now() - t_start).count();
  return report;
}

}  // namespace glp::timing
