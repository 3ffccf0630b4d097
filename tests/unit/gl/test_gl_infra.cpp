// The GL plumbing: isolated children (results, errors, crashes, timeouts), context
// creation on every path, float colour buffers, and the shared sample geometry.
#include <gtest/gtest.h>

#include <csignal>
#include <chrono>
#include <cstdlib>
#include <stdexcept>
#include <thread>

#include "gl/common_context.hpp"
#include "gl/common_draw.hpp"
#include "gl/common_isolate.hpp"
#include "core/errors.hpp"

namespace glp::gl {
namespace {

IsolateOptions opts(double timeout_s = 30) {
  IsolateOptions o;
  o.backend = "test";
  o.timeout_s = timeout_s;
  return o;
}

TEST(Isolate, ReturnsDataAndStrings) {
  const IsolatedResult r = runIsolated(opts(), 5, [](ChildOutput& out) {
    for (size_t i = 0; i < out.count; ++i) out.data[i] = 0.5f * float(i) - 1.0f;
    out.renderer = "renderer-x";
    out.version = "version-y";
    out.render_ms = 12.5;
  });
  ASSERT_EQ(r.data.size(), 5u);
  for (size_t i = 0; i < 5; ++i) EXPECT_EQ(r.data[i], 0.5f * float(i) - 1.0f);
  EXPECT_EQ(r.renderer, "renderer-x");
  EXPECT_EQ(r.version, "version-y");
  EXPECT_EQ(r.render_ms, 12.5);
}

TEST(Isolate, SetsEnvironmentInTheChildOnly) {
  const IsolateOptions o{"test", 30, {{"GLP_ISOLATE_PROBE", "softpipe"}}};
  const IsolatedResult r = runIsolated(o, 1, [](ChildOutput& out) {
    const char* v = std::getenv("GLP_ISOLATE_PROBE");
    out.data[0] = v && std::string(v) == "softpipe" ? 1.0f : -1.0f;
  });
  EXPECT_EQ(r.data[0], 1.0f);
  EXPECT_EQ(std::getenv("GLP_ISOLATE_PROBE"), nullptr);
}

TEST(Isolate, CrashIsBackendError) {
  try {
    runIsolated(opts(), 1, [](ChildOutput&) { std::raise(SIGSEGV); });
    FAIL() << "no exception";
  } catch (const BackendError& e) {
    EXPECT_EQ(e.backend, "test");
    EXPECT_NE(std::string(e.what()).find("crashed with signal 11"), std::string::npos) << e.what();
  }
}

TEST(Isolate, HangTimesOut) {
  const auto t0 = std::chrono::steady_clock::now();
  try {
    runIsolated(opts(0.3), 1, [](ChildOutput&) { std::this_thread::sleep_for(std::chrono::seconds(20)); });
    FAIL() << "no exception";
  } catch (const BackendError& e) {
    EXPECT_NE(std::string(e.what()).find("timeout"), std::string::npos) << e.what();
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(s, 5.0);  // killed at 0.3 s, not after the 20 s sleep
}

TEST(Isolate, ExceptionsKeepTheirKind) {
  EXPECT_THROW(runIsolated(opts(), 0, [](ChildOutput&) { throw BackendUnavailable("x", "no context"); }),
               BackendUnavailable);
  try {
    runIsolated(opts(), 0, [](ChildOutput&) { throw std::runtime_error("shader did not link"); });
    FAIL() << "no exception";
  } catch (const BackendError& e) {
    EXPECT_NE(std::string(e.what()).find("shader did not link"), std::string::npos) << e.what();
  }
  try {
    runIsolated(opts(), 0, [](ChildOutput&) { _exit(7); });
    FAIL() << "no exception";
  } catch (const BackendError& e) {
    EXPECT_NE(std::string(e.what()).find("exited with status 7"), std::string::npos) << e.what();
  }
}

// ---- contexts ---------------------------------------------------------------

struct ContextCase {
  const char* name;
  bool egl;
  const char* driver;
  EglOptions egl_options;
};

std::string caseName(const testing::TestParamInfo<ContextCase>& i) { return i.param.name; }
void PrintTo(const ContextCase& c, std::ostream* os) { *os << c.name; }

class Context : public testing::TestWithParam<ContextCase> {};

std::unique_ptr<GlContext> make(const ContextCase& c, int w, int h) {
  return c.egl ? createEglContext(c.egl_options, w, h) : createOsmesaContext(w, h);
}

IsolateOptions driverOpts(const ContextCase& c) {
  IsolateOptions o = opts(120);
  o.env = {{"GALLIUM_DRIVER", c.driver}, {"LIBGL_ALWAYS_SOFTWARE", "1"}};
  return o;
}

TEST_P(Context, CreatesWithRequestedDriver) {
  const ContextCase c = GetParam();
  IsolatedResult r;
  try {
    r = runIsolated(driverOpts(c), 0, [&](ChildOutput& out) {
      auto ctx = make(c, 8, 8);
      out.renderer = ctx->renderer();
      out.version = ctx->version();
    });
  } catch (const BackendUnavailable& e) {
    GTEST_SKIP() << "no context on this machine: " << e.what();
  }
  EXPECT_NE(r.renderer.find(c.driver), std::string::npos) << r.renderer;
  EXPECT_FALSE(r.version.empty());
  if (c.egl && c.egl_options.core_profile) {
    EXPECT_NE(r.version.find("Core"), std::string::npos) << r.version;
  }
  RecordProperty("renderer", r.renderer);
  RecordProperty("version", r.version);
}

const float kQuad[] = {-1, -1, 1, -1, 1, 1, -1, -1, 1, 1, -1, 1};  // two triangles, full viewport

/// Compatibility profile: an unlit quad through the legacy vertex array path.
void drawQuadLegacy(const Api& g, const float* rgba) {
  g.Color4f(rgba[0], rgba[1], rgba[2], rgba[3]);
  g.EnableClientState(GL_VERTEX_ARRAY);
  g.VertexPointer(2, GL_FLOAT, 0, kQuad);
  g.DrawArrays(GL_TRIANGLES, 0, 6);
}

GLuint compile(const Api& g, GLenum type, const char* src) {
  const GLuint sh = g.CreateShader(type);
  g.ShaderSource(sh, 1, &src, nullptr);
  g.CompileShader(sh);
  GLint ok = 0;
  g.GetShaderiv(sh, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[1024] = {};
    g.GetShaderInfoLog(sh, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("compile: ") + log);
  }
  return sh;
}

/// Core profile: the same quad through a VBO, a VAO and a GLSL 3.30 program.
void drawQuadCore(const Api& g, const float* rgba) {
  const GLuint vs = compile(g, GL_VERTEX_SHADER,
                            "#version 330 core\nlayout(location = 0) in vec2 p;\n"
                            "void main() { gl_Position = vec4(p, 0.0, 1.0); }\n");
  const GLuint fs = compile(g, GL_FRAGMENT_SHADER,
                            "#version 330 core\nuniform vec4 c;\nout vec4 o;\nvoid main() { o = c; }\n");
  const GLuint prog = g.CreateProgram();
  g.AttachShader(prog, vs);
  g.AttachShader(prog, fs);
  g.LinkProgram(prog);
  GLint ok = 0;
  g.GetProgramiv(prog, GL_LINK_STATUS, &ok);
  if (!ok) throw std::runtime_error("link failed");
  g.UseProgram(prog);
  g.Uniform4fv(g.GetUniformLocation(prog, "c"), 1, rgba);
  GLuint vao = 0, vbo = 0;
  g.GenVertexArrays(1, &vao);
  g.BindVertexArray(vao);
  g.GenBuffers(1, &vbo);
  g.BindBuffer(GL_ARRAY_BUFFER, vbo);
  g.BufferData(GL_ARRAY_BUFFER, sizeof kQuad, kQuad, GL_STATIC_DRAW);
  g.VertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, nullptr);
  g.EnableVertexAttribArray(0);
  g.DrawArrays(GL_TRIANGLES, 0, 6);
}

// A full-viewport quad of colour (3, -2, 0.1234567, 0.5) with every clamp off must
// read back exactly: a float buffer, no 8-bit step (1/255 = 0.0039), no clamp.
TEST_P(Context, FloatBufferKeepsUnclampedFineValues) {
  const ContextCase c = GetParam();
  const bool core = c.egl && c.egl_options.core_profile;
  const float want[4] = {3.0f, -2.0f, 0.1234567f, 0.5f};
  IsolatedResult r;
  try {
    r = runIsolated(driverOpts(c), 4 * 16, [&](ChildOutput& out) {
      auto ctx = make(c, 4, 4);
      const Api& g = ctx->api();
      if (!g.ClampColor) throw BackendUnavailable("test", "no glClampColor");
      if (!core) {  // the vertex and fragment clamps are compatibility-only state
        g.ClampColor(kClampVertexColor, GL_FALSE);
        g.ClampColor(kClampFragmentColor, GL_FALSE);
      }
      g.ClampColor(kClampReadColor, GL_FALSE);
      g.ClearColor(0, 0, 0, 0);
      g.Clear(GL_COLOR_BUFFER_BIT);
      if (core) drawQuadCore(g, want);
      else drawQuadLegacy(g, want);
      g.Finish();
      g.ReadPixels(0, 0, 4, 4, GL_RGBA, GL_FLOAT, out.data);
      if (GLenum e = g.GetError(); e != GL_NO_ERROR) throw std::runtime_error(errorName(e));
    });
  } catch (const BackendUnavailable& e) {
    GTEST_SKIP() << "no context on this machine: " << e.what();
  }
  for (int p = 0; p < 16; ++p)
    for (int k = 0; k < 4; ++k) EXPECT_EQ(r.data[size_t(p * 4 + k)], want[k]) << "pixel " << p << " channel " << k;
}

INSTANTIATE_TEST_SUITE_P(
    Paths, Context,
    testing::Values(ContextCase{"osmesa_llvmpipe", false, "llvmpipe", {}},
                    ContextCase{"osmesa_softpipe", false, "softpipe", {}},
                    ContextCase{"egl_llvmpipe_compat", true, "llvmpipe", {false, 0, 0, ""}},
                    ContextCase{"egl_softpipe_compat33", true, "softpipe", {false, 3, 3, ""}},
                    ContextCase{"egl_llvmpipe_core33", true, "llvmpipe", {true, 3, 3, ""}},
                    ContextCase{"egl_softpipe_core33", true, "softpipe", {true, 3, 3, ""}}),
    caseName);

TEST(EglDevice, UnknownDeviceIsUnavailable) {
  EXPECT_THROW(runIsolated(opts(), 0, [](ChildOutput&) { createEglContext({false, 0, 0, "no-such-device"}, 4, 4); }),
               BackendUnavailable);
}

// ---- shared sample geometry -------------------------------------------------

SampleSet twoSamples() {
  SampleSet s;
  s.width = 4;
  s.height = 3;
  s.resize(2);
  const int px[2] = {1, 3}, py[2] = {2, 0};
  for (size_t i = 0; i < 2; ++i) {
    s.px[i] = px[i];
    s.py[i] = py[i];
    // Object space = window space here (identity transforms in the test's head).
    const float x = float(px[i]), y = float(py[i]);
    s.pos_obj[0][i] = x + 0.75f, s.pos_obj[1][i] = y + 0.75f, s.pos_obj[2][i] = 0;
    s.tri_a_obj[0][i] = x + 0.75f, s.tri_a_obj[1][i] = y + 0.10f, s.tri_a_obj[2][i] = 0;
    s.tri_b_obj[0][i] = x + 0.10f, s.tri_b_obj[1][i] = y + 0.75f, s.tri_b_obj[2][i] = 0;
    for (int k = 0; k < 3; ++k) s.nrm_obj[k][i] = float(k + 1 + 10 * i);
    for (int k = 0; k < 4; ++k) s.color[k][i] = 0.1f * float(k + 1) + float(i);
  }
  s.front_facing = {1, 0};
  return s;
}

double signedArea(const float* p) {  // 2 x signed area of the triangle's xy
  return (p[3] - p[0]) * (p[7] - p[1]) - (p[6] - p[0]) * (p[4] - p[1]);
}

TEST(Draw, WindingFollowsFacingAndSampleIsLast) {
  const SampleSet s = twoSamples();
  const SampleTriangles t = buildSampleTriangles(s, false);
  ASSERT_EQ(t.vertexCount(), 6u);
  // Triangle edges: |B-A| spans 0.65 in x and y, so 2*area = ±0.65².
  EXPECT_NEAR(signedArea(&t.position[0]), +0.4225, 1e-6);  // front: counter-clockwise
  EXPECT_NEAR(signedArea(&t.position[9]), -0.4225, 1e-6);  // back: clockwise
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(t.position[(i * 3 + 2) * 3 + 0], s.pos_obj[0][i]);
    EXPECT_EQ(t.position[(i * 3 + 2) * 3 + 1], s.pos_obj[1][i]);
    for (int v = 0; v < 3; ++v) {
      for (int k = 0; k < 3; ++k) EXPECT_EQ(t.normal[(i * 3 + v) * 3 + k], s.nrm_obj[k][i]);
      for (int k = 0; k < 4; ++k) EXPECT_EQ(t.color[(i * 3 + v) * 4 + k], s.color[k][i]);
    }
  }
  const SampleTriangles z = buildSampleTriangles(s, true);
  for (float c : z.color) EXPECT_EQ(c, 0.0f);

