// The OpenGL ES 1.1 evaluators (gl/backend_gles1.hpp): the 16.16 rule worked by hand, what
// GLES 1.1 cannot express, the selection, and real renders on Mesa (skipped with the reason
// when no GLES 1.1 context can be made).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fnmatch.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <random>

#include <GL/gl.h>
#include <nlohmann/json.hpp>

#include "core/scene.hpp"
#include "gl/backend_gles1.hpp"
#include "gl/common_worker.hpp"
#include "gl/gles1_calls.hpp"
#include "gl/gles1_fixed.hpp"
#include "gl/selection.hpp"
#include "judge/check.hpp"
#include "judge/tolerance_profile.hpp"
#include "reference/evaluate_samples.hpp"
#include "check_text.hpp"
#include "gl_skip.hpp"

namespace glp {
namespace {

using gl::fitsFixed;
using gl::fromFixed;
using gl::throughFixed;
using gl::toFixed;

TEST(Gles1Fixed, ExactValuesConvertExactly) {
  EXPECT_EQ(toFixed(0.0), 0);
  EXPECT_EQ(toFixed(1.0), 65536);
  EXPECT_EQ(toFixed(-1.0), -65536);
  EXPECT_EQ(toFixed(0.5), 32768);
  EXPECT_EQ(toFixed(128.0), 128 * 65536);
  EXPECT_EQ(toFixed(std::ldexp(1.0, -16)), 1);  // one unit of the last place
  EXPECT_EQ(fromFixed(65536), 1.0);
  EXPECT_EQ(fromFixed(1), std::ldexp(1.0, -16));
  EXPECT_EQ(fromFixed(-98304), -1.5);
}

TEST(Gles1Fixed, RoundsToNearestWithTiesAwayFromZero) {
  // 0.2f = 0.20000000298...; x 65536 = 13107.2002: down to 13107 = 0.1999969482421875.
  EXPECT_EQ(toFixed(double(0.2f)), 13107);
  EXPECT_EQ(throughFixed(double(0.2f)), 13107.0 / 65536.0);
  // 0.7f x 65536 = 45875.19...: 45875.
  EXPECT_EQ(toFixed(double(0.7f)), 45875);
  const double half = std::ldexp(1.0, -17);  // half a unit: a tie
  EXPECT_EQ(toFixed(half), 1);
  EXPECT_EQ(toFixed(-half), -1);
  EXPECT_EQ(toFixed(3 * half), 2);
  EXPECT_EQ(toFixed(-3 * half), -2);
  EXPECT_EQ(toFixed(half - std::ldexp(1.0, -40)), 0);
  EXPECT_EQ(toFixed(half + std::ldexp(1.0, -40)), 1);
}

TEST(Gles1Fixed, TheRangeEndsAtPlusAndMinus32768) {
  const double unit = std::ldexp(1.0, -16), half = unit / 2;
  EXPECT_TRUE(fitsFixed(32768 - unit));  // 2^31 - 1, the largest GLfixed
  EXPECT_EQ(toFixed(32768 - unit), INT32_MAX);
  EXPECT_FALSE(fitsFixed(32768 - half));  // rounds to 2^31
  EXPECT_FALSE(fitsFixed(32768.0));
  EXPECT_EQ(toFixed(32768.0), INT32_MAX);  // saturates
  EXPECT_EQ(toFixed(1e9), INT32_MAX);
  EXPECT_TRUE(fitsFixed(-32768.0));  // -2^31, the smallest
  EXPECT_EQ(toFixed(-32768.0), INT32_MIN);
  EXPECT_TRUE(fitsFixed(-32768 - half / 2));  // rounds up to -2^31
  EXPECT_FALSE(fitsFixed(-32768 - half));     // a tie, away from zero: -2^31 - 1
  EXPECT_EQ(toFixed(-1e9), INT32_MIN);
  EXPECT_FALSE(fitsFixed(std::nan("")));
  EXPECT_EQ(toFixed(std::nan("")), 0);
}

TEST(Gles1Fixed, LargeValuesAreHeldAsTheNearestFloat) {
  // (2^24 + 1) / 65536 = 256 + 2^-16 lies halfway between the floats 256 and 256 + 2^-15:
  // to even, 256.
  EXPECT_EQ(fromFixed((1 << 24) + 1), 256.0);
  EXPECT_EQ(fromFixed((1 << 24) + 3), 256.0 + std::ldexp(1.0, -14));
  // 2^31 - 1 is held as the float 32768.
  EXPECT_EQ(fromFixed(INT32_MAX), 32768.0);
  EXPECT_EQ(fromFixed(INT32_MIN), -32768.0);
}

TEST(Gles1Fixed, TheRuleIsIdempotent) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-32000, 32000), small(-2, 2);
  for (int i = 0; i < 20000; ++i) {
    const double v = double(float(i % 2 ? u(rng) : small(rng)));
    const double once = throughFixed(v);
    ASSERT_EQ(throughFixed(once), once) << v;
    ASSERT_EQ(toFixed(once), toFixed(v)) << v;  // the converted scene sends the same GLfixed
    ASSERT_LE(std::abs(once - v), std::max(std::ldexp(1.0, -17), std::abs(v) * std::ldexp(1.0, -24)) * 1.0000001) << v;
  }
}

