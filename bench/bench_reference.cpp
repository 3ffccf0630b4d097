// glparity benchmarks (issue 4). See bench/CMakeLists.txt.
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "evaluate_samples.hpp"
#include "scene.hpp"

namespace {

struct DefaultScene {
  std::vector<glp::Scene> cases;
  std::vector<glp::SampleSet> samples;
  DefaultScene() {
    cases = glp::loadSceneFile(std::string(GLP_SOURCE_DIR) + "/scenes/default.json");
    for (const auto& s : cases)
      samples.push_back(glp::rasterizeSamples(s.mesh, s.eyeFromObject, s.clipFromEye, s.width, s.height));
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
  st.SetLabel(d.cases[c].name);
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

}  // namespace

BENCHMARK_MAIN();
