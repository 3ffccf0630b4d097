#include "gl/backend_glsl.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <map>
#include <optional>

#include "core/errors.hpp"

#ifdef GLP_HAVE_EGL
#include "gl/common_context.hpp"
#include "gl/common_draw.hpp"
#include "gl/common_isolate.hpp"
#include "gl/common_mesh.hpp"
#include "gl/common_passes.hpp"
#include "gl/common_worker.hpp"
#endif
#include "gl/implementations.hpp"

namespace glp {

namespace {

bool nonZero(const dvec4& c) { return c.x != 0 || c.y != 0 || c.z != 0; }
void takeIfNonZero(dvec4& dst, const dvec4& scene) {
  if (nonZero(scene)) dst = scene;
}
void takeMaterial(Material& dst, const Material& scene) {
  takeIfNonZero(dst.ambient, scene.ambient);
  takeIfNonZero(dst.diffuse, scene.diffuse);
  takeIfNonZero(dst.specular, scene.specular);
  takeIfNonZero(dst.emission, scene.emission);
}

}  // namespace

LightingState glslProgramState(const LightingState& pass_state, const LightingState& scene_state) {
  LightingState s = pass_state;
  takeIfNonZero(s.model.ambient, scene_state.model.ambient);
  takeMaterial(s.front, scene_state.front);
  takeMaterial(s.back, scene_state.back);
  for (int i = 0; i < kMaxLights; ++i) {
    takeIfNonZero(s.lights[i].ambient, scene_state.lights[i].ambient);
    takeIfNonZero(s.lights[i].diffuse, scene_state.lights[i].diffuse);
    takeIfNonZero(s.lights[i].specular, scene_state.lights[i].specular);
  }
  return s;
}

EvaluatorTraits GlslBackend::traits() const {
  return EvaluatorTraits{kind(), gl::galliumDriverNamed(driver_), ClientApi::DesktopGl};
}

GlslBackend::GlslBackend(GlslOptions::Stage stage, std::string driver, GlslBug bug)
    : options_{stage, bug}, driver_(std::move(driver)) {}

GlslBackend::GlslBackend(const GlslOptions& options, std::string driver)
    : options_(options), driver_(std::move(driver)) {}

std::string GlslBackend::id() const {
  std::string id = std::string(options_.stage == GlslOptions::Stage::PerVertex ? "glsl-vertex" : "glsl-fragment") +
                   (options_.robust ? "-robust" : "") + (options_.uber ? "-uber" : "") +
                   (driver_.empty() ? "" : "-" + driver_);
  if (options_.bug != GlslBug::None) id += "+bug-" + glslBugName(options_.bug);
  if (impl_) id += "@" + impl_->name;
  return id;
}

std::string GlslBackend::description() const {
  std::string d = std::string("the project's GLSL lighting, ") +
                  (options_.stage == GlslOptions::Stage::PerVertex ? "per vertex" : "per fragment") +
                  ", on " + (driver_.empty() ? "the library's own renderer" : "Mesa " + driver_) +
                  " through EGL surfaceless, core 3.3, RGBA32F FBO";
  if (options_.robust) d += " (robust variant: scaled norms, guarded normalize and pow)";
  if (options_.uber) d += " (uber-shader variant: one program, every feature behind a uniform)";
  if (options_.bug != GlslBug::None) d += " (planted bug: " + glslBugName(options_.bug) + ")";
  if (impl_) d += ", from " + impl_->describe();
  return d;
}

#ifndef GLP_HAVE_EGL

std::optional<std::string> GlslBackend::unavailableReason() {
  return "built without EGL";
}

RenderOutput GlslBackend::render(const Scene&, const SampleSet&, const std::vector<Pass>&) {
  throw BackendUnavailable(id(), "built without EGL");
}

MeshRenderOutput GlslBackend::renderMesh(const Scene&, const std::vector<Pass>&) {
  throw BackendUnavailable(id(), "built without EGL");
}

std::vector<std::unique_ptr<Backend>> makeGlslBackends() { return {}; }

#else

namespace {

using gl::Api;
using clock_type = std::chrono::steady_clock;

double msSince(clock_type::time_point t0) {
  return std::chrono::duration<double, std::milli>(clock_type::now() - t0).count();
}

void checkGl(const Api& g, const std::string& backend, const std::string& where) {
  GLenum e = g.GetError();
  if (e == GL_NO_ERROR) return;
  std::string all = gl::errorName(e);
  for (int k = 0; k < 8 && (e = g.GetError()) != GL_NO_ERROR; ++k) all += ", " + gl::errorName(e);
  throw BackendError(backend, "GL error after " + where + ": " + all);
}

std::unique_ptr<gl::GlContext> createContext(const std::string& driver, int w, int h) {
  // Core 3.3: softpipe's highest core version, and enough for the generated GLSL.
  auto ctx = gl::createEglContext(gl::EglOptions{true, 3, 3, ""}, w, h);
  const std::string renderer = ctx->renderer();
  if (renderer.find(driver) == std::string::npos)
    throw BackendUnavailable(ctx->platform(), "asked for Gallium driver " + driver + " but got renderer '" +
                                                  renderer + "'");
  return ctx;
}

/// The context of a render: a new one, or inside a persistent worker the one it keeps
/// (common_worker.hpp), with its compiled programs.
std::shared_ptr<gl::GlContext> makeContext(const std::string& driver, int w, int h) {
  const std::string key = driver + "/" + std::to_string(w) + "x" + std::to_string(h);
  return gl::reuseContext(key, [&] { return createContext(driver, w, h); });
}

gl::IsolateOptions isolateOptions(const std::string& id, const std::string& driver, double timeout_s) {
  return gl::driverIsolateOptions(id, driver, timeout_s, true);
}

GLuint compileShader(const Api& g, GLenum type, const std::string& src, const std::string& backend,
                     const std::string& key) {
  const GLuint sh = g.CreateShader(type);
  const char* text = src.c_str();
  g.ShaderSource(sh, 1, &text, nullptr);
  g.CompileShader(sh);
  GLint ok = 0, len = 0;
  g.GetShaderiv(sh, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    g.GetShaderiv(sh, GL_INFO_LOG_LENGTH, &len);
    std::string log(size_t(std::max(len, 1)), '\0');
    g.GetShaderInfoLog(sh, GLsizei(log.size()), nullptr, log.data());
    g.DeleteShader(sh);
    throw BackendError(backend, std::string(type == GL_VERTEX_SHADER ? "vertex" : "fragment") +
                                    " shader of program " + key + " does not compile: " + log.c_str());
  }
  return sh;
}

/// A linked program and its uniform locations.
struct Program {
  GLuint id = 0;
  GlslProgramSource source;
  std::map<std::string, GLint> location;
};

Program linkProgram(const Api& g, GlslProgramSource src, const std::string& backend) {
  const GLuint vs = compileShader(g, GL_VERTEX_SHADER, src.vertex, backend, src.key);
  const GLuint fs = compileShader(g, GL_FRAGMENT_SHADER, src.fragment, backend, src.key);
  Program p;
  p.id = g.CreateProgram();
  g.AttachShader(p.id, vs);
  g.AttachShader(p.id, fs);
  g.LinkProgram(p.id);
  g.DeleteShader(vs);
  g.DeleteShader(fs);
  GLint ok = 0, len = 0;
  g.GetProgramiv(p.id, GL_LINK_STATUS, &ok);
  if (!ok) {
    g.GetProgramiv(p.id, GL_INFO_LOG_LENGTH, &len);
    std::string log(size_t(std::max(len, 1)), '\0');
    g.GetProgramInfoLog(p.id, GLsizei(log.size()), nullptr, log.data());
    throw BackendError(backend, "program " + src.key + " does not link: " + log.c_str());
  }
  // -1 for uniforms the compiler removed (e.g. an unused matrix): setting them is a no-op.
  for (const GlslUniform& u : src.uniforms) p.location[u.name] = g.GetUniformLocation(p.id, u.name.c_str());
  p.source = std::move(src);
  return p;
}

void setUniforms(const Api& g, const Program& p, const std::vector<GlslUniformValue>& values) {
  using T = GlslUniform::Type;
  for (const GlslUniformValue& v : values) {
    const GLint loc = p.location.at(v.name);
    if (loc < 0) continue;
    switch (v.type) {
      case T::Bool: g.Uniform1i(loc, v.value[0] != 0.0f ? 1 : 0); break;
      case T::Int: g.Uniform1i(loc, GLint(v.value[0])); break;
      case T::Float: g.Uniform1f(loc, v.value[0]); break;
      case T::Vec3: g.Uniform3fv(loc, 1, v.value.data()); break;
      case T::Vec4: g.Uniform4fv(loc, 1, v.value.data()); break;
      case T::Mat3: g.UniformMatrix3fv(loc, 1, GL_FALSE, v.value.data()); break;
      case T::Mat4: g.UniformMatrix4fv(loc, 1, GL_FALSE, v.value.data()); break;
    }
  }
}

/// The vertices of one render in a VBO, interleaved (attributes 0, 1, 2), bound to a
/// VAO: the samples' tiny triangles, or the scene's mesh with its indices in an element
/// buffer (recorded in the VAO).
struct Geometry {
  GLuint vao = 0, vbo = 0, ebo = 0;
  GLuint typed_vbo = 0;  // normals and colours the scene gives in an integer type
  GLsizei count = 0;  // vertices drawn, or indices in mesh mode
  bool indexed = false;
  GLenum mode = GL_TRIANGLES;
};

Geometry uploadGeometry(const Api& g, const Scene& scene, const SampleSet* samples, bool zero_vertex_color) {
  std::vector<float> v;
  gl::MeshArrays mesh;
  Geometry geo;
  if (samples) {
    const gl::SampleShape shape = gl::sampleShapeFor(scene, *samples);
    v = gl::buildInterleavedSampleTriangles(*samples, zero_vertex_color, shape);
    geo.count = GLsizei(v.size() / gl::kInterleavedStride);
    geo.mode = gl::sampleDrawMode(shape);
  } else {
    mesh = gl::buildMeshArrays(scene.mesh, zero_vertex_color);
    v = gl::interleave(mesh);
    geo.count = GLsizei(mesh.indices.size());
    geo.indexed = true;
  }
  g.GenVertexArrays(1, &geo.vao);
  g.BindVertexArray(geo.vao);
  g.GenBuffers(1, &geo.vbo);
  g.BindBuffer(GL_ARRAY_BUFFER, geo.vbo);
  g.BufferData(GL_ARRAY_BUFFER, GLsizeiptr(v.size() * sizeof(float)), v.data(), GL_STATIC_DRAW);
  if (geo.indexed) {
    g.GenBuffers(1, &geo.ebo);
    g.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, geo.ebo);
    g.BufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(mesh.indices.size() * sizeof(uint32_t)), mesh.indices.data(),
                 GL_STATIC_DRAW);
  }
  const GLsizei stride = GLsizei(gl::kInterleavedStride * sizeof(float));
  auto offset = [](size_t floats) { return reinterpret_cast<const void*>(floats * sizeof(float)); };
  g.VertexAttribPointer(kGlslPositionLocation, 3, GL_FLOAT, GL_FALSE, stride, offset(0));
  g.VertexAttribPointer(kGlslNormalLocation, 3, GL_FLOAT, GL_FALSE, stride, offset(gl::kInterleavedNormalOffset));
  g.VertexAttribPointer(kGlslColorLocation, 4, GL_FLOAT, GL_FALSE, stride, offset(gl::kInterleavedColorOffset));
  g.EnableVertexAttribArray(kGlslPositionLocation);
  g.EnableVertexAttribArray(kGlslNormalLocation);
  g.EnableVertexAttribArray(kGlslColorLocation);
  if (samples && (samples->normal_type != AttribType::Float || samples->color_type != AttribType::Float)) {
    // Integer normals / colours: normalized attributes of that type (glVertexAttribPointer
    // with normalized = GL_TRUE converts as glNormalPointer / glColorPointer do).
    const gl::SampleTriangles t = gl::buildSampleTriangles(*samples, zero_vertex_color, gl::sampleShapeFor(scene, *samples));
    std::vector<unsigned char> bytes(t.normal_packed);
    const size_t color_at = (bytes.size() + 15) / 16 * 16;
    bytes.resize(color_at);
    bytes.insert(bytes.end(), t.color_packed.begin(), t.color_packed.end());
    g.GenBuffers(1, &geo.typed_vbo);
    g.BindBuffer(GL_ARRAY_BUFFER, geo.typed_vbo);
    g.BufferData(GL_ARRAY_BUFFER, GLsizeiptr(bytes.size()), bytes.data(), GL_STATIC_DRAW);
    if (t.normal_type != AttribType::Float)
      g.VertexAttribPointer(kGlslNormalLocation, 3, t.normalGlType(), GL_TRUE, 0, nullptr);
    if (t.color_type != AttribType::Float)
      g.VertexAttribPointer(kGlslColorLocation, 4, t.colorGlType(), GL_TRUE, 0, reinterpret_cast<const void*>(color_at));
  }
  return geo;
}

