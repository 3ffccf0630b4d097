// Scene -> JSON -> parseScene gives back the same scene (the reproducers of a sweep).
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "tools/sweep/cases.hpp"
#include "core/scene_write.hpp"

namespace glp {
namespace {

namespace fs = std::filesystem;

Scene reread(const Scene& s, const nlohmann::json& mesh) {
  const std::vector<Scene> back = parseScene(sceneToJson(s, mesh).dump(), "reread.json");
  EXPECT_EQ(back.size(), 1u);
  return back.at(0);
}

TEST(SweepSceneWrite, EveryCaseReadsBackAsTheSameScene) {
  cases::CatalogueOptions o;
  o.random = 300;
  o.seed = 11;
  size_t n = 0;
  for (const cases::Case& c : cases::buildCatalogue(o)) {
    const Scene s = cases::materialize(c);
    EXPECT_EQ(sceneDifference(s, reread(s, c.mesh)), "") << c.name;
    ++n;
  }
  EXPECT_GT(n, 400u);
}

TEST(SweepSceneWrite, DifferencesAreFound) {
  cases::CatalogueOptions o;
  const std::vector<cases::Case> all = cases::buildCatalogue(o);
  const Scene a = cases::materialize(all.at(0));
  Scene b = a;
  EXPECT_EQ(sceneDifference(a, b), "");
  b.state.lights[3].spot_exponent = 2;
  EXPECT_EQ(sceneDifference(a, b), "light 3");
  b = a;
  b.state.back.shininess += 1;
  EXPECT_EQ(sceneDifference(a, b), "back material");
  b = a;
  b.eyeFromObject[3][0] += 1e-9;
  EXPECT_EQ(sceneDifference(a, b), "modelview (eyeFromObject)");
  b = a;
  b.mesh.normals.at(5).x = -b.mesh.normals.at(5).x + 1;
  EXPECT_EQ(sceneDifference(a, b), "mesh normal 5");
}

TEST(SweepSceneWrite, AMeshWithoutASpecGoesThroughAMeshFile) {
  // A mesh no built-in type makes: written with meshToJson and named by path.
  std::vector<Scene> s = parseScene(R"({"mesh": {"type": "sphere", "level": 3, "colors": "normal",
                                        "normal_length": 1.7, "cut_above_z": 0.2},
                                        "image": {"width": 24, "height": 16}, "lights": [{}]})",
                                    "m.json");
  const fs::path dir = fs::temp_directory_path() / ("glparity-scene-write-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  {
    std::ofstream f(dir / "mesh.json");
    f << meshToJson(s.at(0).mesh).dump();
  }
  const nlohmann::json mesh = {{"type", "file"}, {"path", (dir / "mesh.json").string()}};
  EXPECT_EQ(sceneDifference(s.at(0), reread(s.at(0), mesh)), "");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace glp
