// The scene corpus (tests/scenes/*.json): every scene, every evaluator of the build,
// every term. Each result must pass within the derived tolerance, or be n/a for a
// stated reason (the Phong model on fixed function), or fail with a known deviation
// that tests/known_deviations.json pins by name for that scene and evaluator.
// A pinned deviation that no longer occurs is a failure too (unpin it).
#include <fnmatch.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "judge/check.hpp"
#include "check_text.hpp"
#include "gl_skip.hpp"
#include "core/scene.hpp"

namespace glp {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> corpusFiles() {
  std::vector<std::string> v;
  for (auto& e : fs::directory_iterator(fs::path(GLP_TEST_DIR) / "scenes"))
    if (e.path().extension() == ".json")
      v.push_back(e.path().string());
  std::sort(v.begin(), v.end());
  return v;
}

struct Pin {
  std::string scene, backends, deviation;
};

std::vector<Pin> pins() {
  std::ifstream f(fs::path(GLP_TEST_DIR) / "known_deviations.json");
  nlohmann::json j = nlohmann::json::parse(f);
  std::vector<Pin> v;
  for (auto& p : j.at("pins")) v.push_back({p.at("scene"), p.at("backends"), p.at("deviation")});
  return v;
}

class Corpus : public ::testing::TestWithParam<std::string> {};

TEST_P(Corpus, EveryEvaluatorPassesOrShowsAPinnedDeviation) {
  const std::vector<Scene> scenes = loadSceneFile(GetParam());
  ASSERT_FALSE(scenes.empty());
  std::vector<std::unique_ptr<Backend>> owned = makeAllBackends();
  std::vector<Backend*> backends;
  std::string unavailable;
  for (auto& b : owned) {
    if (auto why = b->unavailableReason()) {
      unavailable += b->id() + ": " + *why + "; ";
      continue;
    }
    backends.push_back(b.get());
  }
  if (backends.size() <= 1) GLP_SKIP_WITHOUT_GL("no GL evaluator can run here: " << unavailable);
  if (!unavailable.empty() && std::getenv("GLP_REQUIRE_GL"))
    ADD_FAILURE() << "GLP_REQUIRE_GL is set but some evaluators are unavailable: " << unavailable;

  const std::vector<Pin> all_pins = pins();
  std::set<std::string> pins_seen;
  for (const Scene& scene : scenes) {
    const std::string stem = fs::path(scene.source_path).stem().string();
    const CaseResult cr = checkScene(scene, backends, CheckOptions{});
    size_t compared = 0;
    for (const TermComparison& r : cr.results) {
      SCOPED_TRACE(scene.name + " " + r.backend + " " + r.term.label());
      if (r.status == Outcome::Pass) {
        ++compared;
        continue;
      }
      if (r.status == Outcome::NotApplicable) {
        // Phong has no fixed-function counterpart; GL_FIXED arrays exist in OpenGL ES only.
        const bool fixed_arrays = scene.state.normal_type == AttribType::Fixed || scene.state.color_type == AttribType::Fixed;
        EXPECT_TRUE(cr.model == "phong" || fixed_arrays)
            << "n/a is only expected for the Phong model and GL_FIXED arrays: " << r.reason;
        if (!fixed_arrays) {
          EXPECT_EQ(r.backend.rfind("ff-", 0), 0u) << r.reason;
        }
        continue;
      }
      ASSERT_EQ(r.status, Outcome::Fail) << "unexpected status for an available evaluator: " << r.reason;
      {
        const std::string render = renderFailureText(cr, r);
        EXPECT_TRUE(render.empty()) << scene.name << " " << r.term.label() << ": " << render;
        if (!render.empty()) continue;
      }
      ++compared;
      bool pinned = false;
      for (const Pin& p : all_pins)
        if (p.scene == stem && fnmatch(p.backends.c_str(), r.backend.c_str(), 0) == 0 &&
            p.deviation == r.deviation) {
          pinned = true;
          pins_seen.insert(p.scene + "|" + p.backends + "|" + p.deviation);
        }
      EXPECT_TRUE(pinned) << "fails: max_abs " << r.max_abs << " > tolerance " << r.tolerance.maxAbs()
                          << " at (" << r.worst.x << "," << r.worst.y << ") channel " << r.worst.channel
                          << ": " << r.worst.value << " vs reference " << r.worst.reference
                          << (r.deviation.empty() ? " (no known deviation explains it)"
                                                  : " (deviation " + r.deviation + " is not pinned here)")
                          << "; " << r.reason;
    }
    EXPECT_GT(compared, 0u) << "nothing was compared for " << scene.name;
  }
  for (const Pin& p : all_pins) {
    if (p.scene != fs::path(GetParam()).stem().string()) continue;
    // Only demand the pin where an evaluator it covers ran.
    bool covered = false;
    for (Backend* b : backends) covered = covered || fnmatch(p.backends.c_str(), b->id().c_str(), 0) == 0;
    if (covered) {
      EXPECT_TRUE(pins_seen.count(p.scene + "|" + p.backends + "|" + p.deviation))
          << "pinned deviation " << p.deviation << " on " << p.backends
          << " no longer occurs: unpin it in tests/known_deviations.json";
    }
  }
}

std::string testName(const ::testing::TestParamInfo<std::string>& info) {
  std::string s = fs::path(info.param).stem().string();
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return s;
}

INSTANTIATE_TEST_SUITE_P(Scenes, Corpus, ::testing::ValuesIn(corpusFiles()), testName);

TEST(CorpusCoverage, HasAtLeast24Scenes) { EXPECT_GE(corpusFiles().size(), 24u); }

}  // namespace
}  // namespace glp
