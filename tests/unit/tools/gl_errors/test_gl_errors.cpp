// GL error parity (`glparity run --gl-errors`): the catalogue of values GL
// refuses, the reference's validation of the same values, and each fixed-function
// evaluator raising the error GL 2.1 names while leaving its state unchanged.
#include <GL/gl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "cli_run.hpp"
#include <nlohmann/json.hpp>

#include "tools/gl_errors/gl_errors.hpp"
#include "gl_skip.hpp"
#include "gl/selection.hpp"

namespace glp {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

TEST(GlErrorCatalogue, CoversEveryRefusedValueRuleWithItsBoundaries) {
  const auto& cases = glErrorCatalogue();
  EXPECT_GE(cases.size(), 30u);
  std::set<std::string> names;
  // Per parameter: how many refused and how many accepted values.
  std::map<std::string, std::pair<int, int>> per_param;
  const std::regex dotted("[a-z0-9_]+(\\.[a-z0-9_+\\-]+)+");
  for (const GlErrorCase& c : cases) {
    EXPECT_TRUE(names.insert(c.name).second) << "duplicate " << c.name;
    EXPECT_TRUE(std::regex_match(c.name, dotted)) << c.name;
    EXPECT_NE(c.rule.find("GL 2.1 §"), std::string::npos) << c.name << ": " << c.rule;
    EXPECT_FALSE(c.call.empty());
    const std::string param = c.name.substr(0, c.name.rfind('.'));
    (c.expected == GL_NO_ERROR ? per_param[param].second : per_param[param].first)++;
  }
  for (const char* p : {"material.shininess", "back_material.shininess", "light.spot_exponent", "light.spot_cutoff",
                        "light.constant_attenuation", "light.linear_attenuation", "light.quadratic_attenuation"}) {
    ASSERT_TRUE(per_param.count(p)) << p;
    EXPECT_GE(per_param[p].first, 2) << p << " needs refused values";
  }
  // The valid boundaries are sent too: 0 and 128 for exponents, 0, 90 and 180 for the cutoff.
  for (const char* n : {"material.shininess.0", "material.shininess.128", "light.spot_exponent.0",
                        "light.spot_exponent.128", "light.spot_cutoff.0", "light.spot_cutoff.90",
                        "light.spot_cutoff.180", "light.constant_attenuation.0"})
    EXPECT_TRUE(names.count(n)) << n;
  EXPECT_TRUE(names.count("light.index.beyond_max_lights"));
  EXPECT_TRUE(names.count("color_material.mode.shininess"));
}

TEST(GlErrorReference, TheSceneReaderRefusesExactlyWhatGlRefuses) {
  int applicable = 0;
  for (const GlErrorCase& c : glErrorCatalogue()) {
    SCOPED_TRACE(c.name);
    const GlErrorReference r = referenceValidation(c);
    EXPECT_TRUE(r.agrees) << (r.refused ? "refused: " + r.message : "accepted");
    if (!r.applicable) continue;
    ++applicable;
    EXPECT_EQ(r.refused, c.expected != GL_NO_ERROR);
    if (r.refused) {
      // The message names the field and, for a range rule, quotes it.
      EXPECT_NE(r.message.find(c.scene_pointer), std::string::npos) << r.message;
      if (c.expected == GL_INVALID_VALUE) {
        EXPECT_NE(r.message.find("GL_INVALID_VALUE"), std::string::npos) << r.message;
        EXPECT_NE(r.message.find("§2.14.2"), std::string::npos) << r.message;
      }
    }
  }
  EXPECT_GE(applicable, 30);
}

/// The fixed-function evaluators that can run here; skips (or fails under
/// GLP_REQUIRE_GL) when there is none.
class GlErrorsGl : public ::testing::Test {
 protected:
  void SetUp() override {
    sel_ = selectBackends("ff-*");
    std::string why;
    for (auto& b : sel_.backends) {
      if (auto r = b->unavailableReason()) why += b->id() + ": " + *r + "; ";
      else available_.push_back(b.get());
    }
    if (available_.empty()) GLP_SKIP_WITHOUT_GL("no fixed-function evaluator can run here: " << why);
    if (std::getenv("GLP_REQUIRE_GL")) {
      ASSERT_EQ(available_.size(), sel_.backends.size()) << why;
    }
  }
  BackendSelection sel_;
  std::vector<Backend*> available_;
};

TEST_F(GlErrorsGl, EveryEvaluatorRaisesTheNamedErrorAndKeepsItsState) {
  const GlErrorReport rep = checkGlErrors(available_);
  ASSERT_EQ(rep.backends.size(), available_.size());
  ASSERT_EQ(rep.results.size(), rep.cases.size() * available_.size());
  for (size_t i = 0; i < rep.backends.size(); ++i) {
    EXPECT_NE(rep.renderers[i].find("pipe"), std::string::npos) << rep.renderers[i];
    for (size_t k = 0; k < rep.cases.size(); ++k) {
      const GlErrorCase& c = rep.cases[k];
      const GlErrorResult& r = rep.results[i * rep.cases.size() + k];
      SCOPED_TRACE(r.backend + " " + c.name);
      EXPECT_EQ(r.status, Outcome::Pass) << r.reason;
      EXPECT_EQ(r.setup_error, unsigned(GL_NO_ERROR));
      EXPECT_EQ(r.error, c.expected) << glErrorName(r.error);
      EXPECT_EQ(r.further_errors, 0u);
      EXPECT_TRUE(r.state_ok);
      if (c.expected != GL_NO_ERROR) EXPECT_EQ(r.after, r.before);
      else EXPECT_EQ(float(r.after), float(c.probe.call.value));
    }
  }
  EXPECT_TRUE(rep.pass());
}

TEST_F(GlErrorsGl, AWrongExpectationIsReportedAsAFailure) {
  // The checker itself: a refused value declared valid, and a valid value declared
  // refused, must both come out as failures naming what GL did.
  GlErrorCase refused, valid;
  for (const GlErrorCase& c : glErrorCatalogue()) {
    if (c.name == "light.spot_cutoff.between_90_and_180") refused = c;
    if (c.name == "light.spot_cutoff.90") valid = c;
  }
  ASSERT_FALSE(refused.name.empty());
  ASSERT_FALSE(valid.name.empty());
  refused.expected = GL_NO_ERROR;
  valid.expected = GL_INVALID_VALUE;
  const GlErrorReport rep = checkGlErrors({available_.front()}, {refused, valid});
  ASSERT_EQ(rep.results.size(), 2u);
  EXPECT_EQ(rep.results[0].status, Outcome::Fail);
  EXPECT_NE(rep.results[0].reason.find("raised GL_INVALID_VALUE, expected GL_NO_ERROR"), std::string::npos)
      << rep.results[0].reason;
  EXPECT_NE(rep.results[0].reason.find("the state is 45"), std::string::npos) << rep.results[0].reason;
  EXPECT_EQ(rep.results[1].status, Outcome::Fail);
  EXPECT_NE(rep.results[1].reason.find("raised GL_NO_ERROR, expected GL_INVALID_VALUE"), std::string::npos)
      << rep.results[1].reason;
  EXPECT_NE(rep.results[1].reason.find("the state changed from 45 to 90"), std::string::npos)
      << rep.results[1].reason;
  // And the reference disagrees with both wrong expectations.
  EXPECT_FALSE(rep.reference[0].agrees);
  EXPECT_FALSE(rep.reference[1].agrees);
  EXPECT_FALSE(rep.pass());
}

TEST(GlErrors, GlslEvaluatorsAreNotProbed) {
  BackendSelection sel = selectBackends("glsl-vertex-llvmpipe,reference-float");
  std::vector<Backend*> b;
  for (auto& x : sel.backends) b.push_back(x.get());
  const GlErrorReport rep = checkGlErrors(b);
  EXPECT_TRUE(rep.backends.empty());
  EXPECT_TRUE(rep.results.empty());
  ASSERT_EQ(rep.not_probed.size(), 1u);
  EXPECT_NE(rep.not_probed[0].find("glsl-vertex-llvmpipe"), std::string::npos);
}

using CliResult = test::CliRun;
using test::glparity;

class GlErrorsCli : public GlErrorsGl {};

TEST_F(GlErrorsCli, WritesTheTableAndJsonAndExitsZero) {
  const fs::path dir = fs::temp_directory_path() / ("glparity-gl-errors-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path js = dir / "gl-errors.json";
  const CliResult r = glparity("run --gl-errors --backends ff-osmesa-llvmpipe --json '" + js.string() + "'");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("light.spot_cutoff.between_90_and_180"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("status: pass"), std::string::npos) << r.out;
  std::ifstream in(js);
  ASSERT_TRUE(in.good());
  const json j = json::parse(in);
  EXPECT_EQ(j.at("kind"), "gl-errors");
  EXPECT_EQ(j.at("schema_version"), kGlErrorsJsonSchemaVersion);
  EXPECT_EQ(j.at("status"), "pass");
  EXPECT_EQ(j.at("cases").size(), glErrorCatalogue().size());
  EXPECT_EQ(j.at("results").size(), glErrorCatalogue().size());
  const json& first = j.at("results").at(0);
  for (const char* k : {"case", "backend", "status", "error", "state_before", "state_after", "state_ok"})
    EXPECT_TRUE(first.contains(k)) << k;
  EXPECT_EQ(j.at("cases").at(0).at("reference").at("refused"), true);
  fs::remove_all(dir);
}

TEST(GlErrorsCliInput, SceneFilesAndShaderOnlySelectionsAreBadInput) {
  CliResult r = glparity("run --gl-errors scenes/default.json");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("takes no scene file"), std::string::npos) << r.out;
  r = glparity("run --gl-errors --backends glsl-vertex-llvmpipe");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("needs a fixed-function evaluator"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace glp
