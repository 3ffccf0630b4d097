// glparity benchmarks. See bench/CMakeLists.txt.
//
//   BM_Reference<T>/case/threads   the reference evaluator on the default scene's cases
//                                  (wall time; threads 0 = every core): items_per_second
//                                  is samples per second
//   BM_ReferenceCpu<double>        the same, against the process CPU time of all threads:
//                                  samples per CPU-second (what free cores would give)
//   BM_ReferencePerSample<double>  evaluate() called per sample on one thread (the
//                                  definition the vectorized kernel matches bit for bit)
//   BM_FixedFunction/<id>          fixed function on llvmpipe, per frame (every pass drawn
//                                  and read back; median-free: each iteration is one frame
//                                  timed inside the GL child, after a warm-up)
//   BM_RatioFixedFunctionOverReference   both measured in one run, interleaved: the
//                                  counters give the medians and their ratio
//   BM_SweepNewStates/config       the throughput target: `glparity sweep` on 300
//                                  random states never seen before (a new seed and an
//                                  empty Mesa shader cache per round, the GL workers
//                                  stopped after each, so nothing compiled is kept), 64x64,
//                                  the reference against ff-osmesa-llvmpipe and a GLSL
//                                  evaluator; 3 rounds, counters: states_per_min (median),
//                                  min and max. config 0 = the defaults
//                                  (glsl-vertex-llvmpipe), 1 = the fastest
//                                  (--fast-compile, glsl-vertex-uber-llvmpipe)
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>

#include "gl/backend_fixed.hpp"
#include "tools/sweep/cases.hpp"
#include "gl/common_isolate.hpp"
#include "gl/common_worker.hpp"
#include "reference/evaluate_samples_detail.hpp"
#include "core/scene.hpp"
#include "tools/sweep/sweep.hpp"
#include "tools/sweep/sweep_backends.hpp"

namespace {

struct DefaultScene {
  std::vector<glp::Scene> cases;
  std::vector<glp::SampleSet> samples;
  std::vector<std::vector<glp::Pass>> passes;
  DefaultScene() {
    cases = glp::loadSceneFile(std::string(GLP_SOURCE_DIR) + "/scenes/default.json");
    for (const auto& s : cases) {
      samples.push_back(glp::rasterizeSamples(s.mesh, s.eyeFromObject, s.clipFromEye, s.width, s.height));
      passes.push_back(glp::makePasses(s.state));
    }
  }
};
const DefaultScene& scene() {
  static const DefaultScene s;
  return s;
}

template <class T> void BM_Reference(benchmark::State& st) {
  const auto& d = scene();
  const size_t c = size_t(st.range(0));
  const unsigned threads = unsigned(st.range(1));
  for (auto _ : st) {
    auto ev = glp::ref::evaluateSamples<T>(d.cases[c].state, d.cases[c].eyeFromObject, d.samples[c], threads);
    benchmark::DoNotOptimize(ev.values.data());
  }
  st.SetItemsProcessed(int64_t(st.iterations()) * int64_t(d.samples[c].size()));
  st.SetLabel(d.cases[c].name + ", " + glp::ref::evaluateKernelIsa());
}

void caseArgs(benchmark::internal::Benchmark* b) {
  b->ArgNames({"case", "threads"});
  for (int c = 0; c < 3; ++c)
    for (int t : {1, 0}) b->Args({c, t});
  b->Unit(benchmark::kMillisecond)->UseRealTime();
}

BENCHMARK_TEMPLATE(BM_Reference, double)->Apply(caseArgs);
BENCHMARK_TEMPLATE(BM_Reference, float)->Apply(caseArgs);
BENCHMARK_TEMPLATE(BM_Reference, long double)->Apply(caseArgs);

template <class T> void BM_ReferenceCpu(benchmark::State& st) { BM_Reference<T>(st); }
BENCHMARK_TEMPLATE(BM_ReferenceCpu, double)
    ->ArgNames({"case", "threads"})
    ->Args({2, 0})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime();

void BM_ReferencePerSample(benchmark::State& st) {
  const auto& d = scene();
  const size_t c = size_t(st.range(0));
  for (auto _ : st) {
    auto ev = glp::ref::evaluateSamplesPerSample<double>(d.cases[c].state, d.cases[c].eyeFromObject, d.samples[c]);
    benchmark::DoNotOptimize(ev.values.data());
  }
  st.SetItemsProcessed(int64_t(st.iterations()) * int64_t(d.samples[c].size()));
  st.SetLabel(d.cases[c].name);
}
BENCHMARK(BM_ReferencePerSample)->ArgName("case")->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

/// The fixed-function llvmpipe backends, or none when they cannot run here.
std::vector<std::unique_ptr<glp::Backend>> llvmpipeFixedFunction() {
  std::vector<std::unique_ptr<glp::Backend>> v;
  for (auto& b : glp::makeFixedFunctionBackends())
    if (b->id().find("llvmpipe") != std::string::npos && !b->unavailableReason()) v.push_back(std::move(b));
  return v;
}

/// Per-frame times of `b` on case `c`, timed inside its child (warm-up 2).
std::vector<double> frames(glp::Backend& b, size_t c, int n) {
  const auto& d = scene();
  b.setTiming(2, n);
  const glp::RenderOutput out = b.render(d.cases[c], d.samples[c], d.passes[c]);
  std::vector<double> t;
  for (size_t i = 0; i < out.frame_draw_ms.size(); ++i) t.push_back(out.frame_draw_ms[i] + out.frame_readback_ms[i]);
  return t;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

void BM_FixedFunction(benchmark::State& st) {
  auto backends = llvmpipeFixedFunction();
  const size_t which = size_t(st.range(0));
  if (which >= backends.size()) {
    st.SkipWithError("no fixed-function llvmpipe evaluator can run here");
    for (auto _ : st) {
    }
    return;
  }
  const size_t c = 2;
  std::deque<double> pool;
  for (auto _ : st) {
    if (pool.empty())
      for (double t : frames(*backends[which], c, 20)) pool.push_back(t);
    st.SetIterationTime(pool.front() * 1e-3);
    pool.pop_front();
  }
  st.SetItemsProcessed(int64_t(st.iterations()) * int64_t(scene().samples[c].size()));
  st.SetLabel(backends[which]->id() + ", " + scene().cases[c].name);
}
BENCHMARK(BM_FixedFunction)->ArgName("evaluator")->Arg(0)->Arg(1)->Iterations(20)->UseManualTime()->Unit(benchmark::kMillisecond);

/// One run: the reference (double, every core) and fixed function on llvmpipe, on the
/// same samples, alternated so both see the same machine load.
void BM_RatioFixedFunctionOverReference(benchmark::State& st) {
  auto backends = llvmpipeFixedFunction();
  if (backends.empty()) {
    st.SkipWithError("no fixed-function llvmpipe evaluator can run here");
    for (auto _ : st) {
    }
    return;
  }
  const auto& d = scene();
  const size_t c = 2;
  std::vector<double> ref_ms, ff_ms;
  for (auto _ : st) {
    for (int round = 0; round < 3; ++round) {
      for (double t : frames(*backends[0], c, 7)) ff_ms.push_back(t);
      for (int k = 0; k < 7; ++k) {
        const auto a = std::chrono::steady_clock::now();
        auto ev = glp::ref::evaluateSamples<double>(d.cases[c].state, d.cases[c].eyeFromObject, d.samples[c]);
        benchmark::DoNotOptimize(ev.values.data());
        ref_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - a).count());
      }
    }
  }
  const double r = median(ref_ms), f = median(ff_ms);
  st.counters["reference_ms"] = r;
  st.counters["ff_llvmpipe_ms"] = f;
  st.counters["ratio"] = r > 0 ? f / r : 0;
  st.counters["reference_samples_per_s"] = r > 0 ? double(d.samples[c].size()) / (r * 1e-3) : 0;
  st.SetLabel(backends[0]->id() + " / reference-double, " + d.cases[c].name);
}
BENCHMARK(BM_RatioFixedFunctionOverReference)->Iterations(1)->Unit(benchmark::kMillisecond);

