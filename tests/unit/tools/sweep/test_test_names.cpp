// tools/sweep/test_names.hpp: the gtest names of glparity-cases. Every case x evaluator gets a name
// of [A-Za-z0-9_] only, unique, that gives back its case and evaluator; the encoding is
// one to one over any text. No GL needed.
#include <set>

#include <gtest/gtest.h>

#include "tools/sweep/test_names.hpp"
#include "gl/selection.hpp"
#include "tools/sweep/cases.hpp"

namespace glp::cases {
namespace {

bool gtestSafe(const std::string& s) {
  return !s.empty() && s.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_") ==
                           std::string::npos;
}

std::vector<std::string> everyEvaluatorId() {
  std::vector<std::string> ids;
  for (const auto& b : makeAllBackends()) ids.push_back(b->id());
  for (const auto& b : makeOptInBackends()) ids.push_back(b->id());
  for (const std::string& bug : plantedBugNames()) ids.push_back("glsl-vertex-llvmpipe+bug-" + bug);
  // Ids with an argument: a user's shader by any name, an EGL device by its path.
  ids.push_back("user-glsl:correct");
  ids.push_back("user-glsl:My Shader.v2");
  ids.push_back("ff-egl-device:/dev/dri/renderD128");
  ids.push_back("ff-egl-device:EGL_EXT_device_drm#0");
  return ids;
}

TEST(CaseNames, TheDocumentedExamples) {
  EXPECT_EQ(testNameOf("lighting.spot.cutoff_edge.exp128", "ff-osmesa-llvmpipe").full(),
            "Lighting_Spot.cutoff_edge_Exp128__ffOsmesaLlvmpipe");
  EXPECT_EQ(testNameOf("corpus.default.phong-23", "glsl-vertex-llvmpipe").full(),
            "Corpus_Default.phongZ23__glslVertexLlvmpipe");
  EXPECT_EQ(testNameOf("pairwise.017", "reference-float").full(), "Pairwise.017__referenceFloat");
  EXPECT_EQ(encodePart("user-glsl:x"), "userGlslZZ3Ax");
  EXPECT_EQ(encodePart("a__b_"), "a_ZZ5FbZZ5F") << "never two '_' in a row, never one last";
}

TEST(CaseNames, EveryCaseOnEveryEvaluatorIsUniqueSafeAndGivesItsPairBack) {
  CatalogueOptions co;
  co.random = 300;
  co.seed = 7;
  std::vector<Case> all = buildCatalogue(co);
  const std::vector<std::string> ids = everyEvaluatorId();
  ASSERT_GT(all.size(), 400u);
  std::set<std::string> seen;
  size_t n = 0;
  for (const Case& c : all)
    for (const std::string& id : ids) {
      const TestName t = testNameOf(c.name, id);
      ++n;
      ASSERT_TRUE(gtestSafe(t.suite)) << t.suite;
      ASSERT_TRUE(gtestSafe(t.test)) << t.test;
      EXPECT_NE(t.suite.rfind("DISABLED_", 0), 0u) << "gtest would not run it";
      EXPECT_NE(t.test.rfind("DISABLED_", 0), 0u) << "gtest would not run it";
      ASSERT_TRUE(seen.insert(t.full()).second) << t.full() << " twice (" << c.name << ", " << id << ")";
      const std::optional<CaseAndEvaluator> back = parseTestName(t.full());
      ASSERT_TRUE(back) << t.full();
      EXPECT_EQ(back->case_name, c.name);
      EXPECT_EQ(back->evaluator, id);
    }
  EXPECT_EQ(seen.size(), n);
}

TEST(CaseNames, TheEncodingIsOneToOneOverAnyText) {
  // Every string of up to 4 characters over the characters that matter (the separators,
  // the letters next to the escapes, digits, upper case, ':' and '+'), then longer random ones.
  const std::string alphabet = "._-ayzZA09:+ ";
  std::vector<std::string> texts = {""};
  for (size_t len = 1; len <= 4; ++len) {
    const size_t before = texts.size();
    for (size_t k = 0; k < before; ++k)
      if (texts[k].size() == len - 1)
        for (char c : alphabet) texts.push_back(texts[k] + c);
  }
  Rng rng(11);
  for (int k = 0; k < 20000; ++k) {
    std::string s;
    const size_t len = rng.below(16);
    for (size_t i = 0; i < len; ++i) s += char(rng.below(2) ? alphabet[rng.below(alphabet.size())] : char(1 + rng.below(255)));
    texts.push_back(s);
  }
  std::set<std::string> codes;
  size_t distinct = 0;
  std::set<std::string> inputs;
  for (const std::string& s : texts) {
    const std::string code = encodePart(s);
    ASSERT_TRUE(code.empty() || gtestSafe(code)) << code;
    const std::optional<std::string> back = decodePart(code);
    ASSERT_TRUE(back) << code;
    ASSERT_EQ(*back, s) << code;
    if (inputs.insert(s).second) {
      ++distinct;
      codes.insert(code);
    }
  }
  EXPECT_EQ(codes.size(), distinct) << "two texts with one code";
  // Whole names over random case names and evaluators, with the separators inside, and
  // names of one component.
  for (int k = 0; k < 20000; ++k) {
    const std::string a = texts[rng.below(texts.size())], b = texts[rng.below(texts.size())],
                      e = texts[1 + rng.below(texts.size() - 1)];
    // A case name's first and last components are never empty (test_names.hpp).
    const std::string name = "c" + a + (k % 3 ? "." + b : "") + "z";
    if (e.empty()) continue;  // an evaluator id is never empty
    const TestName t = testNameOf(name, e);
    const std::optional<CaseAndEvaluator> back = parseTestName(t.suite, t.test);
    ASSERT_TRUE(back) << t.full() << " of (" << name << ", " << e << ")";
    EXPECT_EQ(back->case_name, name);
    EXPECT_EQ(back->evaluator, e);
  }
}

TEST(CaseNames, OtherSpellingsAreNoTestName) {
  EXPECT_FALSE(parseTestName("lighting_Spot.exp__ffOsmesaLlvmpipe")) << "the suite's first letter is upper case";
  EXPECT_FALSE(parseTestName("Lighting_Spot.exp128")) << "no evaluator";
  EXPECT_FALSE(parseTestName("Lighting.spot_Exp128__ffOsmesaLlvmpipe")) << "lighting.spot is the group, not lighting";
  EXPECT_FALSE(parseTestName("Lighting_Spot.a__bZZ5")) << "a cut escape";
  EXPECT_FALSE(decodePart("a__b")) << "encodePart writes a_ZZ5Fb";
  EXPECT_FALSE(decodePart("ZZ61")) << "encodePart writes 'a' as itself";
  EXPECT_FALSE(parseTestName("NoDot"));
}

}  // namespace
}  // namespace glp::cases