Scene sceneFrom(const std::string& json) { return parseScene(json, "gles1_test.json").at(0); }

TEST(Gles1Fixed, ARangeProblemNamesTheValue) {
  Scene s = sceneFrom(R"({"mesh": {"type": "sphere", "level": 2}, "image": {"width": 16, "height": 16},
    "lights": [{"position": [1000000, 0, 1, 1]}]})");
  const auto why = gl::fixedRangeProblem(s);
  ASSERT_TRUE(why);
  EXPECT_NE(why->find("light 0 GL_POSITION x = 1000000"), std::string::npos) << *why;
  Gles1Backend fixed("llvmpipe", true), floats("llvmpipe", false);
  const auto na = fixed.notApplicable(s);
  ASSERT_TRUE(na);
  EXPECT_NE(na->find("16.16"), std::string::npos) << *na;
  EXPECT_FALSE(floats.notApplicable(s));  // the float entry points take it
  s.state.lights[0].position.x = 32767;
  EXPECT_FALSE(gl::fixedRangeProblem(s));
}

TEST(Gles1Fixed, ConvertingASceneConvertsWhatGlReceives) {
  Scene s = sceneFrom(R"({"mesh": {"type": "sphere", "level": 2}, "image": {"width": 16, "height": 16},
    "lights": [{"diffuse": [0.7, 0.3, 0.2], "position": [1, 2, 3, 0]}],
    "material": {"diffuse": [0.3, 0.6, 0.9], "shininess": 7.3}})");
  SampleSet samples = rasterizeSamples(s.mesh, s.eyeFromObject, s.clipFromEye, s.width, s.height);
  ASSERT_GT(samples.size(), 0u);
  Scene c = s;
  SampleSet cs = samples;
  Gles1Backend("llvmpipe", true).convertInputs(c, cs);
  EXPECT_EQ(c.state.lights[0].diffuse.x, 45875.0 / 65536.0);  // 0.7f
  EXPECT_EQ(c.state.front.shininess, throughFixed(double(7.3f)));
  EXPECT_NE(c.state.front.shininess, s.state.front.shininess);
  EXPECT_EQ(c.clipFromEye[0][0], throughFixed(s.clipFromEye[0][0]));
  EXPECT_EQ(double(cs.nrm_obj[0][0]), throughFixed(samples.nrm_obj[0][0]));
  EXPECT_EQ(double(cs.pos_obj[2][3]), throughFixed(samples.pos_obj[2][3]));
  Scene f = s;
  SampleSet fs = samples;
  Gles1Backend("llvmpipe", false).convertInputs(f, fs);  // the float evaluator converts nothing
  EXPECT_EQ(f.state.front.shininess, s.state.front.shininess);
  EXPECT_FALSE(Gles1Backend("llvmpipe", false).convertsInputs());
  EXPECT_TRUE(Gles1Backend("llvmpipe", true).convertsInputs());
}