void drawGeometry(const Api& g, const Geometry& geo) {
  if (geo.indexed) g.DrawElements(GL_TRIANGLES, geo.count, GL_UNSIGNED_INT, nullptr);
  else g.DrawArrays(geo.mode, 0, geo.count);
}

void freeGeometry(const Api& g, const Geometry& geo) {
  g.DeleteBuffers(1, &geo.vbo);
  if (geo.ebo) g.DeleteBuffers(1, &geo.ebo);
  if (geo.typed_vbo) g.DeleteBuffers(1, &geo.typed_vbo);
  g.DeleteVertexArrays(1, &geo.vao);
}

}  // namespace

std::optional<std::string> GlslBackend::notApplicable(const Scene& scene) const {
  if (scene.state.normal_type == AttribType::Fixed || scene.state.color_type == AttribType::Fixed)
    return "a core 3.3 context's glVertexAttribPointer takes no GL_FIXED (GL 4.1 added it)";
  return std::nullopt;
}

gl::IsolateOptions GlslBackend::isolation(double timeout_s) const {
  gl::IsolateOptions o = isolateOptions(id(), driver_, timeout_s);
  if (impl_)
    for (auto& kv : impl_->childEnvironment()) o.env.push_back(std::move(kv));
  return o;
}

std::optional<std::string> GlslBackend::unavailableReason() {
  if (unavailable_) return *unavailable_;
  const std::string driver = driver_;
  try {
    gl::runIsolated(isolation(60), 0, [&](gl::ChildOutput& out) {
      out.renderer = makeContext(driver, 4, 4)->renderer();
    });
    unavailable_ = std::optional<std::string>();
  } catch (const std::exception& e) {
    unavailable_ = std::optional<std::string>(e.what());
  }
  return *unavailable_;
}

