// The GLES 1.1 context of gles1_context.hpp: EGL surfaceless (egl_common.hpp), an RGBA8 OES
// framebuffer object.
#include "gl/gles1_context.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <dlfcn.h>

#include <cstdlib>

#include "core/errors.hpp"
#include "gl/egl_common.hpp"
#include "gl/egl_dispatch.hpp"  // eglGetProcAddress below: the process's EGL library

namespace glp::gl {

bool Gles1Api::load(Gles1GetProc primary, Gles1GetProc fallback, std::vector<std::string>* missing) {
  bool ok = true;
#define GLP_GLES1_LOAD(ret, name, params)                                                  \
  name = reinterpret_cast<ret(GLAPIENTRY*) params>(primary("gl" #name));                   \
  if (!name && fallback) name = reinterpret_cast<ret(GLAPIENTRY*) params>(fallback("gl" #name)); \
  if (!name) {                                                                            \
    ok = false;                                                                           \
    if (missing) missing->push_back("gl" #name);                                          \
  }
  GLP_GLES1_FUNCTIONS(GLP_GLES1_LOAD)
#undef GLP_GLES1_LOAD
  return ok;
}

namespace {

void* eglProc(const char* name) { return reinterpret_cast<void*>(eglGetProcAddress(name)); }

/// The GLES 1.1 library, opened on first need with RTLD_LOCAL (its gl* names stay out of the
/// process's global scope), for what the EGL's eglGetProcAddress does not give: the one
/// $GLP_GLES1_LIBRARY names; else, with the system's EGL, libGLESv1_CM.so.1; with an
/// implementation's libEGL ($GLP_EGL_LIBRARY) and no $GLP_GLES1_LIBRARY, none (never the
/// system's, which would mix two implementations in one context).
void* libraryProc(const char* name) {
  static void* lib = [] {
    const char* gles1 = std::getenv("GLP_GLES1_LIBRARY");
    const char* egl = std::getenv("GLP_EGL_LIBRARY");
    if (gles1 && *gles1) return dlopen(gles1, RTLD_NOW | RTLD_LOCAL);
    if (egl && *egl) return static_cast<void*>(nullptr);
    return dlopen("libGLESv1_CM.so.1", RTLD_NOW | RTLD_LOCAL);
  }();
  return lib ? dlsym(lib, name) : nullptr;
}

class EglGles1Context final : public Gles1Context {
 public:
  EglGles1Context(int w, int h) {
    try {
      init(w, h);
    } catch (...) {
      release();
      throw;
    }
  }
  ~EglGles1Context() override { release(); }
  std::string platform() const override { return "egl-surfaceless-gles1"; }
  const Gles1Api& es() const override { return es_; }

 private:
  void init(int w, int h) {
    requireFramebufferSize("egl-gles1", w, h);
    width_ = w;
    height_ = h;
    EglRequest r;
    r.who = "egl-gles1";
    r.entries = &eglEntryPoints;
    r.api = EGL_OPENGL_ES_API;
    r.api_name = "EGL_OPENGL_ES_API";
    r.renderable = EGL_OPENGL_ES_BIT;
    r.renderable_name = "EGL_OPENGL_ES_BIT";
    r.context_attribs = {EGL_CONTEXT_CLIENT_VERSION, 1, EGL_NONE};
    r.context_name = "EGL_CONTEXT_CLIENT_VERSION 1";
    egl_.open(r);
    std::vector<std::string> missing;
    if (!es_.load(&eglProc, &libraryProc, &missing))
      throw BackendUnavailable("egl-gles1", "missing GLES 1.1 entry points: " + joinNames(missing));
    api_.GetString = es_.GetString;
    api_.GetError = es_.GetError;
    const std::string v = version();
    if (v.rfind("OpenGL ES-CM 1.", 0) != 0 && v.rfind("OpenGL ES-CL 1.", 0) != 0)
      throw BackendUnavailable("egl-gles1", "asked for an OpenGL ES 1.1 context but got '" + v + "'");
    const std::string gl_ext = getString(api_, GL_EXTENSIONS);
    for (const char* need : {"GL_OES_framebuffer_object", "GL_OES_rgb8_rgba8"})
      if (!hasExtension(gl_ext.c_str(), need))
        throw BackendUnavailable("egl-gles1", std::string(need) + " is missing (" + v + ")");
    makeFramebuffer();
  }

  void makeFramebuffer() {
    const Gles1Api& g = es_;
    while (g.GetError() != GL_NO_ERROR) {
    }
    g.GenFramebuffersOES(1, &fbo_);
    g.GenRenderbuffersOES(1, &rbo_);
    g.BindRenderbufferOES(GL_RENDERBUFFER, rbo_);
    g.RenderbufferStorageOES(GL_RENDERBUFFER, kRgba8Oes, width_, height_);
    g.BindFramebufferOES(GL_FRAMEBUFFER, fbo_);
    g.FramebufferRenderbufferOES(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, rbo_);
    const GLenum status = g.CheckFramebufferStatusOES(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE)
      throw BackendUnavailable("egl-gles1", "RGBA8 framebuffer object incomplete: status " + enumHex(status));
    g.Viewport(0, 0, width_, height_);
    if (const GLenum e = g.GetError(); e != GL_NO_ERROR)
      throw BackendUnavailable("egl-gles1", "framebuffer setup: " + errorName(e));
  }

  void release() {
    if (egl_.hasContext()) {
      if (fbo_ && es_.DeleteFramebuffersOES) es_.DeleteFramebuffersOES(1, &fbo_);
      if (rbo_ && es_.DeleteRenderbuffersOES) es_.DeleteRenderbuffersOES(1, &rbo_);
    }
    egl_.release();
  }

  Gles1Api es_;
  EglDisplayContext egl_;
  GLuint fbo_ = 0, rbo_ = 0;
};

}  // namespace

std::unique_ptr<Gles1Context> createGles1Context(int width, int height) {
  return std::make_unique<EglGles1Context>(width, height);
}

}  // namespace glp::gl
