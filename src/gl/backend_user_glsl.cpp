#include "gl/backend_user_glsl.hpp"
#include "core/shell_word.hpp"

#include <map>
#include <sstream>

#include "gl/common_worker.hpp"
#include "core/errors.hpp"
#include "gl/gl_api.hpp"
#include "gl/gl_calls.hpp"
#include "reference/samples.hpp"
#include "core/scene.hpp"

namespace glp {
namespace {

constexpr GLenum kVertexProgramTwoSide = 0x8643;  // GL_VERTEX_PROGRAM_TWO_SIDE (GL 2.0)
constexpr GLenum kColorSum = 0x8458;              // GL_COLOR_SUM (GL 1.4)

std::string infoLog(const gl::Api& g, GLuint object, bool program) {
  GLint len = 0;
  if (program) g.GetProgramiv(object, GL_INFO_LOG_LENGTH, &len);
  else g.GetShaderiv(object, GL_INFO_LOG_LENGTH, &len);
  std::string log(size_t(std::max(len, 1)), '\0');
  if (program) g.GetProgramInfoLog(object, GLsizei(log.size()), nullptr, log.data());
  else g.GetShaderInfoLog(object, GLsizei(log.size()), nullptr, log.data());
  return log.c_str();
}

/// The linked programs of one shader, by define block; kept with the context.
struct UserPrograms {
  std::map<std::string, GLuint> by_defines;
};

constexpr const char* kCompileFailure = "does not compile";

}  // namespace

std::string userGlslDefines(const LightingState& s) {
  std::ostringstream d;
  d << "#define GLP_MAX_LIGHTS 8\n";
  for (int i = 0; i < kMaxLights; ++i) d << "#define GLP_LIGHT" << i << " " << (s.lights[size_t(i)].enabled ? 1 : 0) << "\n";
  d << "#define GLP_LOCAL_VIEWER " << int(s.model.local_viewer) << "\n"
    << "#define GLP_TWO_SIDE " << int(s.model.two_side) << "\n"
    << "#define GLP_SEPARATE_SPECULAR " << int(s.model.separate_specular) << "\n"
    << "#define GLP_NORMALIZE " << int(s.normalize) << "\n"
    << "#define GLP_RESCALE_NORMAL " << int(s.rescale_normal) << "\n"
    << "#define GLP_COLOR_MATERIAL " << int(s.color_material.enabled) << "\n"
    << "#define GLP_COLOR_MATERIAL_FACE " << gl::enumHex(gl::glFaceEnum(s.color_material.face)) << "\n"
    << "#define GLP_COLOR_MATERIAL_MODE " << gl::enumHex(gl::glColorMaterialModeEnum(s.color_material.mode)) << "\n";
  return d.str();
}

std::string userGlslSource(const std::string& source, const LightingState& s) {
  return insertAfterVersionLine(source, userGlslDefines(s));
}

std::string insertAfterVersionLine(const std::string& source, const std::string& block) {
  // After the #version line (it must stay first), or at the very top.
  size_t line_start = 0;
  int line = 1;
  while (line_start < source.size()) {
    const size_t end = source.find('\n', line_start);
    const std::string text = source.substr(line_start, end == std::string::npos ? std::string::npos : end - line_start);
    const size_t first = text.find_first_not_of(" \t");
    if (first != std::string::npos && text.compare(first, 8, "#version") == 0) {
      const size_t after = end == std::string::npos ? source.size() : end + 1;
      return source.substr(0, after) + (end == std::string::npos ? "\n" : "") + block + "#line " +
             std::to_string(line + 1) + "\n" + source.substr(after);
    }
    if (end == std::string::npos) break;
    line_start = end + 1;
    ++line;
  }
  return block + "#line 1\n" + source;
}

UserGlslBackend::UserGlslBackend(std::string name, std::string path, std::string source, std::string driver)
    : FixedFunctionBackend(Platform::Egl, std::move(driver)),
      name_(std::move(name)),
      path_(std::move(path)),
      source_(std::move(source)) {}

std::string UserGlslBackend::id() const { return "user-glsl:" + name_; }

std::string UserGlslBackend::description() const {
  return "user GLSL vertex shader " + path_ + " under the legacy lighting state, fixed-function fragment stage, " +
         "EGL compatibility context on Mesa llvmpipe, RGBA32F FBO";
}

void UserGlslBackend::beforeDraw(const gl::Api& g, const Scene& scene, const Pass& pass) const {
  (void)scene;
  const LightingState& s = pass.state;
  const std::string defines = userGlslDefines(s);
  UserPrograms& cache = gl::contextAttachment<UserPrograms>();
  auto it = cache.by_defines.find(defines);
  if (it == cache.by_defines.end()) {
    const std::string text = userGlslSource(source_, s);
    const char* src = text.c_str();
    const GLuint sh = g.CreateShader(GL_VERTEX_SHADER);
    g.ShaderSource(sh, 1, &src, nullptr);
    g.CompileShader(sh);
    GLint ok = 0;
    g.GetShaderiv(sh, GL_COMPILE_STATUS, &ok);
    if (!ok) {
      const std::string log = infoLog(g, sh, false);
      g.DeleteShader(sh);
      throw std::runtime_error("vertex shader " + path_ + " " + kCompileFailure + ": " + log);
    }
    const GLuint prog = g.CreateProgram();
    g.AttachShader(prog, sh);
    g.LinkProgram(prog);
    g.DeleteShader(sh);
    g.GetProgramiv(prog, GL_LINK_STATUS, &ok);
    if (!ok) {
      const std::string log = infoLog(g, prog, true);
      g.DeleteProgram(prog);
      throw std::runtime_error("vertex shader " + path_ + " " + kCompileFailure + " (link): " + log);
    }
    it = cache.by_defines.emplace(defines, prog).first;
  }
  const GLuint prog = it->second;
  g.UseProgram(prog);
  auto setBool = [&](const char* name, bool v) {
    const GLint loc = g.GetUniformLocation(prog, name);
    if (loc >= 0) g.Uniform1i(loc, v ? 1 : 0);
  };
  auto setInt = [&](const char* name, int v) {
    const GLint loc = g.GetUniformLocation(prog, name);
    if (loc >= 0) g.Uniform1i(loc, v);
  };
  for (int i = 0; i < kMaxLights; ++i)
    setBool(("glp_light_enabled[" + std::to_string(i) + "]").c_str(), s.lights[size_t(i)].enabled);
  setBool("glp_local_viewer", s.model.local_viewer);
  setBool("glp_two_side", s.model.two_side);
  setBool("glp_separate_specular", s.model.separate_specular);
  setBool("glp_normalize", s.normalize);
  setBool("glp_rescale_normal", s.rescale_normal);
  setBool("glp_color_material", s.color_material.enabled);
  setInt("glp_color_material_face", int(gl::glFaceEnum(s.color_material.face)));
  setInt("glp_color_material_mode", int(gl::glColorMaterialModeEnum(s.color_material.mode)));
  if (s.model.two_side) g.Enable(kVertexProgramTwoSide);
  else g.Disable(kVertexProgramTwoSide);
  if (s.model.separate_specular) g.Enable(kColorSum);
  else g.Disable(kColorSum);
  if (const GLenum e = g.GetError(); e != GL_NO_ERROR)
    throw std::runtime_error("GL error after binding the user program: " + gl::errorName(e));
}

void UserGlslBackend::checkCompiles(double timeout_s) {
  if (auto why = unavailableReason()) throw BackendUnavailable(id(), *why);
  // A one-light scene draws every pass through beforeDraw once.
  const std::vector<Scene> scenes = parseScene(
      R"({"mesh": {"type": "plane", "level": 1}, "image": {"width": 4, "height": 4}, "lights": [{}]})",
      "user-glsl-compile-check.json");
  const Scene& scene = scenes.at(0);
  const SampleSet samples = sceneSamples(scene);
  setTimeout(timeout_s);
  try {
    render(scene, samples, makePasses(scene.state));
  } catch (const BackendError& e) {
    const std::string what = e.what();
    if (what.find(kCompileFailure) != std::string::npos) throw InputError(path_, "", what);
    // A crash or a hang at draw time: the sweep records it on every case.
  }
}

std::string UserGlslBackend::replayCommand(const std::string& scene_file) const {
  return "glparity sweep --scene " + shellWord(scene_file) + " --user-glsl " + shellWord(name() + "=" + path()) +
         " --reduce none";
}

}  // namespace glp