void GlslBackend::drawPasses(gl::ChildOutput& out, const Scene& scene, const SampleSet* samples,
                             const std::vector<Pass>& passes) const {
  const std::string backend = id();
  const auto t_setup = clock_type::now();
  auto ctx = makeContext(driver_, scene.width, scene.height);
  out.context_ms = msSince(t_setup);
  const Api& g = ctx->api();
  out.renderer = ctx->renderer();
  out.version = ctx->version() + ", GLSL " + gl::getString(g, GL_SHADING_LANGUAGE_VERSION);
  checkGl(g, backend, "context creation");
  gl::PassTarget target(g, scene, samples, backend);
  const bool mesh = target.mesh();
  GlslOptions options = options_;
  if (mesh) options.interpolation = GlslOptions::Interpolation::Smooth;
  g.Disable(GL_CULL_FACE);
  g.Disable(GL_BLEND);
  if (!mesh && g.ProvokingVertex) g.ProvokingVertex(GL_LAST_VERTEX_CONVENTION);  // the sample is last
  g.FrontFace(scene.state.front_face_cw ? GL_CW : GL_CCW);  // gl_FrontFacing follows it
  g.PointSize(samples && samples->point_size > 0 ? float(samples->point_size) : 1.0f);
  g.PixelStorei(GL_PACK_ALIGNMENT, 1);
  g.ClearColor(0, 0, 0, 0);
  const Geometry geo = uploadGeometry(g, scene, samples, false);
  std::optional<Geometry> black;  // uploaded only when a pass needs it
  // Programs by GlslStateKey::text(). Samples mode keeps them with the context (a
  // worker's outlives the job); a mesh render has its own.
  std::map<std::string, Program> mesh_programs;
  auto& programs = mesh ? mesh_programs : gl::contextAttachment<std::map<std::string, Program>>();
  std::vector<const Program*> pass_program(passes.size());  // timing mode
  std::vector<std::vector<GlslUniformValue>> pass_uniforms(passes.size());
  checkGl(g, backend, mesh ? "mesh mode state and geometry setup" : "state and geometry setup");
  out.setup_ms += msSince(t_setup);
  const size_t per_pass = target.floatsPerPass();

  for (size_t k = 0; k < passes.size(); ++k) {
    const Pass& pass = passes[k];
    const std::string label = target.passLabel(k, pass);
    const auto t0 = clock_type::now();
    // The key first (as Mesa's ffvertex_prog.c): the source is generated only when no
    // program of this key exists yet.
    const GlslStateKey key = glslStateKey(glslProgramState(pass.state, scene.state), options);
    const std::string key_text = key.text();
    auto it = programs.find(key_text);
    if (it == programs.end()) {
      const auto tc = clock_type::now();
      it = programs.emplace(key_text, linkProgram(g, generateGlsl(key), backend)).first;
      out.compile_ms += msSince(tc);
      ++out.programs_compiled;
    }
    const Program& prog = it->second;
    g.UseProgram(prog.id);
    pass_program[k] = &prog;
    pass_uniforms[k] = glslUniformValues(prog.source, pass.state, scene.eyeFromObject,
                                         samples ? gl::sampleDrawProjection(scene, *samples) : scene.clipFromEye,
                                         pass.clamp);
    setUniforms(g, prog, pass_uniforms[k]);
    const Geometry* geom = &geo;
    if (pass.zero_vertex_color) {
      if (!black) black = uploadGeometry(g, scene, samples, true);
      geom = &*black;
    }
    g.BindVertexArray(geom->vao);
    checkGl(g, backend, "program and uniform setup of " + label);
    out.setup_ms += msSince(t0);

    const auto t1 = clock_type::now();
    g.Clear(target.clearBits());
    drawGeometry(g, *geom);
    g.Finish();
    checkGl(g, backend, target.drawCall() + " of " + label);
    out.render_ms += msSince(t1);

    const auto t2 = clock_type::now();
    target.read(out.data + k * per_pass, mesh && k == 0 ? out.data + passes.size() * per_pass : nullptr);
    checkGl(g, backend, "glReadPixels of " + label);
    out.readback_ms += msSince(t2);
  }

  // Timing mode (Backend::setTiming): every pass again in this context, with the
  // programs compiled above (uniforms set again, as a frame that changes state would).
  std::vector<float> scratch(timing_repeats_ > 0 ? per_pass : 0);
  gl::timeFrames(
      out, timing_warmup_, timing_repeats_, passes.size(),
      [&](size_t k) {
        g.UseProgram(pass_program[k]->id);
        setUniforms(g, *pass_program[k], pass_uniforms[k]);
        const Geometry& geom = passes[k].zero_vertex_color ? *black : geo;
        g.BindVertexArray(geom.vao);
        g.Clear(target.clearBits());
        drawGeometry(g, geom);
        g.Finish();
      },
      [&](size_t) { target.read(scratch.data()); },
      [&](int r) { checkGl(g, backend, (mesh ? "timed mesh frame " : "timed frame ") + std::to_string(r)); });
  // A worker's context outlives this render: free its geometry (programs are kept).
  freeGeometry(g, geo);
  if (black) freeGeometry(g, *black);
}

