// checkScenes (every case at once, no barrier between cases) gives what checkScene gives
// case by case, with any number of threads.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/scene.hpp"
#include "gl/selection.hpp"
#include "gl_skip.hpp"
#include "judge/check.hpp"
#include "report/report.hpp"

namespace glp {
namespace {

/// The report's JSON without its timings (they differ from run to run).
nlohmann::json withoutTimes(nlohmann::json j) {
  if (j.is_object()) {
    nlohmann::json r = nlohmann::json::object();
    for (auto& [k, v] : j.items())
      if (k.size() < 3 || k.substr(k.size() - 3) != "_ms") r[k] = withoutTimes(v);
    return r;
  }
  if (j.is_array())
    for (auto& v : j) v = withoutTimes(v);
  return j;
}

TEST(CheckScenes, GivesCheckScenesResultsCaseByCaseWhateverTheThreads) {
  BackendSelection sel = selectBackends("reference-float,ff-osmesa-llvmpipe,glsl-vertex-softpipe");
  for (auto& b : sel.backends)
    if (b->id() != "reference-float")
      if (const auto why = b->unavailableReason()) GLP_SKIP_WITHOUT_GL(*why);
  std::vector<Backend*> backends;
  for (auto& b : sel.backends) backends.push_back(b.get());
  std::vector<Scene> scenes = loadSceneFile(std::string(GLP_SOURCE_DIR) + "/scenes/default.json");
  for (Scene& s : loadSceneFile(std::string(GLP_SOURCE_DIR) + "/tests/scenes/spot_cutoff_15.json")) scenes.push_back(s);
  ASSERT_GE(scenes.size(), 4u);
  CheckOptions one;
  std::vector<CaseResult> each;
  for (const Scene& s : scenes) each.push_back(checkScene(s, backends, one));
  const nlohmann::json want = withoutTimes(toJson(each));
  for (unsigned jobs : {1u, 2u, 3u}) {
    CheckOptions o;
    o.jobs = jobs;
    size_t last = 0, calls = 0;
    const std::vector<CaseResult> all = checkScenes(scenes, backends, o, [&](size_t done) {
      EXPECT_EQ(done, last + 1);
      last = done;
      ++calls;
    });
    EXPECT_EQ(calls, scenes.size() * backends.size()) << jobs;
    ASSERT_EQ(all.size(), scenes.size());
    EXPECT_EQ(withoutTimes(toJson(all)), want) << jobs << " threads";
    for (size_t k = 0; k < all.size(); ++k) EXPECT_EQ(all[k].scene_name, scenes[k].name);
  }
}

}  // namespace
}  // namespace glp
