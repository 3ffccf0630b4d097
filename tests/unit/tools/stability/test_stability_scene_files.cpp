// The scene files of the replayable cases (stability_scene_files.cpp): they round-trip
// through the scene format, and the checked-in copies are current.
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <map>
#include <sstream>
#include "core/scene.hpp"

#include "tools/stability/stability.hpp"
#include "tools/stability/stability_test_util.hpp"

namespace glp::stability {
namespace {

using namespace test_util;

TEST(StabilityScenes, ReplayableCasesRoundTripThroughTheSceneFormat) {
  const fs::path dir = tempDir("scenes");
  size_t replayable = 0;
  for (const Case& c : cat()) {
    if (!c.replayable) {
      EXPECT_THROW(sceneFiles(c, "x.json"), std::invalid_argument);
      continue;
    }
    ++replayable;
    const auto [scene, mesh] = sceneFiles(c, "meshes/" + c.name + ".json");
    write(dir / (c.name + ".json"), scene);
    write(dir / "meshes" / (c.name + ".json"), mesh);
    std::vector<Scene> loaded;
    ASSERT_NO_THROW(loaded = loadSceneFile((dir / (c.name + ".json")).string())) << c.name;
    ASSERT_EQ(loaded.size(), 1u);
    const Scene& s = loaded[0];
    EXPECT_EQ(s.width, c.scene.width);
    EXPECT_EQ(s.height, c.scene.height);
    EXPECT_EQ(s.eyeFromObject, c.scene.eyeFromObject) << c.name;
    EXPECT_EQ(s.clipFromEye, c.scene.clipFromEye) << c.name;
    EXPECT_EQ(s.state.eyeFromLight, c.scene.state.eyeFromLight) << c.name;
    for (int i = 0; i < kMaxLights; ++i) {
      const Light &a = s.state.lights[size_t(i)], &b = c.scene.state.lights[size_t(i)];
      ASSERT_EQ(a.enabled, b.enabled) << c.name;
      if (!a.enabled) continue;
      EXPECT_EQ(a.position, b.position) << c.name;
      EXPECT_EQ(a.diffuse, b.diffuse) << c.name;
      EXPECT_EQ(a.spot_cutoff, b.spot_cutoff) << c.name;
      EXPECT_EQ(a.quadratic_attenuation, b.quadratic_attenuation) << c.name;
    }
    EXPECT_EQ(s.state.front.shininess, c.scene.state.front.shininess);
    EXPECT_EQ(s.state.front.diffuse, c.scene.state.front.diffuse);
    EXPECT_EQ(s.state.normalize, c.scene.state.normalize);
    EXPECT_EQ(s.state.model.local_viewer, c.scene.state.model.local_viewer);
    // `run` rasterizes the same samples back: same pixels, depth, normal and colour
    // exactly, x and y to within a float ULP or two.
    const SampleSet r = rasterizeSamples(s.mesh, s.eyeFromObject, s.clipFromEye, s.width, s.height);
    ASSERT_EQ(r.size(), c.samples.size()) << c.name;
    std::map<std::pair<int, int>, size_t> at;
    for (size_t i = 0; i < r.size(); ++i) at[{r.px[i], r.py[i]}] = i;
    for (size_t i = 0; i < c.samples.size(); ++i) {
      auto it = at.find({c.samples.px[i], c.samples.py[i]});
      ASSERT_NE(it, at.end()) << c.name << " sample " << i;
      const size_t j = it->second;
      for (int k = 0; k < 3; ++k) EXPECT_EQ(r.nrm_obj[k][j], c.samples.nrm_obj[k][i]) << c.name << " sample " << i;
      // Eye positions: x and y within a thousandth of a pixel, depth to float precision.
      const dvec3 vr(s.eyeFromObject * dvec4(r.pos_obj[0][j], r.pos_obj[1][j], r.pos_obj[2][j], 1.0));
      const dvec3 vc(s.eyeFromObject * dvec4(c.samples.pos_obj[0][i], c.samples.pos_obj[1][i], c.samples.pos_obj[2][i], 1.0));
      const double px_x = 2.0 / (s.width * s.clipFromEye[0][0]), px_y = 2.0 / (s.height * s.clipFromEye[1][1]);
      EXPECT_LE(std::abs(vr.x - vc.x), 1e-3 * px_x) << c.name << " sample " << i;
      EXPECT_LE(std::abs(vr.y - vc.y), 1e-3 * px_y) << c.name << " sample " << i;
      EXPECT_LE(std::abs(vr.z - vc.z), 4 * FLT_EPSILON * std::abs(vc.z) + 1e3 * FLT_EPSILON * (px_x + px_y) + FLT_MIN)
          << c.name << " sample " << i;
      for (int k = 0; k < 4; ++k) EXPECT_EQ(r.color[k][j], c.samples.color[k][i]) << c.name;
      EXPECT_EQ(r.front_facing[j], c.samples.front_facing[i]) << c.name;
    }
  }
  EXPECT_GE(replayable, 25u);
  fs::remove_all(dir);
}

// The checked-in scenes/stability files are what the catalogue writes.
TEST(StabilityScenes, CheckedInFilesAreCurrent) {
  const fs::path dir = fs::path(GLP_SOURCE_DIR) / "scenes" / "stability";
  for (const Case& c : cat()) {
    if (!c.replayable) continue;
    const auto [scene, mesh] = sceneFiles(c, "meshes/" + c.name + ".json");
    std::ifstream fs_(dir / (c.name + ".json")), fm(dir / "meshes" / (c.name + ".json"));
    ASSERT_TRUE(fs_ && fm) << (dir / (c.name + ".json")) << " is missing: run `glparity stability --write-scenes "
                           << dir.string() << "`";
    std::stringstream a, b;
    a << fs_.rdbuf();
    b << fm.rdbuf();
    EXPECT_EQ(a.str(), scene) << c.name << " is stale: run `glparity stability --write-scenes " << dir.string() << "`";
    EXPECT_EQ(b.str(), mesh) << c.name;
  }
}

}  // namespace
}  // namespace glp::stability