TEST(Gles1NotApplicable, WhatGles11LacksIsNamedWithItsSection) {
  const std::string base = R"({"mesh": {"type": "sphere", "level": 2}, "image": {"width": 16, "height": 16},
    "lights": [{"position": [1, 1, 2, 0]}], "material": {"specular": [0.5, 0.5, 0.5], "shininess": 10}})";
  auto reason = [&](const std::string& extra) {
    Scene s = sceneFrom(base.substr(0, base.size() - 1) + ", " + extra + "}");
    return gl::gles1NotApplicable(s.state);
  };
  EXPECT_FALSE(gl::gles1NotApplicable(sceneFrom(base).state));
  auto lv = reason(R"("light_model": {"local_viewer": true})");
  ASSERT_TRUE(lv);
  EXPECT_NE(lv->find("local viewer"), std::string::npos);
  EXPECT_NE(lv->find("\"Lighting Parameter Specification\""), std::string::npos);
  auto ss = reason(R"("light_model": {"separate_specular": true})");
  ASSERT_TRUE(ss);
  EXPECT_NE(ss->find("GL_SEPARATE_SPECULAR_COLOR"), std::string::npos);
  auto cm = reason(R"("color_material": {"enabled": true, "face": "front", "mode": "ambient_and_diffuse"})");
  ASSERT_TRUE(cm);
  EXPECT_NE(cm->find("glColorMaterial"), std::string::npos);
  EXPECT_NE(cm->find("\"ColorMaterial\""), std::string::npos);
  EXPECT_TRUE(reason(R"("color_material": {"enabled": true, "face": "front_and_back", "mode": "diffuse"})"));
  EXPECT_FALSE(reason(R"("color_material": {"enabled": true, "face": "front_and_back", "mode": "ambient_and_diffuse"})"));
  auto two = reason(R"("light_model": {"two_side": true}, "back_material": {"diffuse": [0.1, 0.2, 0.3]})");
  ASSERT_TRUE(two);
  EXPECT_NE(two->find("GL_FRONT_AND_BACK"), std::string::npos);
  // Unused back material (one-sided lighting): runs; two-sided with one material: runs.
  EXPECT_FALSE(reason(R"("back_material": {"diffuse": [0.1, 0.2, 0.3]})"));
  EXPECT_FALSE(reason(R"("light_model": {"two_side": true})"));
  // The Phong model, as for desktop fixed function.
  Scene phong = sceneFrom(base);
  phong.state.specular_model = SpecularModel::Phong;
  EXPECT_TRUE(gl::gles1NotApplicable(phong.state));
  // Without a specular term a local viewer and separate specular change nothing.
  Scene dull = sceneFrom(base);
  dull.state.front.specular = dull.state.back.specular = {0, 0, 0, 1};
  dull.state.model.local_viewer = dull.state.model.separate_specular = true;
  EXPECT_FALSE(gl::gles1NotApplicable(dull.state));
}

TEST(Gles1Calls, OnlyGles11CallsAreLeft) {
  Scene s = sceneFrom(R"({"mesh": {"type": "sphere", "level": 2}, "image": {"width": 16, "height": 16},
    "lights": [{"position": [1, 1, 2, 0]}], "material": {"diffuse": [0.5, 0.4, 0.3]},
    "back_material": {"diffuse": [0.1, 0.2, 0.3]},
    "color_material": {"enabled": true, "face": "front_and_back", "mode": "ambient_and_diffuse"}})");
  const gl::GlCallList desktop = gl::lightingCalls(s), es = gl::gles1Calls(desktop);
  size_t materials = 0;
  for (const auto& it : es.items) {
    if (it.kind != gl::GlCallItem::Kind::Call && it.kind != gl::GlCallItem::Kind::Restore) continue;
    const gl::GlCall& c = it.call;
    EXPECT_NE(int(c.fn), int(gl::GlCall::Fn::ClampColor));
    EXPECT_NE(int(c.fn), int(gl::GlCall::Fn::ColorMaterial));
    if (c.fn == gl::GlCall::Fn::LightModeli) {
      EXPECT_EQ(c.a, unsigned(GL_LIGHT_MODEL_TWO_SIDE));
    }
    if (c.fn == gl::GlCall::Fn::Materialfv || c.fn == gl::GlCall::Fn::Materialf) {
      EXPECT_EQ(c.a, unsigned(GL_FRONT_AND_BACK));
      ++materials;
      // The front material's value (the back one is unused without two-sided lighting).
      if (c.fn == gl::GlCall::Fn::Materialfv && c.b == GL_DIFFUSE) {
        EXPECT_EQ(c.values[0], 0.5f);
      }
    }
  }
  EXPECT_GE(materials, 5u);
}

