// Determinism: the same scene and evaluators give byte-identical JSON except the
// timing fields (and the command line that says how it was run), run after run, with
// the evaluators checked one at a time in fresh contexts or side by side in contexts
// kept across the cases (run --jobs, --no-workers).
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "gl_skip.hpp"
#include "gl/selection.hpp"

namespace glp {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

int glparity(const std::string& args) {
  const int st = std::system(("'" + std::string(GLP_CLI_PATH) + "' " + args + " >/dev/null 2>&1").c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/// Timing fields, and the run's UTC timestamp.
bool isTimingKey(const std::string& k) {
  return k == "time_ms" || k == "wall_ms" || k == "gl_evaluator_ms" ||
         (k.size() > 3 && k.compare(k.size() - 3, 3, "_ms") == 0) || k.find("time") != std::string::npos;
}

/// The document without its timing fields, and how many were removed.
json withoutTiming(const json& j, int& removed) {
  if (j.is_object()) {
    json o = json::object();
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (isTimingKey(it.key())) {
        ++removed;
        continue;
      }
      o[it.key()] = withoutTiming(it.value(), removed);
    }
    return o;
  }
  if (j.is_array()) {
    json a = json::array();
    for (const json& e : j) a.push_back(withoutTiming(e, removed));
    return a;
  }
  return j;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(Determinism, SameSceneAndEvaluatorsGiveTheSameJsonSerialOrConcurrent) {
  const std::string backends = "reference-float,ff-osmesa-llvmpipe,ff-egl-softpipe,glsl-vertex-llvmpipe,glsl-fragment-softpipe";
  BackendSelection sel = selectBackends(backends);
  for (auto& b : sel.backends)
    if (auto why = b->unavailableReason()) GLP_SKIP_WITHOUT_GL(b->id() << ": " << *why);
  const fs::path dir = fs::temp_directory_path() / ("glparity-determinism-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string scenes = std::string(GLP_TEST_DIR) + "/scenes/spot_cutoff_15.json " + GLP_TEST_DIR +
                             "/scenes/two_side_plane_back.json " + GLP_TEST_DIR + "/scenes/variants.json";
  std::string text[2];
  for (int k = 0; k < 2; ++k) {
    // Serial in a fresh context per case, then five evaluators side by side, each
    // keeping its context across the cases (the default); read after each run.
    const fs::path js = dir / "run.json";
    const std::string jobs = k == 0 ? " --jobs 1 --no-workers" : " --jobs 5";
    ASSERT_EQ(glparity("run " + scenes + " --backends " + backends + jobs + " --no-images --json '" + js.string() + "'"), 0);
    int removed = 0;
    json j = json::parse(slurp(js));
    ASSERT_NE(j.at("command").get<std::string>().find(jobs), std::string::npos);
    j.erase("command");
    text[k] = withoutTiming(j, removed).dump(1);
    EXPECT_GT(removed, 0) << "the report has timing fields, so some must be removed";
    EXPECT_GT(j.at("results").size(), 20u);
  }
  EXPECT_TRUE(text[0] == text[1]) << "the serial fresh-context run and the concurrent one differ outside the timing fields";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace glp