  const std::vector<float> il = buildInterleavedSampleTriangles(s, false);
  ASSERT_EQ(il.size(), 6 * kInterleavedStride);
  for (size_t v = 0; v < 6; ++v) {
    for (int k = 0; k < 3; ++k) EXPECT_EQ(il[v * kInterleavedStride + size_t(k)], t.position[v * 3 + size_t(k)]);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(il[v * kInterleavedStride + kInterleavedNormalOffset + size_t(k)], t.normal[v * 3 + size_t(k)]);
    for (int k = 0; k < 4; ++k) EXPECT_EQ(il[v * kInterleavedStride + kInterleavedColorOffset + size_t(k)], t.color[v * 4 + size_t(k)]);
  }
}

TEST(Draw, ExtractReadsRowZeroAtTheBottom) {
  const SampleSet s = twoSamples();
  std::vector<float> rgba(4 * 3 * 4);
  for (size_t i = 0; i < rgba.size(); ++i) rgba[i] = float(i);
  const std::vector<float> v = extractSamples(rgba, 4, 3, s);
  ASSERT_EQ(v.size(), 8u);
  // sample 0 at (1, 2): index (2*4 + 1)*4 = 36; sample 1 at (3, 0): 12.
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(v[size_t(k)], float(36 + k));
    EXPECT_EQ(v[size_t(4 + k)], float(12 + k));
  }
  EXPECT_THROW(extractSamples(rgba, 3, 3, s), std::invalid_argument);       // x = 3 outside
  EXPECT_THROW(extractSamples(std::vector<float>(8), 4, 3, s), std::invalid_argument);  // too small
}

}  // namespace
}  // namespace glp::gl