TEST(Gles1Selection, OnlyANameWithGles1SelectsThem) {
  for (const std::string spec : {"", "all", "ff-*", "*", "ff-*-rgba8"})
    for (auto& b : selectBackends(spec).backends) EXPECT_EQ(b->id().find("gles1"), std::string::npos) << spec;
  const auto sel = selectBackends("ff-gles1-*");
#ifdef GLP_HAVE_EGL
  ASSERT_EQ(sel.backends.size(), 4u);
  const char* ids[] = {"ff-gles1-llvmpipe", "ff-gles1-softpipe", "ff-gles1-fixed-llvmpipe", "ff-gles1-fixed-softpipe"};
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(sel.backends[i]->id(), ids[i]);
    EXPECT_EQ(sel.backends[i]->colorBits(), 8);
    EXPECT_EQ(sel.backends[i]->kind(), EvaluatorKind::FixedFunction);
  }
  EXPECT_EQ(selectBackends("ff-gles1-fixed-softpipe").backends.size(), 1u);
  EXPECT_EQ(selectBackends("*gles1-fixed*").backends.size(), 2u);
#endif
}

/// The first evaluator of `id` that can run here, or a skip reason.
std::unique_ptr<Backend> available(const std::string& id, std::string& why) {
  auto sel = selectBackends(id);
  if (sel.backends.size() != 1) {
    why = "no evaluator " + id + " in this build";
    return nullptr;
  }
  if (auto r = sel.backends[0]->unavailableReason()) {
    why = id + ": " + *r;
    return nullptr;
  }
  return std::move(sel.backends[0]);
}

TEST(Gles1Render, TheDefaultSceneUnderConformPassesOrIsNotApplicable) {
  std::string why;
  std::vector<std::unique_ptr<Backend>> owned;
  for (const char* id : {"ff-gles1-llvmpipe", "ff-gles1-softpipe", "ff-gles1-fixed-llvmpipe", "ff-gles1-fixed-softpipe"}) {
    auto b = available(id, why);
    if (!b) GLP_SKIP_WITHOUT_GL(why);
    owned.push_back(std::move(b));
  }
  std::vector<Backend*> backends;
  for (auto& b : owned) backends.push_back(b.get());
  CheckOptions opt;
  opt.profile = ToleranceProfile::Conform;
  size_t passed = 0;
  for (const Scene& scene : loadSceneFile(std::string(GLP_SOURCE_DIR) + "/scenes/default.json")) {
    const CaseResult cr = checkScene(scene, backends, opt);
    for (const BackendStatus& bs : cr.backends) {
      EXPECT_TRUE(bs.status == Outcome::Pass || bs.status == Outcome::NotApplicable)
          << scene.name << " " << bs.id << ": " << outcomeName(bs.status) << " " << bs.reason;
      if (bs.status == Outcome::NotApplicable) {
        EXPECT_NE(bs.reason.find("Phong"), std::string::npos) << bs.reason;
      }
      if (bs.status == Outcome::Pass) {
        ++passed;
        EXPECT_NE(bs.version.find("OpenGL ES-CM 1."), std::string::npos) << bs.version;
      }
    }
  }
  EXPECT_EQ(passed, 8u);  // blinn-6.94 and blinn-23 on each of the four; phong-23 is n/a
}

