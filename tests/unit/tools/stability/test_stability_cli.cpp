// `glparity stability`, the command: JSON, plots and tables, the whole catalogue with the
// default evaluators, the planted unguarded pow, bad input.
#include <gtest/gtest.h>

#include "cli_run.hpp"
#include "gl/backend_glsl.hpp"
#include "gl_skip.hpp"

#include "tools/stability/stability.hpp"
#include "tools/stability/stability_test_util.hpp"

namespace glp::stability {
namespace {

using namespace test_util;

std::string runCli(const std::string& args, int* status) {
  const test::CliRun r = test::glparity(args);
  *status = r.code;
  return r.out;
}

TEST(StabilityCli, WritesJsonPlotsAndTables) {
  const fs::path dir = tempDir("cli");
  int st = -1;
  const std::string out = runCli("stability --backends reference-float --cases 'shininess-*,magnitude-position' --out '" +
                                     dir.string() + "' --json '" + (dir / "s.json").string() + "'",
                                 &st);
  EXPECT_EQ(st, 0) << out;
  EXPECT_NE(out.find("shininess-0"), std::string::npos) << out;
  std::ifstream f(dir / "s.json");
  ASSERT_TRUE(f);
  const nlohmann::json j = nlohmann::json::parse(f);
  EXPECT_EQ(j["kind"], "stability");
  EXPECT_EQ(j["schema_version"], stability::kStabilityJsonSchemaVersion);
  EXPECT_EQ(j["cases"].size(), 7u);
  EXPECT_EQ(j["verdicts"]["shininess-1"]["reference-float"], "ok");
  EXPECT_TRUE(fs::exists(dir / "stability" / "plots" / "error_vs_shininess.dat"));
  EXPECT_TRUE(fs::exists(dir / "stability" / "plots" / "error_vs_position_magnitude.gp"));
  EXPECT_TRUE(fs::exists(dir / "stability" / "magnitude-position.tsv"));
  EXPECT_NE(out.find("plot"), std::string::npos) << "a line about the plots (PNG or why not)";
  fs::remove_all(dir);
}

// The whole catalogue with the default evaluators, as CI runs it: the reference agrees
// with itself (exit 0) and the verdicts whose behaviour is known come out.
TEST(StabilityCli, WholeCatalogueWithTheDefaultEvaluators) {
  {
    GlslOptions o;
    GlslBackend probe(o, "llvmpipe");
    if (auto why = probe.unavailableReason()) GLP_SKIP_WITHOUT_GL("glsl on llvmpipe unavailable: " << *why);
  }
  const fs::path dir = tempDir("whole");
  int st = -1;
  const std::string out =
      runCli("stability --no-cost --out '" + dir.string() + "' --json '" + (dir / "s.json").string() + "'", &st);
  EXPECT_EQ(st, 0) << out;
  std::ifstream f(dir / "s.json");
  ASSERT_TRUE(f) << out;
  const nlohmann::json j = nlohmann::json::parse(f);
  ASSERT_GE(j["cases"].size(), 30u);
  for (const auto& c : j["cases"]) {
    const auto& r = c["reference"]["max_rel_diff_double_vs_long_double"];
    ASSERT_TRUE(r.is_number()) << c["name"];
    EXPECT_LE(r.get<double>(), constants::kReferenceAgreement) << c["name"];
  }
  const auto& v = j["verdicts"];
  const std::string ff = v["shininess-0"].contains("ff-osmesa-llvmpipe") ? "ff-osmesa-llvmpipe" : "ff-egl-llvmpipe";
  if (v["shininess-0"].contains(ff) && v["shininess-0"][ff] != "skip") {
    EXPECT_EQ(v["shininess-0"][ff], "ok");
    EXPECT_EQ(v["shininess-0-attenuated"][ff], "deviation");
    for (const auto& c : j["cases"])
      if (c["name"] == "shininess-0-attenuated")
        for (const auto& e : c["evaluators"])
          if (e["id"] == ff) {
            EXPECT_EQ(e["deviation_names"], nlohmann::json::array({"mesa-ff-shininess0-lit-exponent"}));
          }
  }
  for (const char* c : {"magnitude-position", "magnitude-light-position", "magnitude-light-direction", "vertex-at-light"}) {
    const std::string plain = v[c]["glsl-vertex-llvmpipe"], robust = v[c]["glsl-vertex-robust-llvmpipe"];
    EXPECT_TRUE(plain == "unstable" || plain == "non-finite") << c << ": " << plain;
    EXPECT_EQ(robust, "ok") << c;
  }
  EXPECT_EQ(v["shininess-128"]["reference-float"], "ok");
  EXPECT_EQ(v["spot-direction-zero"]["glsl-vertex-llvmpipe"], "undefined");
  ASSERT_FALSE(j["robust"].empty());
  const auto& rp = j["robust"][0];
  EXPECT_EQ(rp["plain"], "glsl-vertex-llvmpipe");
  EXPECT_TRUE(rp["regressed"].empty()) << rp.dump();
  EXPECT_GE(rp["repaired"].size(), 4u) << rp.dump();
  fs::remove_all(dir);
}

// The planted unguarded pow is selectable like every planted bug (`glparity backends`
// lists it), and `stability` reports it as the named llvmpipe deviation while the
// shipped GLSL is ok on the same case.
TEST(StabilityCli, PlantedUnguardedPowIsTheNamedLlvmpipeDeviation) {
  {
    GlslOptions o;
    GlslBackend probe(o, "llvmpipe");
    if (auto why = probe.unavailableReason()) GLP_SKIP_WITHOUT_GL("glsl on llvmpipe unavailable: " << *why);
  }
  int st = -1;
  const std::string listing = runCli("backends", &st);
  EXPECT_NE(listing.find("unguarded-pow"), std::string::npos) << listing;
  const fs::path dir = tempDir("unguarded");
  const std::string out = runCli("stability --backends glsl-vertex-llvmpipe+bug-unguarded-pow,glsl-vertex-llvmpipe "
                                 "--cases shininess-0 --no-images --no-cost --json '" + (dir / "s.json").string() + "'",
                                 &st);
  EXPECT_EQ(st, 0) << out;
  std::ifstream f(dir / "s.json");
  ASSERT_TRUE(f) << out;
  const nlohmann::json j = nlohmann::json::parse(f);
  EXPECT_EQ(j["verdicts"]["shininess-0"]["glsl-vertex-llvmpipe+bug-unguarded-pow"], "deviation") << out;
  EXPECT_EQ(j["verdicts"]["shininess-0"]["glsl-vertex-llvmpipe"], "ok") << out;
  bool named = false;
  for (const auto& c : j["cases"])
    for (const auto& e : c["evaluators"])
      if (e["id"] == "glsl-vertex-llvmpipe+bug-unguarded-pow")
        for (const auto& n : e["deviation_names"]) named = named || n == "llvmpipe-pow-0-0";
  EXPECT_TRUE(named) << out;
  EXPECT_NE(out.find("known deviation: llvmpipe-pow-0-0"), std::string::npos) << out;
  fs::remove_all(dir);
}

TEST(StabilityCli, BadCaseGlobIsBadInput) {
  int st = -1;
  runCli("stability --backends reference-float --cases no-such-case --no-images", &st);
  EXPECT_EQ(st, 2);
}

}  // namespace
}  // namespace glp::stability
