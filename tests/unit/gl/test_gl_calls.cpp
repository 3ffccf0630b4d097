// The one GL call list per state (gl/gl_calls.hpp): the printed C holds exactly the list's
// calls, in order; makeCalls makes exactly its calls and restores, in order, with the
// entry points and arguments the list names; and in a context that has drawn other
// states, the restores give the lighting state a fresh context gets from the printed calls.
#include <algorithm>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "gl/common_context.hpp"
#include "gl/common_isolate.hpp"
#include "gl/gl_api.hpp"
#include "gl/gl_calls.hpp"
#include "core/errors.hpp"
#include "gl_skip.hpp"

namespace glp::gl {
namespace {

namespace fs = std::filesystem;

/// Every scene of tests/scenes that loads, and the default scene's variants.
std::vector<Scene> corpusScenes() {
  std::vector<std::string> paths;
  for (const auto& entry : fs::directory_iterator(std::string(GLP_TEST_DIR) + "/scenes"))
    if (entry.path().extension() == ".json") paths.push_back(entry.path().string());
  std::sort(paths.begin(), paths.end());
  paths.push_back(std::string(GLP_SOURCE_DIR) + "/scenes/default.json");
  std::vector<Scene> all;
  for (const std::string& p : paths) {
    try {
      for (Scene& s : loadSceneFile(p)) all.push_back(std::move(s));
    } catch (const std::exception&) {
      // scenes made to be refused are not this test's business
    }
  }
  return all;
}

TEST(GlCallList, PrintedCodeHoldsExactlyTheListsCallsInOrder) {
  const std::vector<Scene> scenes = corpusScenes();
  ASSERT_GT(scenes.size(), 20u);
  size_t restores = 0;
  for (const Scene& scene : scenes) {
    std::vector<std::string> listed;
    for (const GlCallItem& it : lightingCalls(scene).items) {
      if (it.kind == GlCallItem::Kind::Call) listed.push_back(callText(it.call) + ";");
      restores += it.kind == GlCallItem::Kind::Restore;
    }
    std::vector<std::string> printed;
    std::istringstream body(stateCode(scene).body);
    for (std::string line; std::getline(body, line);)
      if (line.rfind("  gl", 0) == 0) printed.push_back(line.substr(2));
    EXPECT_EQ(printed, listed) << scene.source_path << " " << scene.name;
    EXPECT_GT(listed.size(), 5u) << scene.name;
  }
  EXPECT_GT(restores, 0u) << "the corpus relies on GL's initial values somewhere";
}

// A recording Api: each entry point appends the GlCall it was given.
std::vector<GlCall>* recorded = nullptr;
void record(GlCall::Fn fn, unsigned a, unsigned b, double value, const float* v, size_t n) {
  GlCall c;
  c.fn = fn;
  c.a = a;
  c.b = b;
  c.value = value;
  if (v) c.values.assign(v, v + n);
  recorded->push_back(c);
}
using F = GlCall::Fn;
void GLAPIENTRY rLightf(GLenum l, GLenum p, GLfloat x) { record(F::Lightf, l, p, x, nullptr, 0); }
void GLAPIENTRY rLightfv(GLenum l, GLenum p, const GLfloat* v) {
  record(F::Lightfv, l, p, 0, v, p == GL_SPOT_DIRECTION ? 3 : 4);
}
void GLAPIENTRY rMaterialf(GLenum f, GLenum p, GLfloat x) { record(F::Materialf, f, p, x, nullptr, 0); }
void GLAPIENTRY rMaterialfv(GLenum f, GLenum p, const GLfloat* v) { record(F::Materialfv, f, p, 0, v, 4); }
void GLAPIENTRY rLightModeli(GLenum p, GLint x) { record(F::LightModeli, p, 0, x, nullptr, 0); }
void GLAPIENTRY rLightModelfv(GLenum p, const GLfloat* v) { record(F::LightModelfv, p, 0, 0, v, 4); }
void GLAPIENTRY rColorMaterial(GLenum f, GLenum m) { record(F::ColorMaterial, f, m, 0, nullptr, 0); }
void GLAPIENTRY rEnable(GLenum e) { record(F::Enable, e, 0, 0, nullptr, 0); }
void GLAPIENTRY rDisable(GLenum e) { record(F::Disable, e, 0, 0, nullptr, 0); }
void GLAPIENTRY rMatrixMode(GLenum m) { record(F::MatrixMode, m, 0, 0, nullptr, 0); }
void GLAPIENTRY rLoadIdentity() { record(F::LoadIdentity, 0, 0, 0, nullptr, 0); }
void GLAPIENTRY rLoadMatrixf(const GLfloat* m) { record(F::LoadMatrixf, 0, 0, 0, m, 16); }
void GLAPIENTRY rClampColor(GLenum t, GLenum c) { record(F::ClampColor, t, c, 0, nullptr, 0); }
void GLAPIENTRY rFrontFace(GLenum mode) { record(F::FrontFace, mode, 0, 0, nullptr, 0); }

bool same(const GlCall& x, const GlCall& y) {
  return x.fn == y.fn && x.a == y.a && x.b == y.b && x.value == y.value && x.values == y.values;
}

TEST(GlCallList, MakeCallsMakesEveryCallAndRestoreInOrderWithItsArguments) {
  Api g;
  g.Lightf = rLightf;
  g.Lightfv = rLightfv;
  g.Materialf = rMaterialf;
  g.Materialfv = rMaterialfv;
  g.LightModeli = rLightModeli;
  g.LightModelfv = rLightModelfv;
  g.ColorMaterial = rColorMaterial;
  g.Enable = rEnable;
  g.Disable = rDisable;
  g.MatrixMode = rMatrixMode;
  g.LoadIdentity = rLoadIdentity;
  g.LoadMatrixf = rLoadMatrixf;
  g.ClampColor = rClampColor;
  g.FrontFace = rFrontFace;
  for (const Scene& scene : corpusScenes()) {
    const GlCallList list = lightingCalls(scene);
    std::vector<GlCall> made;
    recorded = &made;
    makeCalls(g, list);
    recorded = nullptr;
    std::vector<const GlCall*> expected;
    for (const GlCallItem& it : list.items)
      if (it.kind == GlCallItem::Kind::Call || it.kind == GlCallItem::Kind::Restore) expected.push_back(&it.call);
    ASSERT_EQ(made.size(), expected.size()) << scene.name;
    for (size_t k = 0; k < made.size(); ++k)
      EXPECT_TRUE(same(made[k], *expected[k])) << scene.name << ": call " << k << " is " << callText(made[k])
                                               << ", the list says " << callText(*expected[k]);
  }
}

// The lighting state GL 2.1 §2.14 reads, as floats: for a disabled light only that it is
// disabled, the spot direction only under a cone, the colour-material face and mode only
// while it is enabled (the rest does not reach the lit colour).
constexpr size_t kStateFloats = 8 * 26 + 2 * 17 + 3 + 7 + 2 + 3 + 32;

void snapshot(const Api& g, float* o) {
  size_t n = 0;
  auto put = [&](const float* v, size_t k) {
    for (size_t i = 0; i < k; ++i) o[n++] = v[i];
  };
  for (int i = 0; i < 8; ++i) {
    const GLenum id = GLenum(GL_LIGHT0 + i);
    float v[26] = {};
    v[0] = g.IsEnabled(id) ? 1.f : 0.f;
    if (v[0] != 0) {
      g.GetLightfv(id, GL_AMBIENT, v + 1);
      g.GetLightfv(id, GL_DIFFUSE, v + 5);
      g.GetLightfv(id, GL_SPECULAR, v + 9);
      g.GetLightfv(id, GL_POSITION, v + 13);
      g.GetLightfv(id, GL_SPOT_EXPONENT, v + 17);
      g.GetLightfv(id, GL_SPOT_CUTOFF, v + 18);
      g.GetLightfv(id, GL_CONSTANT_ATTENUATION, v + 19);
      g.GetLightfv(id, GL_LINEAR_ATTENUATION, v + 20);
      g.GetLightfv(id, GL_QUADRATIC_ATTENUATION, v + 21);
      if (v[18] != 180) g.GetLightfv(id, GL_SPOT_DIRECTION, v + 22);
    }
    put(v, 26);
  }
  for (GLenum face : {GL_FRONT, GL_BACK}) {
    float v[17] = {};
    g.GetMaterialfv(face, GL_AMBIENT, v);
    g.GetMaterialfv(face, GL_DIFFUSE, v + 4);
    g.GetMaterialfv(face, GL_SPECULAR, v + 8);
    g.GetMaterialfv(face, GL_EMISSION, v + 12);
    g.GetMaterialfv(face, GL_SHININESS, v + 16);
    put(v, 17);
  }
  float cm[3] = {g.IsEnabled(GL_COLOR_MATERIAL) ? 1.f : 0.f, 0, 0};
  if (cm[0] != 0) {
    GLint face = 0, mode = 0;
    g.GetIntegerv(GL_COLOR_MATERIAL_FACE, &face);
    g.GetIntegerv(GL_COLOR_MATERIAL_PARAMETER, &mode);
    cm[1] = float(face);
    cm[2] = float(mode);
  }
  put(cm, 3);
  float model[7] = {};
  g.GetFloatv(GL_LIGHT_MODEL_AMBIENT, model);
  g.GetFloatv(GL_LIGHT_MODEL_LOCAL_VIEWER, model + 4);
  g.GetFloatv(GL_LIGHT_MODEL_TWO_SIDE, model + 5);
  g.GetFloatv(GL_LIGHT_MODEL_COLOR_CONTROL, model + 6);
  put(model, 7);
  const float normals[2] = {g.IsEnabled(GL_NORMALIZE) ? 1.f : 0.f, g.IsEnabled(GL_RESCALE_NORMAL) ? 1.f : 0.f};
  put(normals, 2);
  float clamps[3] = {};
  g.GetFloatv(kClampVertexColor, clamps);
  g.GetFloatv(kClampFragmentColor, clamps + 1);
  g.GetFloatv(kClampReadColor, clamps + 2);
  put(clamps, 3);
  float m[32] = {};
  g.GetFloatv(GL_PROJECTION_MATRIX, m);
  g.GetFloatv(GL_MODELVIEW_MATRIX, m + 16);
  put(m, 32);
}

TEST(GlCallList, InAUsedContextTheRestoresGiveTheStateAFreshContextGets) {
#ifndef GLP_HAVE_OSMESA
  GTEST_SKIP() << "built without OSMesa";
#else
  const std::vector<Scene> scenes = corpusScenes();
  const size_t n = scenes.size();
  // Each scene once in a fresh context, then all of them one after another in one context,
  // twice over in two orders, so that every scene follows another.
  std::vector<size_t> order;
  for (size_t k = 0; k < n; ++k) order.push_back(k);
  for (size_t k = n; k-- > 0;) order.push_back(k);
  IsolateOptions options;
  options.backend = "ff-osmesa-llvmpipe";
  options.env = {{"GALLIUM_DRIVER", "llvmpipe"}, {"LIBGL_ALWAYS_SOFTWARE", "1"}};
  IsolatedResult r;
  try {
    r = runIsolated(options, (n + order.size()) * kStateFloats, [&](ChildOutput& out) {
      for (size_t k = 0; k < n; ++k) {
        auto fresh = createOsmesaContext(4, 4);
        makeCalls(fresh->api(), lightingCalls(scenes[k]));
        snapshot(fresh->api(), out.data + k * kStateFloats);
      }
      auto used = createOsmesaContext(4, 4);
      for (size_t j = 0; j < order.size(); ++j) {
        makeCalls(used->api(), lightingCalls(scenes[order[j]]));
        snapshot(used->api(), out.data + (n + j) * kStateFloats);
      }
    });
  } catch (const BackendUnavailable& e) {
    GLP_SKIP_WITHOUT_GL("no OSMesa context: " << e.what());
  }
  size_t compared = 0;
  for (size_t j = 0; j < order.size(); ++j) {
    const float* fresh = r.data.data() + order[j] * kStateFloats;
    const float* used = r.data.data() + (n + j) * kStateFloats;
    for (size_t i = 0; i < kStateFloats; ++i)
      EXPECT_EQ(used[i], fresh[i]) << scenes[order[j]].name << " after "
                                   << (j ? scenes[order[j - 1]].name : std::string("nothing")) << ": state float " << i;
    ++compared;
  }
  EXPECT_EQ(compared, 2 * n);
#endif
}

}  // namespace
}  // namespace glp::gl
