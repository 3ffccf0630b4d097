// `glparity report --html`: a static page with the per-term table, the images beside
// it, the error-against-run-time plot, the stability table, and no network references.
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "cli_run.hpp"
#include <nlohmann/json.hpp>

#include "judge/check.hpp"
#include "report/images.hpp"
#include "report/report.hpp"
#include "core/errors.hpp"
#include "gl/selection.hpp"
#include "report/html.hpp"

namespace glp::html {
namespace {

namespace fs = std::filesystem;

std::string testScene(const std::string& name) { return std::string(GLP_TEST_DIR) + "/scenes/" + name; }

class HtmlFiles : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("glparity-html-" + std::to_string(::getpid()) + "-" +
                                        testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

int run(const std::string& args, std::string* out = nullptr) {
  const test::CliRun r = test::glparity(args);
  if (out) *out = r.out;
  return r.code;
}

std::string readText(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

/// A `glparity stability --json` document in its published layout (two cases, two evaluators).
nlohmann::json stabilityDoc() {
  using nlohmann::json;
  json ev_ok = {{"id", "ff-osmesa-llvmpipe"}, {"verdict", "ok"}, {"max_abs_error", 1e-7}, {"max_error_over_bound", 0.01}};
  json ev_bad = {{"id", "glsl-vertex-llvmpipe"}, {"verdict", "non-finite"}, {"max_abs_error", nullptr}};
  json c1 = {{"name", "shininess-128"}, {"group", "exponents"}, {"description", "x^128"},
             {"reference", {{"max_rel_diff_double_vs_long_double", 1e-16}}}, {"conditioning", {{"kappa_max", 128.0}}},
             {"evaluators", json::array({ev_ok, ev_bad})}};
  json c2 = c1;
  c2["name"] = "step-n-dot-vp";
  return {{"kind", "stability"}, {"cases", json::array({c1, c2})},
          {"robust", json::array({{{"plain", "glsl-vertex-llvmpipe"}, {"robust", "glsl-vertex-robust-llvmpipe"},
                                   {"repaired", json::array({"step-n-dot-vp"})}, {"regressed", json::array()}}})}};
}

nlohmann::json runJson(const fs::path& images) {
  auto sel = selectBackends("reference-float");
  std::vector<Backend*> bs{sel.backends[0].get()};
  ImageWriter writer(images.string());
  CheckOptions opt;
  opt.observer = &writer;
  std::vector<CaseResult> cases;
  for (const Scene& s : loadSceneFile(testScene("variants.json"))) cases.push_back(checkScene(s, bs, opt));
  return toJson(cases);
}

TEST_F(HtmlFiles, HtmlReportIsStaticAndComplete) {
  nlohmann::json j = runJson(dir_ / "img");
  j["stability"] = nlohmann::json::array({{{"case", "shininess-128"}, {"evaluator", "ff-osmesa-llvmpipe"}, {"verdict", "ok"}}});
  const fs::path results = dir_ / "r.json";
  std::ofstream(results) << j.dump(2);
  const HtmlReport r = writeHtmlReport(j, results.string(), (dir_ / "html").string());
  const std::string html = readText(r.index_path);
  EXPECT_GT(r.images_copied, 0u);
  EXPECT_TRUE(r.missing_images.empty());
  EXPECT_TRUE(r.timing_plot);
  ASSERT_EQ(r.extra_tables.size(), 1u);
  EXPECT_EQ(r.extra_tables[0], "stability");
  for (const char* needle : {"<table", "light0.diffuse", "reference-float", "max_abs", "<svg", "tolerance", "Stability",
                             "shininess-128", "How to read this page", "lower-left"})
    EXPECT_NE(html.find(needle), std::string::npos) << needle;
  // No network: nothing fetched from a URL, no scripts; every image is beside the page.
  EXPECT_EQ(html.find("://"), std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  size_t pos = 0, imgs = 0;
  while ((pos = html.find("src=\"", pos)) != std::string::npos) {
    pos += 5;
    const std::string rel = html.substr(pos, html.find('"', pos) - pos);
    EXPECT_TRUE(fs::is_regular_file(dir_ / "html" / rel)) << rel;
    ++imgs;
  }
  EXPECT_GT(imgs, 4u);
}

TEST_F(HtmlFiles, HtmlReportRefusesOtherJson) {
  EXPECT_THROW(writeHtmlReport(nlohmann::json::array(), "x.json", dir_.string()), InputError);
  EXPECT_THROW(writeHtmlReport(nlohmann::json{{"cases", nlohmann::json::array()}}, "x.json", dir_.string()), InputError);
  std::ofstream(dir_ / "bad.json") << "{ not json";
  EXPECT_THROW(readResultsJson((dir_ / "bad.json").string()), InputError);
  std::string out;
  EXPECT_EQ(run("report '" + (dir_ / "bad.json").string() + "' --html '" + (dir_ / "h").string() + "'", &out), 2) << out;
}

TEST_F(HtmlFiles, ReportCliAfterARun) {
  std::string out;
  const fs::path json = dir_ / "run.json";
  ASSERT_EQ(run("run '" + testScene("directional.json") + "' --backends reference-float -q --json '" + json.string() +
                    "' --out '" + (dir_ / "img").string() + "'",
                &out),
            0)
      << out;
  ASSERT_EQ(run("report '" + json.string() + "' --html '" + (dir_ / "html").string() + "'", &out), 0) << out;
  EXPECT_TRUE(fs::is_regular_file(dir_ / "html" / "index.html"));
  EXPECT_NE(out.find("images copied"), std::string::npos) << out;
}

TEST_F(HtmlFiles, StabilityTableBesideARunAndAlone) {
  nlohmann::json j = runJson(dir_ / "img");
  const nlohmann::json st = stabilityDoc();
  const fs::path results = dir_ / "r.json";
  std::ofstream(results) << j.dump();
  ReportExtras ex;
  ex.stability = &st;
  ex.stability_path = "s.json";
  const HtmlReport both = writeHtmlReport(j, results.string(), (dir_ / "both").string(), ex);
  EXPECT_TRUE(both.stability_table);
  const std::string html = readText(both.index_path);
  for (const char* needle : {"id=\"stability\"", "shininess-128", "step-n-dot-vp", "non-finite", "condition number",
                             "glsl-vertex-robust-llvmpipe", "light0.diffuse"})
    EXPECT_NE(html.find(needle), std::string::npos) << needle;
  const HtmlReport alone = writeHtmlReport(st, "s.json", (dir_ / "alone").string());
  EXPECT_TRUE(alone.stability_table);
  EXPECT_EQ(alone.images_copied, 0u);
  EXPECT_NE(readText(alone.index_path).find("shininess-128"), std::string::npos);
  // A file given as --stability that is not one is refused.
  ReportExtras wrong;
  wrong.stability = &j;
  wrong.stability_path = "r.json";
  EXPECT_THROW(writeHtmlReport(j, results.string(), (dir_ / "x").string(), wrong), InputError);
  // The CLI takes it with --stability.
  std::ofstream(dir_ / "s.json") << st.dump();
  std::string out;
  EXPECT_EQ(run("report '" + results.string() + "' --html '" + (dir_ / "cli").string() + "' --stability '" +
                    (dir_ / "s.json").string() + "'",
                &out),
            0)
      << out;
  EXPECT_NE(out.find("stability table"), std::string::npos) << out;
}

/// A `glparity timing --json` document in its published layout (one case, three variants).
nlohmann::json timingDoc() {
  using nlohmann::json;
  auto variant = [](const char* id, const char* group, double frame_ms, json sum_err, bool pareto) {
    return json{{"section", "scene"}, {"variant", id}, {"evaluator", id}, {"group", group}, {"status", "ok"},
                {"parity", "pass"}, {"setup_ms", 50.0}, {"frame_ms", frame_ms}, {"samples_per_s", 1e6},
                {"pareto", pareto}, {"terms", json::array({{{"term", "sum"}, {"max_abs", sum_err}, {"rms", 0.0}}})}};
  };
  json skipped = variant("ff-egl-softpipe", "fixed-function", 0, nullptr, false);
  skipped["status"] = "skip";
  skipped["reason"] = "no EGL here";
  return {{"machine", {{"cpu", "test cpu"}, {"hardware_threads", 2}}},
          {"cases", json::array({{{"scene", "default/blinn-23"}, {"width", 256}, {"height", 256}, {"samples", 19981},
                                  {"variants", json::array({variant("reference-double", "reference", 20, 0.0, true),
                                                            variant("ff-osmesa-llvmpipe", "fixed-function", 8, 3.6e-6, true),
                                                            variant("glsl-vertex-softpipe", "glsl", 60, 1.6e-6, false),
                                                            skipped})}}})}};
}

TEST_F(HtmlFiles, TimingSectionBesideARunAndAlone) {
  const nlohmann::json tm = timingDoc();
  const HtmlReport alone = writeHtmlReport(tm, "t.json", (dir_ / "alone").string());
  EXPECT_TRUE(alone.timing_plot);
  const std::string html = readText(alone.index_path);
  for (const char* needle : {"id=\"timing-run\"", "<svg", "ff-osmesa-llvmpipe: 8 ms per frame", "Pareto", "no EGL here",
                             "test cpu"})
    EXPECT_NE(html.find(needle), std::string::npos) << needle;
  nlohmann::json j = runJson(dir_ / "img");
  ReportExtras ex;
  ex.timing = &tm;
  ex.timing_path = "t.json";
  const HtmlReport both = writeHtmlReport(j, "r.json", (dir_ / "both").string(), ex);
  EXPECT_NE(readText(both.index_path).find("id=\"timing-run\""), std::string::npos);
  ReportExtras wrong;
  wrong.timing = &j;
  wrong.timing_path = "r.json";
  EXPECT_THROW(writeHtmlReport(j, "r.json", (dir_ / "x").string(), wrong), InputError);
}

TEST(Html, ErrorTimePlotAndEscaping) {
  EXPECT_EQ(htmlEscape("a<b & \"c\">"), "a&lt;b &amp; &quot;c&quot;&gt;");
  nlohmann::json j = {{"backends", nlohmann::json::array({{{"scene", "s"}, {"id", "e1"}, {"status", "pass"}, {"setup_ms", 10},
                                                           {"render_ms", 5}, {"readback_ms", 1}}})},
                      {"results", nlohmann::json::array({{{"scene", "s"}, {"backend", "e1"},
                                                          {"channels", nlohmann::json::array({{{"max_abs", 1e-6}, {"tolerance", 1e-5}}})}}})},
                      {"cases", nlohmann::json::array({{{"scene", "s"}}})}};
  const std::string svg = errorTimeSvg(j);
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("e1: 16 ms, error/tolerance 0.1"), std::string::npos) << svg;
  j["backends"][0]["status"] = "skip";
  EXPECT_EQ(errorTimeSvg(j), "");
}

}  // namespace
}  // namespace glp::html
