#include "gl/backend_fixed.hpp"

#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdlib>
#include <optional>

#include "gl/common_context.hpp"
#include "gl/common_devices.hpp"
#include "gl/common_draw.hpp"
#include "gl/common_isolate.hpp"
#include "gl/common_mesh.hpp"
#include "gl/common_passes.hpp"
#include "gl/common_worker.hpp"
#include "gl/gl_calls.hpp"
#include "gl/implementations.hpp"
#include "core/errors.hpp"

namespace glp {
namespace {

using gl::Api;
using clock_type = std::chrono::steady_clock;

double msSince(clock_type::time_point t0) {
  return std::chrono::duration<double, std::milli>(clock_type::now() - t0).count();
}

/// Throws BackendError naming `where` when glGetError reports anything.
void checkGl(const Api& g, const std::string& where) {
  GLenum e = g.GetError();
  if (e == GL_NO_ERROR) return;
  std::string all = gl::errorName(e);
  for (int k = 0; k < 8 && (e = g.GetError()) != GL_NO_ERROR; ++k) all += ", " + gl::errorName(e);
  throw BackendError("gl", "GL error after " + where + ": " + all);
}

/// The calls of each pass (gl/gl_calls.hpp: the ones `glparity state` prints), built once
/// per render.
std::vector<gl::GlCallList> passCalls(const Scene& scene, const SampleSet* samples, const std::vector<Pass>& passes) {
  std::vector<gl::GlCallList> calls;
  calls.reserve(passes.size());
  const glm::dmat4 proj = samples ? gl::sampleDrawProjection(scene, *samples) : scene.clipFromEye;
  for (const Pass& pass : passes) calls.push_back(gl::lightingCalls(pass.state, proj, scene.eyeFromObject));
  return calls;
}

/// Sets the whole legacy state of one pass: the scene's call list, then the colour clamps
/// the pass reads with. Term passes read raw, unclamped terms; a clamping Sum pass clamps
/// the lit colours (vertex clamp) and the primary + secondary colour sum (fragment clamp),
/// as GL 2.1 does. The read clamp is on for it too: Mesa 22 OSMesa treats its GL_FLOAT
/// buffer as fixed point and so skips the fragment clamp (measured: the sum with separate
/// specular reached 1.27); clamping on read restores what an 8-bit buffer would hold and
/// is a no-op where the fragment clamp works (EGL RGBA32F FBO).
void setPassState(const Api& g, const gl::GlCallList& calls, bool clamp) {
  gl::makeCalls(g, calls);
  g.ClampColor(gl::kClampVertexColor, clamp ? GL_TRUE : GL_FALSE);
  g.ClampColor(gl::kClampFragmentColor, clamp ? GL_TRUE : GL_FALSE);
  g.ClampColor(gl::kClampReadColor, clamp ? GL_TRUE : GL_FALSE);
}

/// Makes the context this backend asks for and checks that the driver is the one
/// requested (GALLIUM_DRIVER is only a request).
std::unique_ptr<gl::GlContext> createContext(FixedFunctionBackend::Platform p, const std::string& driver,
                                             const std::string& device, int w, int h, bool rgba8 = false) {
  std::unique_ptr<gl::GlContext> ctx;
  if (p == FixedFunctionBackend::Platform::Osmesa) {
    ctx = gl::createOsmesaContext(w, h, rgba8);
  } else {
    // The implementation's default compatibility version first (llvmpipe 4.5);
    // softpipe tops out at 3.3 compatibility, so fall back to explicit versions.
    const std::array<std::pair<int, int>, 4> versions{{{0, 0}, {3, 3}, {3, 0}, {2, 1}}};
    const std::string egl_device = device.empty() ? "" : gl::eglDeviceSelector(device);
    std::string first_error;
    for (auto [major, minor] : versions) {
      try {
        ctx = gl::createEglContext(gl::EglOptions{false, major, minor, egl_device, rgba8}, w, h);
        break;
      } catch (const BackendUnavailable& e) {
        if (first_error.empty()) first_error = e.what();
      }
    }
    if (!ctx) throw BackendUnavailable("egl", first_error);
  }
  const std::string renderer = ctx->renderer();
  if (device.empty() && renderer.find(driver) == std::string::npos)
    throw BackendUnavailable(ctx->platform(), "asked for Gallium driver " + driver + " but got renderer '" +
                                                  renderer + "'");
  if (!ctx->api().ClampColor)
    throw BackendUnavailable(ctx->platform(), "glClampColor is missing (GL " + ctx->version() +
                                                  "); unclamped term passes need GL 3.0");
  return ctx;
}

/// The context of a render: a new one, or inside a persistent worker the one it keeps
/// (common_worker.hpp).
std::shared_ptr<gl::GlContext> makeContext(FixedFunctionBackend::Platform p, const std::string& driver,
                                           const std::string& device, int w, int h, bool rgba8) {
  const std::string key = std::to_string(int(p)) + "/" + driver + "/" + device + "/" + std::to_string(w) + "x" +
                          std::to_string(h) + (rgba8 ? "/rgba8" : "");
  return gl::reuseContext(key, [&] { return createContext(p, driver, device, w, h, rgba8); });
}

gl::IsolateOptions isolateOptions(const std::string& id, const std::string& driver, double timeout_s,
                                  bool egl, bool device = false) {
  // On an EGL device the device's own driver runs (a GPU vendor's library included).
  return gl::driverIsolateOptions(id, device ? "" : driver, timeout_s, egl);
}

}  // namespace

EvaluatorTraits FixedFunctionBackend::traits() const {
  return EvaluatorTraits{kind(), device_.empty() ? gl::galliumDriverNamed(driver_) : GalliumDriver::None, ClientApi::DesktopGl};
}

FixedFunctionBackend::FixedFunctionBackend(Platform platform, std::string driver, std::string device, bool rgba8)
    : platform_(platform), driver_(std::move(driver)), device_(std::move(device)), rgba8_(rgba8) {}

std::string FixedFunctionBackend::id() const {
  if (!device_.empty()) return "ff-egl-device:" + device_;
  return std::string(platform_ == Platform::Osmesa ? "ff-osmesa" : "ff-egl") + (driver_.empty() ? "" : "-" + driver_) +
         (rgba8_ ? "-rgba8" : "") + (impl_ ? "@" + impl_->name : "");
}

gl::IsolateOptions FixedFunctionBackend::isolation(double timeout_s) const {
  gl::IsolateOptions o = isolateOptions(id(), driver_, timeout_s, platform_ == Platform::Egl, !device_.empty());
  if (impl_)
    for (auto& kv : impl_->childEnvironment()) o.env.push_back(std::move(kv));
  return o;
}

std::string FixedFunctionBackend::description() const {
  if (impl_ && driver_.empty())
    return std::string("legacy GL lighting (glLight/glMaterial) on the library's own renderer through EGL surfaceless, "
                       "compatibility profile, ") +
           (rgba8_ ? "RGBA8 FBO read back as GL_UNSIGNED_BYTE" : "RGBA32F FBO") + ", from " + impl_->describe();
  if (impl_) {
    FixedFunctionBackend system(platform_, driver_, device_, rgba8_);
    return system.description() + ", from " + impl_->describe();
  }
  if (!device_.empty())
    return "legacy GL lighting (glLight/glMaterial) on EGL device " + device_ +
           " (its own driver), compatibility profile, RGBA32F FBO";
  if (rgba8_)
    return "legacy GL lighting (glLight/glMaterial) on Mesa " + driver_ +
           (platform_ == Platform::Osmesa ? " through OSMesa, 8-bit RGBA colour buffer"
                                          : " through EGL surfaceless, compatibility profile, RGBA8 FBO") +
           ", read back as GL_UNSIGNED_BYTE";
  return "legacy GL lighting (glLight/glMaterial) on Mesa " + driver_ +
         (platform_ == Platform::Osmesa ? " through OSMesa, GL_FLOAT colour buffer"
                                        : " through EGL surfaceless, compatibility profile, RGBA32F FBO");
}

std::optional<std::string> FixedFunctionBackend::notApplicable(const Scene& scene) const {
  if (scene.state.normal_type == AttribType::Fixed || scene.state.color_type == AttribType::Fixed)
    return "GL 2.1's glNormalPointer and glColorPointer take no GL_FIXED (OpenGL ES 1.1 does: the ff-gles1-* "
           "evaluators)";
  if (scene.state.specular_model != SpecularModel::Phong) return std::nullopt;
  for (const TermId& t : activeTerms(scene.state))
    if (t.kind == TermKind::Specular) return "the Phong R·V model has no fixed-function counterpart";
  return std::nullopt;
}

std::optional<std::string> FixedFunctionBackend::unavailableReason() {
  if (unavailable_) return *unavailable_;
  const Platform p = platform_;
  if (p == Platform::Osmesa) gl::preloadOsmesa();  // in this process, so that the child inherits it
  const std::string driver = driver_;
  const bool rgba8 = rgba8_;
  try {
    gl::runIsolated(isolation(60), 0,
                    [&](gl::ChildOutput& out) {
                      auto ctx = makeContext(p, driver, device_, 4, 4, rgba8);
                      out.renderer = ctx->renderer();
                    });
    unavailable_ = std::optional<std::string>();
  } catch (const std::exception& e) {
    unavailable_ = std::optional<std::string>(e.what());
  }
  return *unavailable_;
}

namespace {

/// The vertices one render draws, as client arrays: the samples' tiny triangles, or the
/// scene's mesh with its indices.
struct VertexSet {
  std::vector<float> position, normal, color;
  AttribType normal_type = AttribType::Float, color_type = AttribType::Float;
  std::vector<unsigned char> normal_packed, color_packed;  // gl::SampleTriangles
  std::vector<uint32_t> indices;
  bool indexed = false;  // mesh mode
  GLsizei vertex_count = 0;
  GLenum mode = GL_TRIANGLES;
};

/// `shape`: how the samples are drawn (gl::sampleShapeFor, or triangles always).
VertexSet vertexSet(const Scene& scene, const SampleSet* samples, bool zero_vertex_color, gl::SampleShape shape) {
  VertexSet v;
  if (samples) {
    gl::SampleTriangles t = gl::buildSampleTriangles(*samples, zero_vertex_color, shape);
    v.mode = gl::sampleDrawMode(shape);
    v.vertex_count = GLsizei(t.vertexCount());
    v.position = std::move(t.position);
    v.normal = std::move(t.normal);
    v.color = std::move(t.color);
    v.normal_type = t.normal_type;
    v.color_type = t.color_type;
    v.normal_packed = std::move(t.normal_packed);
    v.color_packed = std::move(t.color_packed);
  } else {
    gl::MeshArrays m = gl::buildMeshArrays(scene.mesh, zero_vertex_color);
    v.vertex_count = GLsizei(m.vertexCount());
    v.position = std::move(m.position);
    v.normal = std::move(m.normal);
    v.color = std::move(m.color);
    v.indices = std::move(m.indices);
    v.indexed = true;
  }
  return v;
}

void pointAt(const Api& g, const VertexSet& v) {
  g.VertexPointer(3, GL_FLOAT, 0, v.position.data());
  if (v.normal_type == AttribType::Float) g.NormalPointer(GL_FLOAT, 0, v.normal.data());
  else g.NormalPointer(attribTypeGlEnum(v.normal_type), 0, v.normal_packed.data());
  if (v.color_type == AttribType::Float) g.ColorPointer(4, GL_FLOAT, 0, v.color.data());
  else g.ColorPointer(4, attribTypeGlEnum(v.color_type), 0, v.color_packed.data());
}

void drawVertices(const Api& g, const VertexSet& v) {
  if (v.indexed) g.DrawElements(GL_TRIANGLES, GLsizei(v.indices.size()), GL_UNSIGNED_INT, v.indices.data());
  else g.DrawArrays(v.mode, 0, v.vertex_count);
}

}  // namespace

void FixedFunctionBackend::drawPasses(gl::ChildOutput& out, const Scene& scene, const SampleSet* samples,
                                      const std::vector<Pass>& passes) const {
  const auto t_setup = clock_type::now();
  auto ctx = makeContext(platform_, driver_, device_, scene.width, scene.height, rgba8_);
  out.context_ms = msSince(t_setup);
  const Api& g = ctx->api();
  out.renderer = ctx->renderer();
  out.version = ctx->version();
  checkGl(g, "context creation");
  gl::PassTarget target(g, scene, samples, id(), colorBits());
  const bool mesh = target.mesh();
  const gl::SampleShape shape = samples ? sampleShape(scene, *samples) : gl::SampleShape::Triangles;
  const VertexSet vertices = vertexSet(scene, samples, false, shape);
  std::optional<VertexSet> black;  // built only when a pass needs it
  g.Disable(GL_CULL_FACE);
  g.Disable(GL_BLEND);
  // Samples: every vertex of a tiny triangle carries the sample, the last provokes (a
  // point is its one vertex).
  g.ShadeModel(mesh ? GL_SMOOTH : GL_FLAT);
  g.PointSize(samples && samples->point_size > 0 ? float(samples->point_size) : 1.0f);
  if (!mesh && g.ProvokingVertex) g.ProvokingVertex(GL_LAST_VERTEX_CONVENTION);
  // glFrontFace itself is in each pass's calls (gl::lightingCalls).
  g.PixelStorei(GL_PACK_ALIGNMENT, 1);
  g.ClearColor(0, 0, 0, 0);
  g.EnableClientState(GL_VERTEX_ARRAY);
  g.EnableClientState(GL_NORMAL_ARRAY);
  g.EnableClientState(GL_COLOR_ARRAY);
  checkGl(g, mesh ? "mesh mode state setup" : "fixed state setup");
  out.setup_ms += msSince(t_setup);
  const size_t per_pass = target.floatsPerPass();
  const std::vector<gl::GlCallList> calls = passCalls(scene, samples, passes);

  for (size_t k = 0; k < passes.size(); ++k) {
    const Pass& pass = passes[k];
    const std::string label = target.passLabel(k, pass);
    const auto t0 = clock_type::now();
    setPassState(g, calls[k], pass.clamp);
    beforeDraw(g, scene, pass);
    const VertexSet* v = &vertices;
    if (pass.zero_vertex_color) {
      if (!black) black = vertexSet(scene, samples, true, shape);
      v = &*black;
    }
    pointAt(g, *v);
    checkGl(g, "lighting state setup of " + label);
    out.setup_ms += msSince(t0);

    const auto t1 = clock_type::now();
    g.Clear(target.clearBits());
    drawVertices(g, *v);
    g.Finish();
    checkGl(g, target.drawCall() + " of " + label);
    out.render_ms += msSince(t1);

    const auto t2 = clock_type::now();
    target.read(out.data + k * per_pass, mesh && k == 0 ? out.data + passes.size() * per_pass : nullptr);
    checkGl(g, "glReadPixels of " + label);
    out.readback_ms += msSince(t2);
  }

  // Timing mode (Backend::setTiming): every pass again in this context, as above.
  std::vector<float> scratch(timing_repeats_ > 0 ? per_pass : 0);
  gl::timeFrames(
      out, timing_warmup_, timing_repeats_, passes.size(),
      [&](size_t k) {
        const Pass& pass = passes[k];
        setPassState(g, calls[k], pass.clamp);
        const VertexSet* v = pass.zero_vertex_color ? &*black : &vertices;
        pointAt(g, *v);
        g.Clear(target.clearBits());
        drawVertices(g, *v);
        g.Finish();
      },
      [&](size_t) { target.read(scratch.data()); },
      [&](int r) { checkGl(g, (mesh ? "timed mesh frame " : "timed frame ") + std::to_string(r)); });
}

RenderOutput FixedFunctionBackend::render(const Scene& scene, const SampleSet& samples,
                                          const std::vector<Pass>& passes) {
  if (platform_ == Platform::Osmesa) gl::preloadOsmesa();  // before the fork: the child inherits it
  gl::IsolatedResult r = gl::runEvaluatorBody(
      isolation(timeout_s_),
      gl::PassTarget::floatCount(scene, &samples, passes.size()),
      [&](gl::ChildOutput& out) { drawPasses(out, scene, &samples, passes); },
      scene, samples, passes,
      [this](const Scene& s, const SampleSet& ss, const std::vector<Pass>& ps) { return render(s, ss, ps); });
  return gl::sampleOutputFrom(r, passes.size(), samples.size());
}

MeshRenderOutput FixedFunctionBackend::renderMesh(const Scene& scene, const std::vector<Pass>& passes) {
  if (rgba8_) throw BackendUnavailable(id(), "mesh mode draws into a float target; the 8-bit evaluators have none");
  if (platform_ == Platform::Osmesa) gl::preloadOsmesa();
  gl::IsolatedResult r =
      gl::runIsolated(isolation(timeout_s_),
                      gl::PassTarget::floatCount(scene, nullptr, passes.size()),
                      [&](gl::ChildOutput& out) { drawPasses(out, scene, nullptr, passes); });
  return gl::meshOutputFrom(r, passes.size(), scene.width, scene.height, false);
}

namespace {

double query(const Api& g, const GlQuery& q) {
  GLfloat f[4] = {0, 0, 0, 0};
  GLint i[4] = {0, 0, 0, 0};
  switch (q.fn) {
    case GlQuery::Fn::GetLightfv: g.GetLightfv(GLenum(q.a), GLenum(q.b), f); return f[0];
    case GlQuery::Fn::GetMaterialfv: g.GetMaterialfv(GLenum(q.a), GLenum(q.b), f); return f[0];
    case GlQuery::Fn::GetIntegerv: g.GetIntegerv(GLenum(q.a), i); return i[0];
  }
  return 0;
}

}  // namespace

std::vector<GlCallObservation> FixedFunctionBackend::probeCalls(const std::vector<GlCallProbe>& probes,
                                                                 std::string* renderer) {
  constexpr size_t kFloats = 5;  // setup error, error, further errors, before, after
  const Platform p = platform_;
  const std::string driver = driver_;
  auto body = [&](gl::ChildOutput& out) {
    // A fresh context: the probes must not inherit state from a render.
    auto ctx = createContext(p, driver, device_, 4, 4);
    const Api& g = ctx->api();
    out.renderer = ctx->renderer();
    out.version = ctx->version();
    checkGl(g, "context creation");
    for (size_t k = 0; k < probes.size(); ++k) {
      float* o = out.data + k * kFloats;
      gl::makeCall(g, probes[k].setup);
      o[0] = float(g.GetError());
      o[3] = float(query(g, probes[k].query));
      gl::makeCall(g, probes[k].call);
      const GLenum e = g.GetError();
      o[1] = float(e);
      int more = 0;
      while (more < 16 && g.GetError() != GL_NO_ERROR) ++more;
      o[2] = float(more);
      o[4] = float(query(g, probes[k].query));
      while (g.GetError() != GL_NO_ERROR) {
      }
    }
  };
  if (p == Platform::Osmesa) gl::preloadOsmesa();
  gl::IsolatedResult r = gl::runIsolated(
      isolation(timeout_s_), probes.size() * kFloats, body);
  std::vector<GlCallObservation> obs(probes.size());
  for (size_t k = 0; k < probes.size(); ++k) {
    const float* o = r.data.data() + k * kFloats;
    obs[k].setup_error = unsigned(o[0]);
    obs[k].error = unsigned(o[1]);
    obs[k].further_errors = unsigned(o[2]);
    obs[k].before = o[3];
    obs[k].after = o[4];
  }
  if (renderer) *renderer = r.renderer;
  return obs;
}

std::vector<std::unique_ptr<Backend>> makeFixedFunctionBackends() {
  std::vector<std::unique_ptr<Backend>> v;
#ifdef GLP_HAVE_OSMESA
  v.push_back(std::make_unique<FixedFunctionBackend>(FixedFunctionBackend::Platform::Osmesa, "llvmpipe"));
  v.push_back(std::make_unique<FixedFunctionBackend>(FixedFunctionBackend::Platform::Osmesa, "softpipe"));
#endif
#ifdef GLP_HAVE_EGL
  v.push_back(std::make_unique<FixedFunctionBackend>(FixedFunctionBackend::Platform::Egl, "llvmpipe"));
  v.push_back(std::make_unique<FixedFunctionBackend>(FixedFunctionBackend::Platform::Egl, "softpipe"));
#endif
  return v;
}

std::vector<std::unique_ptr<Backend>> makeRgba8FixedFunctionBackends() {
  std::vector<std::unique_ptr<Backend>> v;
#ifdef GLP_HAVE_OSMESA
  v.push_back(std::make_unique<FixedFunctionBackend>(FixedFunctionBackend::Platform::Osmesa, "llvmpipe", "", true));
  v.push_back(std::make_unique<FixedFunctionBackend>(FixedFunctionBackend::Platform::Osmesa, "softpipe", "", true));
#endif
#ifdef GLP_HAVE_EGL
  v.push_back(std::make_unique<FixedFunctionBackend>(FixedFunctionBackend::Platform::Egl, "llvmpipe", "", true));
  v.push_back(std::make_unique<FixedFunctionBackend>(FixedFunctionBackend::Platform::Egl, "softpipe", "", true));
#endif
  return v;
}

namespace gl {
FixedFunctionBackend* legacyStateProbe(Backend* b) {
  // A user's shader replaces the lighting, not the legacy state it is given.
  return dynamic_cast<FixedFunctionBackend*>(b);
}
}  // namespace gl

}  // namespace glp
