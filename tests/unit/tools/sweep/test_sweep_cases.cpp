// The case tree of `glparity sweep`: names, the pairwise covering array, random states
// (deterministic, valid), selection and sharding. No GL needed.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>

#include <gtest/gtest.h>

#include "tools/sweep/cases.hpp"
#include "core/errors.hpp"
#include "core/scene_write.hpp"

namespace glp::cases {
namespace {

namespace fs = std::filesystem;

std::vector<Case> catalogue(size_t random = 0, uint64_t seed = 1) {
  CatalogueOptions o;
  o.random = random;
  o.seed = seed;
  return buildCatalogue(o);
}

TEST(SweepCases, NamesAreDottedLowercaseUniqueAndCoverTheFamilies) {
  const std::vector<Case> all = catalogue(20, 5);
  std::set<std::string> names;
  const std::regex ok("[a-z0-9_-]+(\\.[a-z0-9_-]+)+");
  std::map<std::string, size_t> roots;
  for (const Case& c : all) {
    EXPECT_TRUE(std::regex_match(c.name, ok)) << c.name;
    EXPECT_TRUE(names.insert(c.name).second) << "duplicate " << c.name;
    ++roots[c.name.substr(0, c.name.find('.'))];
  }
  EXPECT_GT(roots["corpus"], 40u);   // tests/scenes and scenes/default.json's variants
  EXPECT_GT(roots["lighting"], 50u);
  EXPECT_GT(roots["pairwise"], 20u);
  EXPECT_EQ(roots["random"], 20u);
  for (const char* n : {"lighting.spot.cutoff_edge.exp128", "lighting.spot.cutoff.c15", "lighting.two_side.on",
                        "corpus.spot_cutoff_15", "corpus.default.blinn-23", "corpus.variants.shiny", "random.s5.00019"})
    EXPECT_TRUE(names.count(n)) << n;
  EXPECT_FALSE(names.count("corpus.bunny")) << "scenes/bunny.json is a mesh, not a scene";
}

TEST(SweepCases, GroupsAreTheFirstComponents) {
  EXPECT_EQ(groupOf("lighting.spot.cutoff.c15"), "lighting.spot");
  EXPECT_EQ(groupOf("lighting.baseline"), "lighting");
  EXPECT_EQ(groupOf("random.s7.00017"), "random.s7");
  EXPECT_EQ(groupOf("corpus.directional"), "corpus");
  EXPECT_EQ(groupOf("corpus.variants.shiny", 1), "corpus");
}

/// Every pair of levels of every two features is in some row.
void expectCovers(const std::vector<std::vector<int>>& rows, const std::vector<int>& counts) {
  for (size_t a = 0; a < counts.size(); ++a)
    for (size_t b = a + 1; b < counts.size(); ++b)
      for (int la = 0; la < counts[a]; ++la)
        for (int lb = 0; lb < counts[b]; ++lb) {
          bool seen = false;
          for (const auto& r : rows) seen = seen || (r[a] == la && r[b] == lb);
          EXPECT_TRUE(seen) << "features " << a << "=" << la << " and " << b << "=" << lb << " never together";
        }
}

TEST(SweepCases, PairwiseRowsCoverEveryPairOfLevels) {
  std::vector<int> counts;
  for (const Feature& f : features()) counts.push_back(int(f.levels.size()));
  const auto rows = pairwiseRows(counts);
  expectCovers(rows, counts);
  // Far fewer than all combinations, and no fewer than the largest product of two.
  EXPECT_LE(rows.size(), 60u);
  EXPECT_GE(rows.size(), 30u);  // 6 colour-material modes x 5 attenuation levels
  EXPECT_EQ(rows, pairwiseRows(counts)) << "deterministic";
  expectCovers(pairwiseRows({2, 2, 2}), {2, 2, 2});
  expectCovers(pairwiseRows({3, 1, 4, 2}), {3, 1, 4, 2});
}

TEST(SweepCases, PairwiseCasesAreTheRowsScenes) {
  std::vector<int> counts;
  for (const Feature& f : features()) counts.push_back(int(f.levels.size()));
  const auto rows = pairwiseRows(counts);
  std::vector<Case> pw;
  for (Case& c : catalogue())
    if (c.name.rfind("pairwise.", 0) == 0) pw.push_back(std::move(c));
  ASSERT_EQ(pw.size(), rows.size());
  const GeneratedScene g = generatedScene(rows[3], 64);
  EXPECT_EQ(pw[3].mesh, g.mesh);
  EXPECT_EQ(sceneDifference(pw[3].scene, buildScene(g, "pairwise.003")), "");
  EXPECT_NE(sceneDifference(pw[3].scene, buildScene(generatedScene(rows[4], 64), "pairwise.004")), "");
}

TEST(SweepCases, RandomStatesAreDeterministicPerSeedAndCase) {
  const auto a = randomCases(42, 50, 64), b = randomCases(42, 50, 64), c = randomCases(43, 50, 64);
  const auto longer = randomCases(42, 200, 64);
  size_t differ = 0;
  for (size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(sceneDifference(a[k].scene, b[k].scene), "") << k;
    EXPECT_EQ(a[k].mesh, b[k].mesh) << k;
    EXPECT_EQ(sceneDifference(a[k].scene, longer[k].scene), "") << "case " << k << " must not depend on the count";
    EXPECT_EQ(a[k].name, longer[k].name);
    differ += sceneDifference(a[k].scene, c[k].scene) != "";
  }
  EXPECT_EQ(differ, a.size()) << "another seed gives other states";
}

TEST(SweepCases, EveryGeneratedCaseIsAValidScene) {
  // Whole families plus a few hundred random states: GL would accept every one.
  std::vector<Case> all;
  for (Case& c : catalogue(400, 1))
    if (c.origin.empty()) all.push_back(std::move(c));
  size_t lights_total = 0, two_side = 0, cm = 0, spots = 0, w_other = 0, s0 = 0;
  size_t cw = 0, centre = 0, ubyte = 0, points = 0;
  for (const Case& c : all) {
    Scene s;
    ASSERT_NO_THROW(s = materialize(c)) << c.name;
    EXPECT_EQ(s.name, c.name);
    cw += s.state.front_face_cw;
    centre += s.sample_at_center;
    ubyte += s.state.color_type == AttribType::UnsignedByte;
    points += s.mesh.point_size > 0;
    for (const Light& l : s.state.lights) {
      lights_total += l.enabled;
      spots += l.enabled && l.spot_cutoff != 180;
      w_other += l.enabled && l.position.w != 0 && l.position.w != 1;
    }
    two_side += s.state.model.two_side;
    cm += s.state.color_material.enabled;
    s0 += s.state.front.shininess == 0;
  }
  // The random states reach the whole space, edges included.
  EXPECT_GT(lights_total, all.size());
  EXPECT_GT(two_side, all.size() / 4);
  EXPECT_GT(cm, all.size() / 4);
  EXPECT_GT(spots, all.size() / 4);
  EXPECT_GT(w_other, 20u);
  EXPECT_GT(s0, 20u);
  // The vertex inputs (docs/vertex-inputs.md): of the 400 random states about 30 % draw
  // glFrontFace(GL_CW), 30 % centre samples, 20 % ubyte colours and 10 % points.
  EXPECT_GT(cw, 60u);
  EXPECT_GT(centre, 60u);
  EXPECT_GT(ubyte, 40u);
  EXPECT_GT(points, 15u);
}

TEST(SweepCases, GeneratedScenesReadBackThroughTheOneWriterAndReader) {
  // The Scene a generated case carries, written by sceneToJson (as its reproducer is)
  // and read by parseScene, is the same Scene: every value the generator set is the
  // float GL receives, and every matrix is the one the reader derives from the same
  // mesh. And the text is a fixed point: writing what was read gives the same text.
  size_t lighting = 0, pairwise = 0, random = 0;
  for (const Case& c : catalogue(300, 1)) {
    if (!c.origin.empty()) continue;
    lighting += c.name.rfind("lighting.", 0) == 0;
    pairwise += c.name.rfind("pairwise.", 0) == 0;
    random += c.name.rfind("random.", 0) == 0;
    const nlohmann::json written = sceneToJson(c.scene, c.mesh);
    std::vector<Scene> back;
    ASSERT_NO_THROW(back = parseScene(written.dump(), c.name + ".json")) << c.name << ": " << written.dump();
    ASSERT_EQ(back.size(), 1u) << c.name;
    EXPECT_EQ(sceneDifference(c.scene, back[0]), "") << c.name << ": " << written.dump();
    EXPECT_EQ(sceneToJson(back[0], c.mesh).dump(), written.dump()) << c.name;
  }
  EXPECT_GT(lighting, 50u);
  EXPECT_GT(pairwise, 20u);
  EXPECT_EQ(random, 300u);
}

TEST(SweepCases, CorpusCasesAreTheReadersScenesWithTheirMeshObjects) {
  // A corpus file is read once by the one reader; each variant is one case, and the
  // mesh object (what a reproducer names) is the variant's, with an absolute path.
  std::map<std::string, const Case*> by_name;
  const std::vector<Case> all = catalogue();
  for (const Case& c : all) by_name[c.name] = &c;
  const std::string variants_file = std::string(GLP_SOURCE_DIR) + "/tests/scenes/variants.json";
  const std::vector<Scene> scenes = loadSceneFile(variants_file);
  ASSERT_GT(scenes.size(), 1u);
  for (const Scene& s : scenes) {
    const std::string name = "corpus.variants." + nameComponent(variantName(s));
    ASSERT_TRUE(by_name.count(name)) << name;
    const Case& c = *by_name[name];
    EXPECT_EQ(c.origin, variants_file);
    EXPECT_EQ(sceneDifference(c.scene, s), "") << name;
    EXPECT_EQ(c.scene.name, name);
    const std::vector<Scene> back = parseScene(sceneToJson(c.scene, c.mesh).dump(), name + ".json");
    EXPECT_EQ(sceneDifference(c.scene, back.at(0)), "") << name;
  }
  for (const Case& c : all) {
    if (c.origin.empty() || !c.mesh.contains("path")) continue;
    EXPECT_TRUE(fs::path(c.mesh["path"].get<std::string>()).is_absolute()) << c.name;
  }
}

TEST(SweepCases, SelectionByGlobsAndCaseList) {
  const std::vector<Case> all = catalogue();
  auto names = [](const std::vector<Case>& v) {
    std::vector<std::string> n;
    for (const Case& c : v) n.push_back(c.name);
    return n;
  };
  const auto spot = names(selectCases(all, {"lighting.spot.*"}, {"*exp0"}, ""));
  ASSERT_FALSE(spot.empty());
  for (const auto& n : spot) {
    EXPECT_EQ(n.rfind("lighting.spot.", 0), 0u) << n;
    EXPECT_NE(n.substr(n.size() - 4), "exp0");
  }
  const fs::path list = fs::temp_directory_path() / ("glparity-cases-" + std::to_string(::getpid()) + ".txt");
  {
    std::ofstream f(list);
    f << "# a case list\ncorpus.directional\n  pairwise.00*   # globs too\n";
  }
  const auto listed = names(selectCases(all, {}, {}, list.string()));
  EXPECT_EQ(listed.front(), "corpus.directional");
  EXPECT_EQ(listed.size(), 1u + 10u);
  {
    std::ofstream f(list);
    f << "corpus.no_such_case\n";
  }
  EXPECT_THROW(selectCases(all, {}, {}, list.string()), InputError);
  fs::remove(list);
}

TEST(SweepCases, ShardsCoverEveryCaseExactlyOnce) {
  const std::vector<Case> all = catalogue(37, 2);
  for (size_t n : {1u, 2u, 3u, 7u}) {
    std::map<std::string, int> seen;
    for (size_t i = 0; i < n; ++i)
      for (const Case& c : shardCases(all, i, n)) ++seen[c.name];
    EXPECT_EQ(seen.size(), all.size()) << n << " shards";
    for (const auto& [name, count] : seen) EXPECT_EQ(count, 1) << name << " in " << n << " shards";
  }
  EXPECT_THROW(shardCases(all, 2, 2), InputError);
  EXPECT_THROW(shardCases(all, 0, 0), InputError);
}

}  // namespace
}  // namespace glp::cases
