// The JSON and text reports: keys, nulls for non-light terms and non-finite
// numbers, statuses, and a text row per term × evaluator.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>

#include "report/report.hpp"

namespace glp {
namespace {

using nlohmann::json;

ref::SampleEvaluation<double> evaluation() {
  ref::SampleEvaluation<double> ev;
  ev.terms = {TermId{TermKind::Emission, -1}, TermId{TermKind::Specular, 2}, TermId{TermKind::Sum, -1}};
  ev.values = {{0.25, 0.25, 0.25, 1, 0.25, 0.25, 0.25, 1},
               {0.5, 0.5, 0.5, 1, 0, 0, 0, 1},
               {0.75, 0.75, 0.75, 1, 0.25, 0.25, 0.25, 1}};
  ev.lights = {2};
  ev.n_dot_vp = {{0.5, -0.5}};
  ev.n_dot_h = {{0.9, 0.1}};
  ev.spot_cos = {{-1, -1}};
  return ev;
}

CaseTolerance tolerances() {
  CaseTolerance tol;
  tol.terms.resize(3);
  for (auto& t : tol.terms) {
    t.abs = {1e-3, 2e-3, 3e-3, 1e-6};
    t.derivation = "test derivation";
  }
  tol.terms[2].channel_count = 4;
  tol.ambiguous.assign(3, std::vector<uint8_t>(2, 0));
  return tol;
}

/// One case: backend "good" passes, "bad" fails light2.specular (NaN at (1,0)),
/// "absent" is unavailable (skip).
CaseResult makeCase() {
  Scene scene;
  SampleSet s;
  s.width = 2;
  s.height = 1;
  s.px = {0, 1};
  s.py = {0, 0};
  const auto ev = evaluation();
  const auto tol = tolerances();
  RenderOutput out;
  for (const auto& v : ev.values) {
    out.passes.emplace_back();
    for (double x : v) out.passes.back().push_back(static_cast<float>(x));
  }
  CaseResult c;
  c.scene_name = "synthetic/v1";
  c.scene_path = "/scenes/synthetic.json";
  c.model = "blinn";
  c.samples = 2;
  c.width = 2;
  c.height = 1;
  c.reference_ms = 1.5;
  BackendStatus good;
  good.id = "good";
  good.description = "a good one";
  good.renderer = "llvmpipe (LLVM 15.0.6, 256 bits)";
  good.version = "4.5";
  good.available = true;
  good.setup_ms = 1;
  good.render_ms = 2;
  good.readback_ms = 3;
  auto r = compareEvaluator(scene, s, ev, tol, out, "good");
  good.status = overallStatus(r, "good");
  c.backends.push_back(good);
  for (auto& x : r) c.results.push_back(x);

  BackendStatus bad = good;
  bad.id = "bad";
  out.passes[1][4] = std::numeric_limits<float>::quiet_NaN();
  r = compareEvaluator(scene, s, ev, tol, out, "bad");
  bad.status = overallStatus(r, "bad");
  c.backends.push_back(bad);
  for (auto& x : r) c.results.push_back(x);

  BackendStatus absent;
  absent.id = "absent";
  absent.available = false;
  absent.reason = "no EGL device";
  r = notCompared(ev, tol, "absent", Outcome::Skip, absent.reason);
  absent.status = overallStatus(r, "absent");
  c.backends.push_back(absent);
  for (auto& x : r) c.results.push_back(x);
  return c;
}

int countNonFinite(const json& j) {
  if (j.is_number_float()) return std::isfinite(j.get<double>()) ? 0 : 1;
  int n = 0;
  if (j.is_structured())
    for (const auto& e : j) n += countNonFinite(e);
  return n;
}

bool hasKey(const json& j, const char* k) { return j.is_object() && j.contains(k); }

TEST(Report, JsonTopLevelAndBackends) {
  const CaseResult c = makeCase();
  const json j = toJson({c});
  for (const char* k : {"status", "scene", "tolerance_model", "error_scale", "cases", "backends", "results"})
    EXPECT_TRUE(hasKey(j, k)) << k;
  EXPECT_EQ(j["status"], "fail");
  EXPECT_EQ(j["scene"], "/scenes/synthetic.json");
  EXPECT_EQ(j["error_scale"], errorScaleDescription());
  ASSERT_EQ(j["cases"].size(), 1u);
  const json& jc = j["cases"][0];
  EXPECT_EQ(jc["scene"], "synthetic/v1");
  EXPECT_EQ(jc["scene_path"], "/scenes/synthetic.json");
  EXPECT_EQ(jc["model"], "blinn");
  EXPECT_EQ(jc["samples"], 2);
  EXPECT_EQ(jc["width"], 2);
  EXPECT_EQ(jc["height"], 1);
  EXPECT_EQ(jc["reference_ms"], 1.5);
  EXPECT_EQ(jc["status"], "fail");

  ASSERT_EQ(j["backends"].size(), 3u);
  for (const json& b : j["backends"])
    for (const char* k : {"id", "renderer", "available", "reason", "status"}) EXPECT_TRUE(hasKey(b, k)) << k;
  EXPECT_EQ(j["backends"][0]["id"], "good");
  EXPECT_EQ(j["backends"][0]["renderer"], "llvmpipe (LLVM 15.0.6, 256 bits)");
  EXPECT_EQ(j["backends"][0]["available"], true);
  EXPECT_TRUE(j["backends"][0]["reason"].is_null());
  EXPECT_EQ(j["backends"][0]["status"], "pass");
  EXPECT_EQ(j["backends"][1]["status"], "fail");
  EXPECT_EQ(j["backends"][2]["id"], "absent");
  EXPECT_EQ(j["backends"][2]["available"], false);
  EXPECT_EQ(j["backends"][2]["reason"], "no EGL device");
  EXPECT_EQ(j["backends"][2]["status"], "skip");
}

TEST(Report, JsonResults) {
  const CaseResult c = makeCase();
  const json j = toJson({c});
  ASSERT_EQ(j["results"].size(), 9u);
  for (const json& r : j["results"])
    for (const char* k : {"term", "light", "model", "backend", "status", "samples", "max_abs", "rms", "max_ulp",
                          "tolerance", "time_ms", "worst"})
      EXPECT_TRUE(hasKey(r, k)) << k << " in " << r.dump();
  const json& em = j["results"][0];
  EXPECT_EQ(em["term"], "emission");
  EXPECT_EQ(em["label"], "emission");
  EXPECT_TRUE(em["light"].is_null());
  EXPECT_EQ(em["model"], "blinn");
  EXPECT_EQ(em["backend"], "good");
  EXPECT_EQ(em["status"], "pass");
  EXPECT_EQ(em["samples"], 2);
  EXPECT_EQ(em["max_abs"], 0.0);
  EXPECT_EQ(em["rms"], 0.0);
  EXPECT_EQ(em["max_ulp"], 0.0);
  EXPECT_DOUBLE_EQ(em["tolerance"].get<double>(), 3e-3);  // max over RGB
  EXPECT_DOUBLE_EQ(em["time_ms"].get<double>(), 6);
  EXPECT_TRUE(em["worst"].is_object());
  EXPECT_EQ(em["channels"].size(), 3u);
  EXPECT_FALSE(hasKey(em, "nonfinite"));
  EXPECT_EQ(j["results"][2]["channels"].size(), 4u);  // the Sum has alpha

  const json& spec = j["results"][1];
  EXPECT_EQ(spec["term"], "specular");
  EXPECT_EQ(spec["label"], "light2.specular");
  EXPECT_EQ(spec["light"], 2);

  // "bad": light2.specular has a NaN at pixel (1,0), channel R.
  const json& badspec = j["results"][4];
  EXPECT_EQ(badspec["backend"], "bad");
  EXPECT_EQ(badspec["label"], "light2.specular");
  EXPECT_EQ(badspec["status"], "fail");
  EXPECT_EQ(badspec["nan_count"], 1);
  const json& w = badspec["worst"];
  ASSERT_TRUE(w.is_object());
  EXPECT_EQ(w["x"], 1);
  EXPECT_EQ(w["y"], 0);
  EXPECT_EQ(w["channel"], "R");
  EXPECT_TRUE(w["value"].is_null());  // NaN -> null, listed in "nonfinite"
  EXPECT_TRUE(w["abs_error"].is_null());
  ASSERT_TRUE(hasKey(w, "nonfinite"));
  EXPECT_NE(std::find(w["nonfinite"].begin(), w["nonfinite"].end(), "value"), w["nonfinite"].end());
  EXPECT_EQ(w["reference"], 0.0);
  EXPECT_EQ(w["light"], 2);

  // Skipped: no statistics, the reason.
  const json& sk = j["results"][6];
  EXPECT_EQ(sk["backend"], "absent");
  EXPECT_EQ(sk["status"], "skip");
  EXPECT_EQ(sk["reason"], "no EGL device");
  EXPECT_TRUE(sk["max_abs"].is_null());
  EXPECT_TRUE(sk["worst"].is_null());
}

TEST(Report, NonFiniteNumbersBecomeNull) {
  CaseResult c = makeCase();
  c.results[0].max_abs = std::numeric_limits<double>::infinity();
  c.results[0].rms = std::numeric_limits<double>::quiet_NaN();
  c.reference_ms = std::numeric_limits<double>::quiet_NaN();
  const json j = toJson({c});
  const json& r = j["results"][0];
  EXPECT_TRUE(r["max_abs"].is_null());
  EXPECT_TRUE(r["rms"].is_null());
  ASSERT_TRUE(hasKey(r, "nonfinite"));
  EXPECT_EQ(r["nonfinite"], json::array({"max_abs", "rms"}));
  EXPECT_TRUE(j["cases"][0]["reference_ms"].is_null());
  // No non-finite number is left anywhere in the document, and it round-trips.
  EXPECT_EQ(countNonFinite(j), 0);
  EXPECT_EQ(json::parse(j.dump()), j);
}

TEST(Report, OverallStatus) {
  CaseResult c = makeCase();
  EXPECT_EQ(overallStatusName({c}), "fail");
  CaseResult pass = c;
  pass.results.erase(pass.results.begin() + 3, pass.results.begin() + 6);  // drop "bad"
  EXPECT_EQ(overallStatusName({pass}), "pass");
  EXPECT_EQ(overallStatusName({pass, c}), "fail");
  CaseResult skip = c;
  skip.results.erase(skip.results.begin(), skip.results.begin() + 6);
  EXPECT_EQ(overallStatusName({skip}), "skip");
  EXPECT_EQ(overallStatusName({}), "skip");
  EXPECT_EQ(modelName(SpecularModel::Phong), "phong");
  EXPECT_EQ(modelName(SpecularModel::Blinn), "blinn");
}

TEST(Report, TextHasARowPerTermAndEvaluator) {
  const CaseResult c = makeCase();
  const std::string text = formatTextReport({c});
  std::istringstream in(text);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  for (const TermComparison& r : c.results) {
    int rows = 0;
    for (const auto& l : lines)
      if (l.rfind(r.term.label() + " ", 0) == 0 && l.find(" " + r.backend + " ") != std::string::npos &&
          l.find(" " + outcomeName(r.status) + " ") != std::string::npos)
        ++rows;
    EXPECT_EQ(rows, 1) << r.term.label() << " / " << r.backend << "\n" << text;
  }
  EXPECT_NE(text.find("no EGL device"), std::string::npos);
  EXPECT_NE(text.find("overall: fail"), std::string::npos);
  EXPECT_NE(text.find("synthetic/v1"), std::string::npos);
  EXPECT_NE(text.find("llvmpipe (LLVM 15.0.6, 256 bits)"), std::string::npos);
}

}  // namespace
}  // namespace glp
