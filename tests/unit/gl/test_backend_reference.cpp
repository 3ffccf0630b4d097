// The reference in other precisions as ordinary evaluators: reference-long-double is
// added in src/gl/ alone (its class, its registration among the opt-in evaluators), and
// the check, the report and the selection take it like any other.
#include <gtest/gtest.h>

#include "core/scene.hpp"
#include "gl/selection.hpp"
#include "judge/check.hpp"
#include "report/report.hpp"

namespace glp {
namespace {

std::string defaultScene() { return std::string(GLP_SOURCE_DIR) + "/scenes/default.json"; }

TEST(ReferenceLongDouble, IsOptInAndPassesEveryTermOfTheDefaultScene) {
  for (const auto& b : selectBackends("").backends) EXPECT_NE(b->id(), "reference-long-double");
  BackendSelection sel = selectBackends("reference-long-double");
  ASSERT_EQ(sel.backends.size(), 1u);
  Backend& b = *sel.backends[0];
  EXPECT_EQ(b.kind(), EvaluatorKind::Reference);
  EXPECT_EQ(b.description(), "reference evaluator (C++, long double)");
  const std::vector<Scene> scenes = loadSceneFile(defaultScene());
  ASSERT_FALSE(scenes.empty());
  for (const Scene& s : scenes) {
    const CaseResult cr = checkScene(s, {&b}, CheckOptions{});
    ASSERT_EQ(cr.backends.size(), 1u);
    EXPECT_EQ(cr.backends[0].status, Outcome::Pass) << s.name;
    EXPECT_EQ(cr.backends[0].kind, EvaluatorKind::Reference);
    size_t compared = 0;
    for (const TermComparison& t : cr.results) {
      EXPECT_EQ(t.status, Outcome::Pass) << s.name << " " << t.term.label() << ": " << t.reason;
      ++compared;
    }
    EXPECT_GT(compared, 0u);
  }
}

TEST(ReferenceLongDouble, AppearsInTheJsonUnderItsId) {
  BackendSelection sel = selectBackends("reference-long-double");
  const std::vector<Scene> scenes = loadSceneFile(defaultScene());
  std::vector<CaseResult> cases{checkScene(scenes.at(0), {sel.backends[0].get()}, CheckOptions{})};
  const nlohmann::json j = toJson(cases);
  ASSERT_EQ(j.at("backends").size(), 1u);
  EXPECT_EQ(j["backends"][0]["id"], "reference-long-double");
  EXPECT_EQ(j["backends"][0]["status"], "pass");
  EXPECT_EQ(j["status"], "pass");
}

}  // namespace
}  // namespace glp
