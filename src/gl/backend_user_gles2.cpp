#include "gl/backend_user_gles2.hpp"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "core/errors.hpp"
#include "core/format.hpp"
#include "core/scene.hpp"
#include "core/shell_word.hpp"
#include "gl/backend_user_glsl.hpp"
#include "gl/common_draw.hpp"
#include "gl/common_isolate.hpp"
#include "gl/common_passes.hpp"
#include "gl/common_worker.hpp"
#include "gl/gl_calls.hpp"
#include "gl/gles2_context.hpp"
#include "reference/samples.hpp"

namespace glp {
namespace {

using clock_type = std::chrono::steady_clock;

double msSince(clock_type::time_point t0) {
  return std::chrono::duration<double, std::milli>(clock_type::now() - t0).count();
}

// Markers of what checkCompiles turns into bad input.
constexpr const char* kCompileFailure = "does not compile";
constexpr const char* kContractMismatch = "does not match the contract";

// Attribute locations, bound before linking.
constexpr GLuint kVertexLoc = 0, kNormalLoc = 1, kColorLoc = 2, kCornerLoc = 3;

void checkGl(const gl::Gles2Api& g, const std::string& where) {
  GLenum e = g.GetError();
  if (e == GL_NO_ERROR) return;
  std::string all = gl::errorName(e);
  for (int k = 0; k < 8 && (e = g.GetError()) != GL_NO_ERROR; ++k) all += ", " + gl::errorName(e);
  throw BackendError("gl", "GL error after " + where + ": " + all);
}

gl::IsolateOptions isolateOptions(const std::string& id, double timeout_s) {
  return gl::driverIsolateOptions(id, "llvmpipe", timeout_s, true);
}

#ifdef GLP_HAVE_EGL
std::shared_ptr<gl::GlContext> makeContext(int w, int h) {
  return gl::reuseContext("gles2/llvmpipe/" + std::to_string(w) + "x" + std::to_string(h),
                          [&]() -> std::unique_ptr<gl::GlContext> {
                            auto ctx = gl::createGles2Context(w, h);
                            const std::string renderer = ctx->renderer();
                            if (renderer.find("llvmpipe") == std::string::npos)
                              throw BackendUnavailable(ctx->platform(), "asked for Gallium driver llvmpipe but got "
                                                                        "renderer '" + renderer + "'");
                            return ctx;
                          });
}
#endif

std::string glTypeName(GLenum t) {
  switch (t) {
    case GL_FLOAT: return "float";
    case GL_FLOAT_VEC2: return "vec2";
    case GL_FLOAT_VEC3: return "vec3";
    case GL_FLOAT_VEC4: return "vec4";
    case GL_INT: return "int";
    case GL_INT_VEC2: return "ivec2";
    case GL_INT_VEC3: return "ivec3";
    case GL_INT_VEC4: return "ivec4";
    case GL_BOOL: return "bool";
    case GL_BOOL_VEC2: return "bvec2";
    case GL_BOOL_VEC3: return "bvec3";
    case GL_BOOL_VEC4: return "bvec4";
    case GL_FLOAT_MAT2: return "mat2";
    case GL_FLOAT_MAT3: return "mat3";
    case GL_FLOAT_MAT4: return "mat4";
    default: return gl::enumHex(t);
  }
}

bool typeFits(Gles2Slot::Type want, GLenum got) {
  using T = Gles2Slot::Type;
  switch (want) {
    case T::Vec4: return got == GL_FLOAT_VEC4;
    case T::Vec3: return got == GL_FLOAT_VEC3;
    case T::Float: return got == GL_FLOAT;
    case T::Mat4: return got == GL_FLOAT_MAT4;
    case T::Mat3: return got == GL_FLOAT_MAT3;
    case T::Flag: return got == GL_BOOL || got == GL_INT || got == GL_FLOAT;
    case T::Enum: return got == GL_INT || got == GL_FLOAT;
  }
  return false;
}

std::string infoLog(const gl::Gles2Api& g, GLuint object, bool program) {
  GLint len = 0;
  if (program) g.GetProgramiv(object, GL_INFO_LOG_LENGTH, &len);
  else g.GetShaderiv(object, GL_INFO_LOG_LENGTH, &len);
  std::string log(size_t(std::max(len, 1)), '\0');
  if (program) g.GetProgramInfoLog(object, GLsizei(log.size()), nullptr, log.data());
  else g.GetShaderInfoLog(object, GLsizei(log.size()), nullptr, log.data());
  return log.c_str();
}

/// A linked program: its uniforms' locations and types by name, every element of an
/// array by its own name ("u[3]", "lights[3].ambient").
struct Program {
  GLuint id = 0;
  struct Active {
    GLint location = -1;
    GLenum type = 0;
  };
  std::map<std::string, Active> uniforms;
  bool vertex = false, normal = false, color = false, corner = false;  // active attributes
};

/// The programs of one shader, by the state's define block; kept with the context.
struct Programs {
  std::map<std::string, Program> by_defines;
};

GLuint compile(const gl::Gles2Api& g, GLenum type, const std::string& text, const std::string& what) {
  const char* src = text.c_str();
  const GLuint sh = g.CreateShader(type);
  g.ShaderSource(sh, 1, &src, nullptr);
  g.CompileShader(sh);
  GLint ok = 0;
  g.GetShaderiv(sh, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    const std::string log = infoLog(g, sh, false);
    g.DeleteShader(sh);
    throw BackendError("gl", what + " " + kCompileFailure + ": " + log);
  }
  return sh;
}

Program link(const gl::Gles2Api& g, const std::string& source, const std::string& path, const UserGles2Names& names,
             const LightingState& s) {
  const std::string vs_text = userGles2VertexSource(source, s);
  const GLuint vs = compile(g, GL_VERTEX_SHADER, vs_text, "vertex shader " + path);
  GLuint fs = 0;
  try {
    fs = compile(g, GL_FRAGMENT_SHADER, userGles2FragmentSource(source, names, s),
                 "glparity's fragment shader for the varyings of " + path);
  } catch (...) {
    g.DeleteShader(vs);
    throw;
  }
  Program p;
  p.id = g.CreateProgram();
  g.AttachShader(p.id, vs);
  g.AttachShader(p.id, fs);
  g.BindAttribLocation(p.id, kVertexLoc, names.name("glp_Vertex").c_str());
  g.BindAttribLocation(p.id, kNormalLoc, names.name("glp_Normal").c_str());
  g.BindAttribLocation(p.id, kColorLoc, names.name("glp_Color").c_str());
  g.BindAttribLocation(p.id, kCornerLoc, kGles2SampleCorner);
  g.LinkProgram(p.id);
  g.DeleteShader(vs);
  g.DeleteShader(fs);
  GLint ok = 0;
  g.GetProgramiv(p.id, GL_LINK_STATUS, &ok);
  if (!ok) {
    const std::string log = infoLog(g, p.id, true);
    g.DeleteProgram(p.id);
    throw BackendError("gl", "vertex shader " + path + " " + kCompileFailure + " (link with glparity's fragment shader): " + log);
  }
  GLint count = 0, max_len = 0;
  char buf[512];
  auto fail = [&](const std::string& what) {
    g.DeleteProgram(p.id);
    throw BackendError("gl", "vertex shader " + path + " " + kContractMismatch + ": " + what);
  };
  // Attributes: their types.
  g.GetProgramiv(p.id, GL_ACTIVE_ATTRIBUTES, &count);
  for (GLint i = 0; i < count; ++i) {
    GLint size = 0;
    GLenum type = 0;
    GLsizei len = 0;
    g.GetActiveAttrib(p.id, GLuint(i), sizeof buf, &len, &size, &type, buf);
    const std::string n(buf, size_t(len));
    auto check = [&](const char* key, bool& seen, std::initializer_list<GLenum> fits, const char* want) {
      if (n != names.name(key)) return;
      seen = true;
      for (GLenum f : fits)
        if (f == type) return;
      fail("attribute '" + n + "'" + (n == key ? "" : " (" + std::string(key) + ")") + " is declared " + glTypeName(type) + "; the contract has " + want);
    };
    check("glp_Vertex", p.vertex, {GL_FLOAT_VEC4, GL_FLOAT_VEC3}, "vec4 (or vec3)");
    check("glp_Normal", p.normal, {GL_FLOAT_VEC3, GL_FLOAT_VEC4}, "vec3");
    check("glp_Color", p.color, {GL_FLOAT_VEC4}, "vec4");
    if (n == kGles2SampleCorner) p.corner = true;
  }
  // Uniforms: every element by name.
  g.GetProgramiv(p.id, GL_ACTIVE_UNIFORMS, &count);
  (void)max_len;
  for (GLint i = 0; i < count; ++i) {
    GLint size = 0;
    GLenum type = 0;
    GLsizei len = 0;
    g.GetActiveUniform(p.id, GLuint(i), sizeof buf, &len, &size, &type, buf);
    std::string n(buf, size_t(len));
    if (n.size() > 3 && n.compare(n.size() - 3, 3, "[0]") == 0) {
      const std::string base = n.substr(0, n.size() - 3);
      for (GLint k = 0; k < size; ++k) {
        const std::string e = base + "[" + std::to_string(k) + "]";
        p.uniforms[e] = {g.GetUniformLocation(p.id, e.c_str()), type};
      }
      p.uniforms[base] = {g.GetUniformLocation(p.id, base.c_str()), type};
    } else {
      p.uniforms[n] = {g.GetUniformLocation(p.id, n.c_str()), type};
    }
  }
  // The contract's uniforms the program uses must have the contract's types.
  for (const Gles2Slot& slot : userGles2Slots()) {
    if (slot.role != Gles2Slot::Role::Uniform) continue;
    for (int l = slot.per_light ? 0 : -1; l < (slot.per_light ? kMaxLights : 0); ++l) {
      const std::string n = names.name(slot.key, l);
      const auto it = p.uniforms.find(n);
      if (it == p.uniforms.end() || typeFits(slot.type, it->second.type)) continue;
      fail("uniform '" + n + "'" + (n == slot.key ? "" : " (" + slot.key + ")") + " is declared " + glTypeName(it->second.type) +
           "; the contract has " + glslTypeName(slot.type) +
           (slot.type == Gles2Slot::Type::Flag ? " (or int, float)"
            : slot.type == Gles2Slot::Type::Enum ? " (or float)"
                                                 : ""));
    }
  }
  return p;
}

void setUniforms(const gl::Gles2Api& g, const Program& p, const UserGles2Names& names, const LightingState& s,
                 const Scene& scene, const SampleSet& samples) {
  // The projection the samples are drawn with (gl::sampleDrawProjection: moved for
  // samples at the pixel centres).
  for (const Gles2UniformValue& u : userGles2Uniforms(s, scene.eyeFromObject, gl::sampleDrawProjection(scene, samples))) {
    const auto it = p.uniforms.find(names.name(u.slot->key, u.light));
    if (it == p.uniforms.end() || it->second.location < 0) continue;  // not used: fine
    const GLint loc = it->second.location;
    switch (it->second.type) {
      case GL_FLOAT_VEC4: g.Uniform4fv(loc, 1, u.value.data()); break;
      case GL_FLOAT_VEC3: g.Uniform3fv(loc, 1, u.value.data()); break;
      case GL_FLOAT_MAT4: g.UniformMatrix4fv(loc, 1, GL_FALSE, u.value.data()); break;
      case GL_FLOAT_MAT3: g.UniformMatrix3fv(loc, 1, GL_FALSE, u.value.data()); break;
      case GL_FLOAT: g.Uniform1f(loc, u.value[0]); break;
      default: g.Uniform1i(loc, GLint(u.value[0])); break;  // bool, int
    }
  }
}

/// The vertices: three per sample, each the sample itself, and the corners' offsets in
/// normalized device coordinates (A at window offset (0.75, 0.10), B at (0.10, 0.75), C the
/// sample; the order and winding of gl/common_draw.hpp).
struct Arrays {
  std::vector<float> position, normal, color, corner;
  GLsizei count = 0;
};

Arrays arrays(const SampleSet& samples, bool zero_color, int width, int height) {
  const gl::SampleTriangles t = gl::buildSampleTriangles(samples, zero_color, gl::SampleShape::Triangles);
  Arrays a;
  a.count = GLsizei(t.vertexCount());
  a.normal = t.normal;
  a.color = t.color;
  a.position.resize(t.position.size());
  a.corner.resize(size_t(a.count) * 2);
  const float sx = 2.0f / float(width), sy = 2.0f / float(height);
  const float d = kCornerNear - kSampleOffset;  // the corners' window offset from the sample
  for (size_t i = 0; i < samples.size(); ++i) {
    // Drawn B, A, C (counter-clockwise) or A, B, C (clockwise), the front ones turning as
    // glFrontFace says (common_draw.hpp).
    const bool ccw = (samples.front_facing[i] != 0) != samples.front_face_cw;
    const int corners[3] = {ccw ? 1 : 0, ccw ? 0 : 1, 2};
    for (int k = 0; k < 3; ++k) {
      const size_t v = i * 3 + size_t(k);
      for (int c = 0; c < 3; ++c) a.position[v * 3 + size_t(c)] = samples.pos_obj[size_t(c)][i];
      const int corner = corners[k];
      a.corner[v * 2 + 0] = corner == 1 ? d * sx : 0.0f;  // B: x moves
      a.corner[v * 2 + 1] = corner == 0 ? d * sy : 0.0f;  // A: y moves
    }
  }
  return a;
}

void pointAt(const gl::Gles2Api& g, const Program& p, const Arrays& a) {
  auto attrib = [&](bool active, GLuint loc, GLint size, const std::vector<float>& v) {
    if (!active) {
      g.DisableVertexAttribArray(loc);
      return;
    }
    g.EnableVertexAttribArray(loc);
    g.VertexAttribPointer(loc, size, GL_FLOAT, GL_FALSE, 0, v.data());
  };
  attrib(p.vertex, kVertexLoc, 3, a.position);
  attrib(p.normal, kNormalLoc, 3, a.normal);
  attrib(p.color, kColorLoc, 4, a.color);
  attrib(p.corner, kCornerLoc, 2, a.corner);
}

bool hasSpecular(const LightingState& s) {
  for (const TermId& t : activeTerms(s))
    if (t.kind == TermKind::Specular) return true;
  return false;
}

}  // namespace

UserGles2Backend::UserGles2Backend(std::string name, std::string path, std::string source, std::string map_path,
                                   UserGles2Names names)
    : name_(std::move(name)),
      path_(std::move(path)),
      source_(std::move(source)),
      map_path_(std::move(map_path)),
      names_(std::move(names)) {}

std::string UserGles2Backend::id() const { return "user-gles2:" + name_; }

std::string UserGles2Backend::description() const {
  return "user GLSL ES 1.00 vertex shader " + path_ + (map_path_.empty() ? "" : " (names mapped by " + map_path_ + ")") +
         " with glparity's fragment shader, OpenGL ES 2.0 through EGL surfaceless on Mesa llvmpipe, RGBA8 framebuffer "
         "object read back as GL_UNSIGNED_BYTE";
}

std::optional<std::string> UserGles2Backend::notApplicable(const Scene& scene) const {
  const LightingState& s = scene.state;
  if (scene.mesh.point_size > 0) return "the GLES2 contract draws the samples' tiny triangles; a points mesh needs gl_PointSize";
  if (s.normal_type != AttribType::Float || s.color_type != AttribType::Float)
    return "the GLES2 contract's glp_Normal and glp_Color are float attributes; integer and GL_FIXED arrays are "
           "checked on the fixed-function evaluators";
  if (!hasSpecular(s)) return std::nullopt;
  if (s.specular_model == SpecularModel::Phong) return "the Phong R·V model has no fixed-function counterpart";
  if (!s.clamp_color && s.model.separate_specular)
    return "GLES 2.0 has no glClampColor: under separate specular, GL_CLAMP_VERTEX_COLOR FALSE adds the unclamped "
           "primary and secondary colours, and the contract's colours are the clamped ones (an 8-bit buffer clamps "
           "only their sum)";
  return std::nullopt;
}

std::optional<std::string> UserGles2Backend::unavailableReason() {
  if (unavailable_) return *unavailable_;
#ifndef GLP_HAVE_EGL
  unavailable_ = std::optional<std::string>("built without EGL (GLP_WITH_EGL=OFF)");
#else
  try {
    gl::runIsolated(isolateOptions(id(), 60), 0, [&](gl::ChildOutput& out) {
      auto ctx = makeContext(4, 4);
      out.renderer = ctx->renderer();
    });
    unavailable_ = std::optional<std::string>();
  } catch (const std::exception& e) {
    unavailable_ = std::optional<std::string>(e.what());
  }
#endif
  return *unavailable_;
}

RenderOutput UserGles2Backend::render(const Scene& scene, const SampleSet& samples, const std::vector<Pass>& passes) {
#ifndef GLP_HAVE_EGL
  (void)scene, (void)samples, (void)passes;
  throw BackendUnavailable(id(), "built without EGL (GLP_WITH_EGL=OFF)");
#else
  auto body = [&](gl::ChildOutput& out) {
    const auto t_setup = clock_type::now();
    std::shared_ptr<gl::GlContext> holder = makeContext(scene.width, scene.height);
    const auto& ctx = static_cast<const gl::Gles2Context&>(*holder);
    out.context_ms = msSince(t_setup);
    const gl::Gles2Api& g = ctx.es();
    out.renderer = ctx.renderer();
    out.version = ctx.version();
    checkGl(g, "context creation");
    const Arrays vertices = arrays(samples, false, scene.width, scene.height);
    std::optional<Arrays> black;
    g.Disable(GL_CULL_FACE);
    g.Disable(GL_BLEND);
    g.Disable(GL_DEPTH_TEST);
    g.Disable(GL_DITHER);  // on initially; it may move a value by a step of the buffer
    g.FrontFace(gl::sampleFrontFace(samples));
    g.PixelStorei(GL_PACK_ALIGNMENT, 1);
    g.ClearColor(0, 0, 0, 0);
    checkGl(g, "state setup");
    Programs& cache = gl::contextAttachment<Programs>();
    out.setup_ms += msSince(t_setup);
    std::vector<unsigned char> bytes(size_t(scene.width) * size_t(scene.height) * 4);
    std::vector<float> rgba(bytes.size());
    const size_t per_pass = samples.size() * 4;
    auto draw = [&](size_t k) {
      const Pass& pass = passes[k];
      const std::string key = userGlslDefines(pass.state);
      auto it = cache.by_defines.find(key);
      if (it == cache.by_defines.end()) {
        const auto t_compile = clock_type::now();
        it = cache.by_defines.emplace(key, link(g, source_, path_, names_, pass.state)).first;
        out.compile_ms += msSince(t_compile);
        ++out.programs_compiled;
      }
      const Program& p = it->second;
      g.UseProgram(p.id);
      setUniforms(g, p, names_, pass.state, scene, samples);
      const Arrays* v = &vertices;
      if (pass.zero_vertex_color) {
        if (!black) black = arrays(samples, true, scene.width, scene.height);
        v = &*black;
      }
      pointAt(g, p, *v);
      g.Clear(GL_COLOR_BUFFER_BIT);
      g.DrawArrays(GL_TRIANGLES, 0, v->count);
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
      isolateOptions(id(), timeout_s_), passes.size() * samples.size() * 4, body, scene, samples, passes,
      [this](const Scene& s, const SampleSet& ss, const std::vector<Pass>& ps) { return render(s, ss, ps); });
  return gl::sampleOutputFrom(r, passes.size(), samples.size());
#endif
}

void UserGles2Backend::checkCompiles(double timeout_s) {
  if (auto why = unavailableReason()) throw BackendUnavailable(id(), *why);
  // A one-light scene draws every pass once.
  const std::vector<Scene> scenes = parseScene(
      R"({"mesh": {"type": "plane", "level": 1}, "image": {"width": 4, "height": 4}, "lights": [{}]})",
      "user-gles2-compile-check.json");
  const Scene& scene = scenes.at(0);
  const SampleSet samples = rasterizeSamples(scene.mesh, scene.eyeFromObject, scene.clipFromEye, scene.width, scene.height);
  setTimeout(timeout_s);
  try {
    render(scene, samples, makePasses(scene.state));
  } catch (const BackendError& e) {
    const std::string what = e.what();
    if (what.find(kCompileFailure) != std::string::npos || what.find(kContractMismatch) != std::string::npos)
      throw InputError(path_, "", what);
    // A crash or a hang at draw time: the sweep records it on every case.
  }
}

std::string UserGles2Backend::replayCommand(const std::string& scene_file) const {
  return "glparity sweep --scene " + shellWord(scene_file) + " --user-gles2 " +
         shellWord(name_ + "=" + path_ + (map_path_.empty() ? "" : ",map=" + map_path_)) + " --reduce none";
}

std::unique_ptr<UserGles2Backend> makeUserGles2Backend(const std::string& arg) {
  std::string rest = arg, map_path;
  if (const size_t at = rest.rfind(",map="); at != std::string::npos) {
    map_path = rest.substr(at + 5);
    rest = rest.substr(0, at);
    if (map_path.empty()) throw InputError("--user-gles2", arg, "',map=' names no mapping file");
  }
  const size_t eq = rest.find('=');
  const std::string path = eq == std::string::npos ? rest : rest.substr(eq + 1);
  if (path.empty()) throw InputError("--user-gles2", arg, "names no shader file ([NAME=]FILE[,map=MAP])");
  const std::string name =
      fmt::nameComponent(eq == std::string::npos ? std::filesystem::path(path).stem().string() : rest.substr(0, eq));
  auto slurp = [](const std::string& p, std::string& out) {
    std::ifstream f(p, std::ios::binary);
    if (!f || std::filesystem::is_directory(p)) return false;
    std::ostringstream text;
    text << f.rdbuf();
    out = text.str();
    return true;
  };
  std::string source, map_text;
  if (!slurp(path, source)) throw InputError(path, "", "cannot read the user GLSL ES shader (--user-gles2)");
  UserGles2Names names;
  if (!map_path.empty()) {
    if (!slurp(map_path, map_text)) throw InputError(map_path, "", "cannot read the mapping file (--user-gles2 ...,map=)");
    names = UserGles2Names::fromMapping(map_text, map_path);
  }
  checkUserGles2Source(source, path, names, map_path);
  return std::make_unique<UserGles2Backend>(name, path, std::move(source), map_path, std::move(names));
}

}  // namespace glp
