// `run --tolerance` end to end: a bad profile, the 8-bit read-back evaluators under
// conform on the default scene and the corpus, the JSON naming the profile and each
// tolerance's derivation, and what the default selection keeps.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_run.hpp"
#include "gl/selection.hpp"
#include "gl_skip.hpp"

namespace glp {
namespace {

namespace fs = std::filesystem;
using test::glparity;

class CliTolerance : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("glparity-tol-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  bool haveGl(const std::string& id) {
    auto sel = selectBackends(id);
    auto why = sel.backends.at(0)->unavailableReason();
    if (why) reason_ = id + ": " + *why;
    return !why;
  }
  nlohmann::json readJson(const fs::path& p) {
    std::ifstream f(p);
    return nlohmann::json::parse(f);
  }
  fs::path dir_;
  std::string reason_;
};

TEST_F(CliTolerance, AnUnknownProfileIsBadInputWithTheNearestName) {
  const auto r = glparity("run --tolerance bogus --backends reference-float --json " + (dir_ / "r.json").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--tolerance"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("did you mean"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir_ / "r.json"));  // refused before any output
  const auto s = glparity("sweep --tolerance piglet --out " + (dir_ / "s").string());
  EXPECT_EQ(s.code, 2) << s.out;
  EXPECT_NE(s.out.find("did you mean 'piglit'?"), std::string::npos) << s.out;
  const auto m = glparity("run --tolerance spec --mode mesh --backends reference-float");
  EXPECT_EQ(m.code, 2) << m.out;
  EXPECT_NE(m.out.find("mesh mode judges with the strict model only"), std::string::npos) << m.out;
}

TEST_F(CliTolerance, EachProfileIsNamedWithEveryDerivationInTheJson) {
  for (const char* p : {"strict", "spec", "conform", "piglit"}) {
    SCOPED_TRACE(p);
    const fs::path j = dir_ / (std::string(p) + ".json");
    const auto r = glparity(std::string("run --backends reference-float -q --tolerance ") + p + " --json " + j.string());
    ASSERT_EQ(r.code, 0) << r.out;
    const nlohmann::json doc = readJson(j);
    EXPECT_EQ(doc.at("tolerance_profile"), p);
    const std::string model = doc.at("tolerance_model");
    if (std::string(p) != "strict") {
      EXPECT_NE(model.find(std::string("profile ") + p), std::string::npos) << model;
    }
    ASSERT_FALSE(doc.at("results").empty());
    for (const auto& res : doc.at("results")) {
      EXPECT_EQ(res.at("tolerance_profile"), p);
      const std::string d = res.at("tolerance_derivation");
      if (std::string(p) == "spec") {
        EXPECT_EQ(d.rfind("spec (u = 1e-5", 0), 0u) << d;
      }
      if (std::string(p) == "conform") {
        EXPECT_EQ(d.rfind("conform on a float read-back", 0), 0u) << d;
      }
      if (std::string(p) == "piglit") {
        EXPECT_EQ(d.rfind("piglit on a float read-back", 0), 0u) << d;
      }
      if (std::string(p) == "strict") {
        EXPECT_EQ(d.find("read-back"), std::string::npos) << d;
      }
    }
  }
}

TEST_F(CliTolerance, EightBitEvaluatorsPassTheDefaultSceneUnderConform) {
  if (!haveGl("ff-osmesa-llvmpipe-rgba8")) GLP_SKIP_WITHOUT_GL(reason_);
  const fs::path j = dir_ / "c.json";
  const auto r = glparity("run --tolerance conform --backends ff-osmesa-llvmpipe-rgba8 -q --json " + j.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json doc = readJson(j);
  EXPECT_EQ(doc.at("status"), "pass");
  EXPECT_EQ(doc.at("tolerance_profile"), "conform");
  size_t compared = 0;
  for (const auto& b : doc.at("backends")) {
    EXPECT_EQ(b.at("id"), "ff-osmesa-llvmpipe-rgba8");
    EXPECT_EQ(b.at("readback_bits"), 8);
  }
  for (const auto& res : doc.at("results")) {
    if (res.at("status") != "pass") continue;  // n/a on the Phong variant
    ++compared;
    const std::string d = res.at("tolerance_derivation");
    EXPECT_EQ(d.rfind("conform on a 8-bit read-back", 0), 0u) << d;
    EXPECT_NEAR(double(res.at("tolerance")), 1.0 / 255 + 1.0 / 8192, 1e-12) << d;
    EXPECT_EQ(res.at("tolerance_profile"), "conform");
  }
  EXPECT_EQ(compared, 8u);  // the two Blinn variants' four terms
}

TEST_F(CliTolerance, EightBitEvaluatorsUnderConformOnTheCorpusFailOnlyWithANamedDeviation) {
  if (!haveGl("ff-osmesa-llvmpipe-rgba8")) GLP_SKIP_WITHOUT_GL(reason_);
  const fs::path j = dir_ / "corpus.json";
  const std::string corpus = std::string(GLP_TEST_DIR) + "/scenes/*.json";
  const auto r = glparity("run " + corpus + " --tolerance conform --backends ff-osmesa-llvmpipe-rgba8 -q --no-images --json " +
                          j.string());
  ASSERT_TRUE(r.code == 0 || r.code == 1) << r.out;
  const nlohmann::json doc = readJson(j);
  size_t passed = 0, failed = 0;
  for (const auto& res : doc.at("results")) {
    if (res.at("status") == "pass") ++passed;
    if (res.at("status") != "fail") continue;
    ++failed;
    EXPECT_FALSE(res.at("deviation").is_null())
        << res.at("scene") << " " << res.at("label") << ": " << res.at("reason");
  }
  EXPECT_GT(passed, 100u);
  // Mesa's known deviations (docs/deviations.md) stay visible in 8 bits.
  EXPECT_GT(failed, 0u);
}

TEST_F(CliTolerance, TheDefaultSelectionAndFfGlobKeepTheFloatEvaluators) {
  for (const std::string spec : {"", "ff-*", "*"}) {
    for (auto& b : selectBackends(spec).backends) EXPECT_EQ(b->id().find("rgba8"), std::string::npos) << spec;
  }
  auto sel = selectBackends("ff-*-rgba8");
  ASSERT_FALSE(sel.backends.empty());
  for (auto& b : sel.backends) {
    EXPECT_NE(b->id().find("-rgba8"), std::string::npos);
    EXPECT_EQ(b->colorBits(), 8);
  }
  EXPECT_EQ(selectBackends("ff-osmesa-llvmpipe-rgba8").backends.size(), 1u);
}

TEST_F(CliTolerance, BackendsListsTheEightBitEvaluators) {
  if (!haveGl("ff-osmesa-llvmpipe-rgba8")) GLP_SKIP_WITHOUT_GL(reason_);
  const auto r = glparity("backends");
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* id : {"ff-osmesa-llvmpipe-rgba8", "ff-osmesa-softpipe-rgba8"}) {
    const size_t at = r.out.find(std::string(id) + " ");
    ASSERT_NE(at, std::string::npos) << r.out;
    EXPECT_EQ(r.out.compare(r.out.find_first_not_of(' ', at + std::string(id).size()), 9, "available"), 0) << r.out;
  }
  EXPECT_NE(r.out.find("not in the default selection"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace glp