/// The corpus (tests/scenes/*.json and the default scene) under --tolerance conform: every
/// result of the four GLES1 evaluators passes, is n/a with a reason, or fails with a known
/// deviation that tests/known_deviations.json pins for that scene and evaluator; each pin whose
/// glob covers them and whose scene they can express still occurs on them.
TEST(Gles1Render, TheCorpusUnderConformPassesIsNotApplicableOrShowsAPinnedDeviation) {
  namespace fs = std::filesystem;
  std::string why;
  std::vector<std::unique_ptr<Backend>> owned;
  for (const char* id : {"ff-gles1-llvmpipe", "ff-gles1-softpipe", "ff-gles1-fixed-llvmpipe", "ff-gles1-fixed-softpipe"}) {
    auto b = available(id, why);
    if (!b) GLP_SKIP_WITHOUT_GL(why);
    owned.push_back(std::move(b));
  }
  std::vector<Backend*> backends;
  for (auto& b : owned) backends.push_back(b.get());
  struct Pin {
    std::string scene, backends, deviation;
  };
  std::vector<Pin> pins;
  std::ifstream f(fs::path(GLP_TEST_DIR) / "known_deviations.json");
  const nlohmann::json pinned_json = nlohmann::json::parse(f);
  for (auto& p : pinned_json.at("pins")) pins.push_back({p.at("scene"), p.at("backends"), p.at("deviation")});
  ASSERT_FALSE(pins.empty());
  std::vector<std::string> files = {std::string(GLP_SOURCE_DIR) + "/scenes/default.json"};
  for (auto& e : fs::directory_iterator(fs::path(GLP_TEST_DIR) / "scenes"))
    if (e.path().extension() == ".json") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  CheckOptions opt;
  opt.profile = ToleranceProfile::Conform;
  opt.jobs = 2;
  // As `glparity run` renders: in persistent workers that keep their GLES 1.1 context.
  struct Workers {
    Workers() { gl::setPersistentWorkers(true); }
    ~Workers() {
      gl::stopWorkers();
      gl::setPersistentWorkers(false);
    }
  } workers;
  size_t passed = 0, not_applicable = 0;
  std::set<std::string> seen, expected;
  for (const std::string& file : files) {
    const std::string stem = fs::path(file).stem().string();
    for (const Scene& scene : loadSceneFile(file)) {
      const CaseResult cr = checkScene(scene, backends, opt);
      for (const BackendStatus& bs : cr.backends) {
        if (bs.status == Outcome::NotApplicable) {
          ++not_applicable;
          EXPECT_FALSE(bs.reason.empty()) << scene.name << " " << bs.id;
          continue;
        }
        for (const Pin& p : pins)
          if (p.scene == stem && fnmatch(p.backends.c_str(), bs.id.c_str(), 0) == 0)
            expected.insert(stem + "|" + bs.id + "|" + p.deviation);
        EXPECT_NE(bs.status, Outcome::Skip) << scene.name << " " << bs.id << ": " << bs.reason;
      }
      for (const TermComparison& r : cr.results) {
        if (r.status == Outcome::Pass) ++passed;
        if (r.status != Outcome::Fail) continue;
        bool pinned = false;
        for (const Pin& p : pins)
          pinned = pinned || (p.scene == stem && p.deviation == r.deviation && fnmatch(p.backends.c_str(), r.backend.c_str(), 0) == 0);
        EXPECT_TRUE(pinned) << scene.name << " " << r.backend << " " << r.term.label() << ": " << termFailureText(cr, r);
        seen.insert(stem + "|" + r.backend + "|" + r.deviation);
      }
    }
  }
  for (const std::string& e : expected) EXPECT_TRUE(seen.count(e)) << "pinned deviation no longer occurs: " << e;
  EXPECT_GT(passed, 100u);
  EXPECT_GT(not_applicable, 0u);
}

/// An emission of float value e whose 8-bit byte changes under the 16.16 rule: e lies below
/// the rounding boundary b = (k + 0.5)/255 and its 16.16 value above it, both by a margin far
/// wider than float arithmetic moves a value. Returns e, or -1 when none is found.
double emissionAcrossABoundary(int& k_out, int skip) {
  struct Found {
    double e, margin;
    int k;
  };
  std::vector<Found> all;
  for (int k = 0; k < 254; ++k) {
    const double b = (k + 0.5) / 255.0;
    const double j = std::ceil(b * 65536.0);
    const double lo = (j - 0.5) / 65536.0;  // the smallest value that rounds to j
    if (lo >= b) continue;
    const double e = double(float((lo + b) / 2));
    if (!(e < b && throughFixed(e) > b && toFixed(e) == int32_t(j))) continue;
    all.push_back({e, std::min(b - e, throughFixed(e) - b), k});
  }
  std::sort(all.begin(), all.end(), [](const Found& a, const Found& b) { return a.margin > b.margin; });
  if (size_t(skip) >= all.size()) return -1;
  k_out = all[size_t(skip)].k;
  return all[size_t(skip)].e;
}

