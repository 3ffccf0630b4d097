#include "gl/backend_gles1.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdlib>

#include "core/errors.hpp"
#include "gl/common_draw.hpp"
#include "gl/common_isolate.hpp"
#include "gl/common_passes.hpp"
#include "gl/common_worker.hpp"
#include "gl/gl_calls.hpp"
#include "gl/gles1_calls.hpp"
#include "gl/gles1_context.hpp"
#include "gl/gles1_fixed.hpp"
#include "gl/implementations.hpp"

namespace glp {
namespace {

using clock_type = std::chrono::steady_clock;

double msSince(clock_type::time_point t0) {
  return std::chrono::duration<double, std::milli>(clock_type::now() - t0).count();
}

void checkGl(const gl::Gles1Api& g, const std::string& where) {
  GLenum e = g.GetError();
  if (e == GL_NO_ERROR) return;
  std::string all = gl::errorName(e);
  for (int k = 0; k < 8 && (e = g.GetError()) != GL_NO_ERROR; ++k) all += ", " + gl::errorName(e);
  throw BackendError("gl", "GL error after " + where + ": " + all);
}

gl::IsolateOptions isolateOptions(const std::string& id, const std::string& driver, double timeout_s) {
  return gl::driverIsolateOptions(id, driver, timeout_s, true);
}

#ifdef GLP_HAVE_EGL
std::shared_ptr<gl::GlContext> makeContext(const std::string& driver, int w, int h) {
  return gl::reuseContext("gles1/" + driver + "/" + std::to_string(w) + "x" + std::to_string(h),
                          [&]() -> std::unique_ptr<gl::GlContext> {
                            auto ctx = gl::createGles1Context(w, h);
                            const std::string renderer = ctx->renderer();
                            if (renderer.find(driver) == std::string::npos)
                              throw BackendUnavailable(ctx->platform(), "asked for Gallium driver " + driver +
                                                                            " but got renderer '" + renderer + "'");
                            return ctx;
                          });
}
#endif

/// The samples' vertices as the arrays GL receives: floats, or GLfixed (16.16).
struct Arrays {
  std::vector<float> position, normal, color;
  std::vector<GLfixed> xposition, xnormal, xcolor;
  // Normals / colours the scene gives in an integer type go to GL in it (gl::SampleTriangles).
  AttribType normal_type = AttribType::Float, color_type = AttribType::Float;
  std::vector<unsigned char> normal_packed, color_packed;
  GLsizei count = 0;
};

std::vector<GLfixed> toFixedArray(const std::vector<float>& v) {
  std::vector<GLfixed> out(v.size());
  for (size_t i = 0; i < v.size(); ++i) out[i] = gl::toFixed(v[i]);
  return out;
}

Arrays arrays(const SampleSet& samples, bool zero_color, gl::SampleShape shape, bool fixed) {
  gl::SampleTriangles t = gl::buildSampleTriangles(samples, zero_color, shape);
  Arrays a;
  a.count = GLsizei(t.vertexCount());
  if (fixed) {
    a.xposition = toFixedArray(t.position);
    a.xnormal = toFixedArray(t.normal);
    a.xcolor = toFixedArray(t.color);
  } else {
    a.position = std::move(t.position);
    a.normal = std::move(t.normal);
    a.color = std::move(t.color);
  }
  a.normal_type = t.normal_type;
  a.color_type = t.color_type;
  a.normal_packed = std::move(t.normal_packed);
  a.color_packed = std::move(t.color_packed);
  return a;
}

void pointAt(const gl::Gles1Api& g, const Arrays& a, bool fixed) {
  if (fixed) {
    g.VertexPointer(3, GL_FIXED, 0, a.xposition.data());
    g.NormalPointer(GL_FIXED, 0, a.xnormal.data());
    g.ColorPointer(4, GL_FIXED, 0, a.xcolor.data());
  } else {
    g.VertexPointer(3, GL_FLOAT, 0, a.position.data());
    g.NormalPointer(GL_FLOAT, 0, a.normal.data());
    g.ColorPointer(4, GL_FLOAT, 0, a.color.data());
  }
  if (a.normal_type != AttribType::Float) g.NormalPointer(attribTypeGlEnum(a.normal_type), 0, a.normal_packed.data());
  if (a.color_type != AttribType::Float) g.ColorPointer(4, attribTypeGlEnum(a.color_type), 0, a.color_packed.data());
}

}  // namespace

Gles1Backend::Gles1Backend(std::string driver, bool fixed) : driver_(std::move(driver)), fixed_(fixed) {}

EvaluatorTraits Gles1Backend::traits() const {
  return EvaluatorTraits{kind(), gl::galliumDriverNamed(driver_), ClientApi::Gles1, fixed_};
}

std::string Gles1Backend::id() const {
  return std::string(fixed_ ? "ff-gles1-fixed" : "ff-gles1") + (driver_.empty() ? "" : "-" + driver_) +
         (impl_ ? "@" + impl_->name : "");
}

gl::IsolateOptions Gles1Backend::isolation(double timeout_s) const {
  gl::IsolateOptions o = isolateOptions(id(), driver_, timeout_s);
  if (impl_)
    for (auto& kv : impl_->childEnvironment()) o.env.push_back(std::move(kv));
  return o;
}

std::string Gles1Backend::description() const {
  return "OpenGL ES 1.1 lighting on " + (driver_.empty() ? "the library's own renderer" : "Mesa " + driver_) +
         " through EGL surfaceless, " +
         (fixed_ ? "16.16 fixed-point entry points (glLightxv, glMaterialxv, GL_FIXED arrays)"
                 : "float entry points (glLightfv, glMaterialfv, GL_FLOAT arrays)") +
         ", RGBA8 OES framebuffer object read back as GL_UNSIGNED_BYTE" +
         (impl_ ? ", from " + impl_->describe() : "");
}

std::optional<std::string> Gles1Backend::notApplicable(const Scene& scene) const {
  if (auto why = gl::gles1NotApplicable(scene.state)) return why;
  if (scene.state.normal_type == AttribType::Int)
    return "OpenGL ES 1.1's glNormalPointer takes GL_BYTE, GL_SHORT, GL_FIXED and GL_FLOAT, not GL_INT";
  if (isSignedInteger(scene.state.color_type))
    return std::string("OpenGL ES 1.1's glColorPointer takes GL_UNSIGNED_BYTE, GL_FIXED and GL_FLOAT, not ") +
           std::string(attribTypeGlName(scene.state.color_type));
  if (!fixed_) return std::nullopt;
  if (auto bad = gl::fixedRangeProblem(scene)) return "a value outside the 16.16 fixed-point range: " + *bad;
  for (const auto& p : scene.mesh.positions)
    for (int k = 0; k < 3; ++k)
      if (!gl::fitsFixed(p[k]))
        return "a value outside the 16.16 fixed-point range: a mesh position = " + std::to_string(p[k]) +
               " (a 16.16 GLfixed holds [-32768, 32768))";
  for (const auto& n : scene.mesh.normals)
    for (int k = 0; k < 3; ++k)
      if (!gl::fitsFixed(n[k]))
        return "a value outside the 16.16 fixed-point range: a mesh normal = " + std::to_string(n[k]) +
               " (a 16.16 GLfixed holds [-32768, 32768))";
  for (const auto& c : scene.mesh.colors)
    for (int k = 0; k < 4; ++k)
      if (!gl::fitsFixed(c[k]))
        return "a value outside the 16.16 fixed-point range: a mesh colour = " + std::to_string(c[k]) +
               " (a 16.16 GLfixed holds [-32768, 32768))";
  return std::nullopt;
}

void Gles1Backend::convertInputs(Scene& scene, SampleSet& samples) const {
  if (fixed_) gl::convertToFixed(scene, samples);
}

std::optional<std::string> Gles1Backend::unavailableReason() {
  if (unavailable_) return *unavailable_;
#ifndef GLP_HAVE_EGL
  unavailable_ = std::optional<std::string>("built without EGL (GLP_WITH_EGL=OFF)");
#else
  const std::string driver = driver_;
  try {
    gl::runIsolated(isolation(60), 0, [&](gl::ChildOutput& out) {
      auto ctx = makeContext(driver, 4, 4);
      out.renderer = ctx->renderer();
    });
    unavailable_ = std::optional<std::string>();
  } catch (const std::exception& e) {
    unavailable_ = std::optional<std::string>(e.what());
  }
#endif
  return *unavailable_;
}

RenderOutput Gles1Backend::render(const Scene& scene, const SampleSet& samples, const std::vector<Pass>& passes) {
#ifndef GLP_HAVE_EGL
  (void)scene, (void)samples, (void)passes;
  throw BackendUnavailable(id(), "built without EGL (GLP_WITH_EGL=OFF)");
#else
  const bool fixed = fixed_;
  const std::string driver = driver_;
  auto body = [&](gl::ChildOutput& out) {
    const auto t_setup = clock_type::now();
    if (fixed)
      if (auto bad = gl::fixedRangeProblem(scene, &samples))
        throw BackendError("gl", "a value outside the 16.16 fixed-point range: " + *bad);
    std::shared_ptr<gl::GlContext> holder = makeContext(driver, scene.width, scene.height);
    const auto& ctx = static_cast<const gl::Gles1Context&>(*holder);
    out.context_ms = msSince(t_setup);
    const gl::Gles1Api& g = ctx.es();
    out.renderer = ctx.renderer();
    out.version = ctx.version();
    checkGl(g, "context creation");
    const gl::SampleShape shape = gl::sampleShapeFor(scene, samples);
    const GLenum mode = gl::sampleDrawMode(shape);
    const Arrays vertices = arrays(samples, false, shape, fixed);
    std::optional<Arrays> black;
    g.Disable(GL_CULL_FACE);
    g.Disable(GL_BLEND);
    g.Disable(GL_DEPTH_TEST);
    g.Disable(GL_DITHER);  // on initially; it may move a value by a step of the buffer
    g.ShadeModel(GL_FLAT);  // GLES 1.1 flat shading takes the last vertex of a triangle
    g.PointSize(samples.point_size > 0 ? float(samples.point_size) : 1.0f);
    g.PixelStorei(GL_PACK_ALIGNMENT, 1);
    g.ClearColor(0, 0, 0, 0);
    g.EnableClientState(GL_VERTEX_ARRAY);
    g.EnableClientState(GL_NORMAL_ARRAY);
    g.EnableClientState(GL_COLOR_ARRAY);
    checkGl(g, "fixed state setup");
    out.setup_ms += msSince(t_setup);
    std::vector<unsigned char> bytes(size_t(scene.width) * size_t(scene.height) * 4);
    std::vector<float> rgba(bytes.size());
    const size_t per_pass = samples.size() * 4;
    auto draw = [&](size_t k) {
      const Pass& pass = passes[k];
      gl::makeGles1Calls(
          g, gl::gles1Calls(gl::lightingCalls(pass.state, gl::sampleDrawProjection(scene, samples), scene.eyeFromObject)),
          fixed);
      const Arrays* v = &vertices;
      if (pass.zero_vertex_color) {
        if (!black) black = arrays(samples, true, shape, fixed);
        v = &*black;
      }
      pointAt(g, *v, fixed);
      g.Clear(GL_COLOR_BUFFER_BIT);
      g.DrawArrays(mode, 0, v->count);
      g.Finish();
    };
    auto read = [&](float* dst) {
      g.ReadPixels(0, 0, scene.width, scene.height, GL_RGBA, GL_UNSIGNED_BYTE, bytes.data());
      for (size_t i = 0; i < bytes.size(); ++i) rgba[i] = float(bytes[i]) / 255.0f;
      gl::extractSamples(rgba.data(), rgba.size(), scene.width, scene.height, samples, dst);
    };
    for (size_t k = 0; k < passes.size(); ++k) {
      const std::string label = "pass " + std::to_string(k) + " (" + passes[k].term.label() + ")";
      const auto t1 = clock_type::now();
      draw(k);
      checkGl(g, "glDrawArrays of " + label);
      out.render_ms += msSince(t1);
      const auto t2 = clock_type::now();
      read(out.data + k * per_pass);
      checkGl(g, "glReadPixels of " + label);
      out.readback_ms += msSince(t2);
    }
    std::vector<float> scratch(timing_repeats_ > 0 ? per_pass : 0);
    gl::timeFrames(
        out, timing_warmup_, timing_repeats_, passes.size(), draw, [&](size_t) { read(scratch.data()); },
        [&](int r) { checkGl(g, "timed frame " + std::to_string(r)); });
  };
  gl::IsolatedResult r = gl::runEvaluatorBody(
      isolation(timeout_s_), passes.size() * samples.size() * 4, body, scene, samples, passes,
      [this](const Scene& s, const SampleSet& ss, const std::vector<Pass>& ps) { return render(s, ss, ps); });
  return gl::sampleOutputFrom(r, passes.size(), samples.size());
#endif
}

std::vector<std::unique_ptr<Backend>> makeGles1Backends() {
  std::vector<std::unique_ptr<Backend>> v;
#ifdef GLP_HAVE_EGL
  for (bool fixed : {false, true})
    for (const char* driver : {"llvmpipe", "softpipe"}) v.push_back(std::make_unique<Gles1Backend>(driver, fixed));
#endif
  return v;
}

}  // namespace glp