void BM_SweepNewStates(benchmark::State& st) {
  const bool fast = st.range(0) == 1;
  const std::string ids = fast ? "ff-osmesa-llvmpipe,glsl-vertex-uber-llvmpipe" : "ff-osmesa-llvmpipe,glsl-vertex-llvmpipe";
  glp::sweep::EvaluatorSelection sel = glp::sweep::selectSweepEvaluators(ids, {});
  std::vector<glp::Backend*> evaluators;
  for (auto& b : sel.backends) {
    if (auto why = b->unavailableReason()) {
      st.SkipWithError((b->id() + " cannot run here: " + *why).c_str());
      for (auto _ : st) {
      }
      return;
    }
    evaluators.push_back(b.get());
  }
  const unsigned jobs = glp::sweep::sweepJobs(0);
  glp::sweep::keepFreedMemory();
  std::vector<std::pair<std::string, std::string>> env;  // as `glparity sweep` sets it
  if (fast) env.emplace_back("GALLIVM_PERF", "nopt");
  if (jobs > 1 && !std::getenv("LP_NUM_THREADS")) env.emplace_back("LP_NUM_THREADS", "0");
  glp::gl::setDriverEnvironment(env);
  const std::filesystem::path tmp = std::filesystem::temp_directory_path() / ("glparity-bench-sweep-" + std::to_string(getpid()));
  const char* old_cache = std::getenv("MESA_SHADER_CACHE_DIR");
  const std::string kept_cache = old_cache ? old_cache : "";
  constexpr size_t kStates = 300;
  std::vector<double> rates;
  uint64_t seed = 20261300;
  for (auto _ : st) {
    for (int round = 0; round < 3; ++round, ++seed) {
      const std::filesystem::path cache = tmp / ("cache-" + std::to_string(seed));
      std::filesystem::create_directories(cache);
      setenv("MESA_SHADER_CACHE_DIR", cache.c_str(), 1);  // the workers fork with it
      glp::sweep::SweepOptions o;
      o.out_dir = (tmp / "out").string();
      o.jobs = jobs;
      o.reduce = "none";
      o.max_image_cases = 0;
      const std::vector<glp::cases::Case> cases = glp::cases::randomCases(seed, kStates, 64);
      const glp::sweep::SweepResult r = glp::sweep::runSweep(cases, evaluators, o);
      glp::gl::stopWorkers();  // the next round compiles everything again
      rates.push_back(60e3 * double(kStates) / r.wall_ms);
      st.SetIterationTime(r.wall_ms * 1e-3);
    }
  }
  if (old_cache) setenv("MESA_SHADER_CACHE_DIR", kept_cache.c_str(), 1);
  else unsetenv("MESA_SHADER_CACHE_DIR");
  glp::gl::setDriverEnvironment({});
  std::error_code ec;
  std::filesystem::remove_all(tmp, ec);
  st.counters["states_per_min"] = median(rates);
  st.counters["min"] = *std::min_element(rates.begin(), rates.end());
  st.counters["max"] = *std::max_element(rates.begin(), rates.end());
  st.counters["case_threads"] = jobs;
  st.SetLabel(ids + (fast ? ", --fast-compile" : "") + ", 300 new states per round, 3 rounds");
}
BENCHMARK(BM_SweepNewStates)->ArgName("config")->Arg(0)->Arg(1)->Iterations(1)->UseManualTime()->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