TEST(Gles1Render, TheFixedEvaluatorDiffersFromTheFloatOneExactlyByTheConversion) {
  int k[3];
  double e[3];
  for (int c = 0; c < 3; ++c) {
    e[c] = emissionAcrossABoundary(k[c], c);
    ASSERT_GT(e[c], 0);
    // Margins of more than 4e-4 of a step on each side (hand check of the search).
    EXPECT_GT((k[c] + 0.5) / 255.0 - e[c], 4e-4 / 255.0);
    EXPECT_GT(throughFixed(e[c]) - (k[c] + 0.5) / 255.0, 4e-4 / 255.0);
  }
  char json[600];
  std::snprintf(json, sizeof json,
                R"({"mesh": {"type": "sphere", "level": 4}, "image": {"width": 24, "height": 24}, "lights": [],
                    "light_model": {"ambient": [0, 0, 0, 1]},
                    "material": {"emission": [%.9g, %.9g, %.9g, 1], "ambient": [0, 0, 0], "diffuse": [0, 0, 0, 1]}})",
                e[0], e[1], e[2]);
  const Scene scene = sceneFrom(json);
  std::string why;
  for (const char* driver : {"llvmpipe", "softpipe"}) {
    auto fl = available(std::string("ff-gles1-") + driver, why);
    if (!fl) GLP_SKIP_WITHOUT_GL(why);
    auto fx = available(std::string("ff-gles1-fixed-") + driver, why);
    if (!fx) GLP_SKIP_WITHOUT_GL(why);
    CheckData data;
    // Strict: every byte must be the nearest one of what each evaluator's GL received.
    const CaseResult cr = checkScene(scene, {fl.get(), fx.get()}, CheckOptions{}, &data);
    ASSERT_EQ(cr.backends.size(), 2u);
    for (const BackendStatus& bs : cr.backends) EXPECT_EQ(bs.status, Outcome::Pass) << bs.id << " " << bs.reason;
    ASSERT_EQ(data.outputs.size(), 2u);
    const RenderOutput& f = data.outputs[0].second;
    const RenderOutput& x = data.outputs[1].second;
    ASSERT_FALSE(f.passes.empty());
    const std::vector<float>& fsum = f.passes.back();
    const std::vector<float>& xsum = x.passes.back();
    ASSERT_EQ(fsum.size(), xsum.size());
    ASSERT_GT(fsum.size(), 0u);
    for (size_t i = 0; i < fsum.size(); i += 4)
      for (int c = 0; c < 3; ++c) {
        // The float one reads k (the scene's e), the fixed one k + 1 (e's 16.16 value).
        ASSERT_EQ(std::lround(fsum[i + size_t(c)] * 255.0f), k[c]) << driver << " channel " << c;
        ASSERT_EQ(std::lround(xsum[i + size_t(c)] * 255.0f), k[c] + 1) << driver << " channel " << c;
      }
    // The reference of the scene's floats quantizes as the float evaluator reads; the one of
    // the converted inputs as the fixed evaluator reads.
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(quantize(e[c], 8), k[c]);
      EXPECT_EQ(quantize(throughFixed(e[c]), 8), k[c] + 1);
    }
  }
}

// Under strict, the default scene on the fixed-point evaluators: softpipe passes (every
// non-excluded byte is the nearest one of what GL received), llvmpipe has bytes one step
// off, and every such failing term is the known deviation llvmpipe-gl-fixed-array-scale
// (its GL_FIXED arrays read as k / 65535; tests/repro/llvmpipe-gl-fixed-array-scale.c).
// When Mesa fixes it, llvmpipe passes and this test fails: unpin it here and in
// docs/deviations.md.
TEST(Gles1Render, UnderStrictTheFixedLlvmpipeEvaluatorShowsTheNamedGlFixedArrayDeviation) {
  std::string why;
  auto llvmpipe = available("ff-gles1-fixed-llvmpipe", why);
  if (!llvmpipe) GLP_SKIP_WITHOUT_GL(why);
  auto softpipe = available("ff-gles1-fixed-softpipe", why);
  if (!softpipe) GLP_SKIP_WITHOUT_GL(why);
  size_t named = 0;
  for (const Scene& scene : loadSceneFile(std::string(GLP_SOURCE_DIR) + "/scenes/default.json")) {
    if (llvmpipe->notApplicable(scene)) continue;
    const CaseResult cr = checkScene(scene, {llvmpipe.get(), softpipe.get()}, CheckOptions{});
    for (const TermComparison& r : cr.results) {
      if (r.status != Outcome::Fail) continue;
      EXPECT_EQ(r.backend, "ff-gles1-fixed-llvmpipe") << scene.name << " " << r.term.label() << ": " << r.reason;
      EXPECT_EQ(r.deviation, "llvmpipe-gl-fixed-array-scale") << scene.name << " " << r.term.label() << ": " << r.reason;
      named += r.deviation == "llvmpipe-gl-fixed-array-scale";
    }
  }
  EXPECT_GT(named, 0u) << "the deviation no longer occurs on the default scene";
}

}  // namespace
}  // namespace glp