RenderOutput GlslBackend::render(const Scene& scene, const SampleSet& samples, const std::vector<Pass>& passes) {
  gl::IsolatedResult r = gl::runEvaluatorBody(
      isolation(timeout_s_), gl::PassTarget::floatCount(scene, &samples, passes.size()),
      [&](gl::ChildOutput& out) { drawPasses(out, scene, &samples, passes); }, scene, samples, passes,
      [this](const Scene& s, const SampleSet& ss, const std::vector<Pass>& ps) { return render(s, ss, ps); });
  return gl::sampleOutputFrom(r, passes.size(), samples.size());
}

MeshRenderOutput GlslBackend::renderMesh(const Scene& scene, const std::vector<Pass>& passes) {
  if (options_.uber) throw BackendUnavailable(id(), "the uber-shader variant has no mesh mode");
  gl::IsolatedResult r = gl::runIsolated(isolation(timeout_s_),
                                         gl::PassTarget::floatCount(scene, nullptr, passes.size()),
                                         [&](gl::ChildOutput& out) { drawPasses(out, scene, nullptr, passes); });
  return gl::meshOutputFrom(r, passes.size(), scene.width, scene.height,
                            options_.stage == GlslOptions::Stage::PerFragment);
}

std::vector<std::unique_ptr<Backend>> makeGlslBackends() {
  std::vector<std::unique_ptr<Backend>> v;
  for (const char* driver : {"llvmpipe", "softpipe"}) {
    v.push_back(std::make_unique<GlslBackend>(GlslOptions::Stage::PerVertex, driver));
    v.push_back(std::make_unique<GlslBackend>(GlslOptions::Stage::PerFragment, driver));
  }
  return v;
}

#endif  // GLP_HAVE_EGL

std::vector<std::unique_ptr<Backend>> makeUberGlslBackends() {
  std::vector<std::unique_ptr<Backend>> v;
#ifdef GLP_HAVE_EGL
  for (GlslOptions::Stage stage : {GlslOptions::Stage::PerVertex, GlslOptions::Stage::PerFragment}) {
    GlslOptions o;
    o.stage = stage;
    o.uber = true;
    v.push_back(std::make_unique<GlslBackend>(o, "llvmpipe"));
  }
#endif
  return v;
}

std::vector<std::unique_ptr<Backend>> makeRobustGlslBackends() {
  std::vector<std::unique_ptr<Backend>> v;
#ifdef GLP_HAVE_EGL
  for (const char* driver : {"llvmpipe", "softpipe"}) {
    for (GlslOptions::Stage stage : {GlslOptions::Stage::PerVertex, GlslOptions::Stage::PerFragment}) {
      GlslOptions o;
      o.stage = stage;
      o.robust = true;
      v.push_back(std::make_unique<GlslBackend>(o, driver));
    }
  }
#endif
  return v;
}

}  // namespace glp
