// The GLES 2.0 context of gles2_context.hpp: EGL surfaceless (egl_common.hpp), an RGBA8
// framebuffer object. Its EGL calls go to the linked libEGL, never to $GLP_EGL_LIBRARY
// (egl_dispatch.hpp): no --implementation kind names this evaluator.
#include "gl/gles2_context.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <dlfcn.h>

#include "core/errors.hpp"
#include "gl/egl_common.hpp"

#ifndef EGL_OPENGL_ES2_BIT
#define EGL_OPENGL_ES2_BIT 0x0004
#endif

namespace glp::gl {

bool Gles2Api::load(Gles2GetProc primary, Gles2GetProc fallback, std::vector<std::string>* missing) {
  bool ok = true;
#define GLP_GLES2_LOAD(ret, name, params)                                                      \
  name = reinterpret_cast<ret(GLAPIENTRY*) params>(primary("gl" #name));                       \
  if (!name && fallback) name = reinterpret_cast<ret(GLAPIENTRY*) params>(fallback("gl" #name)); \
  if (!name) {                                                                                \
    ok = false;                                                                               \
    if (missing) missing->push_back("gl" #name);                                              \
  }
  GLP_GLES2_FUNCTIONS(GLP_GLES2_LOAD)
#undef GLP_GLES2_LOAD
  return ok;
}

namespace {

constexpr const char* kWho = "egl-gles2";

// The linked libEGL's, as every EGL call of this context (EglRequest::entries below).
void* eglProc(const char* name) { return reinterpret_cast<void*>(linkedEglEntryPoints().GetProcAddress(name)); }

/// libGLESv2.so.2, opened on first need with RTLD_LOCAL (its gl* names stay out of the
/// process's global scope), for an EGL whose eglGetProcAddress gives no core functions.
void* libraryProc(const char* name) {
  static void* lib = dlopen("libGLESv2.so.2", RTLD_NOW | RTLD_LOCAL);
  return lib ? dlsym(lib, name) : nullptr;
}

class EglGles2Context final : public Gles2Context {
 public:
  EglGles2Context(int w, int h) {
    try {
      init(w, h);
    } catch (...) {
      release();
      throw;
    }
  }
  ~EglGles2Context() override { release(); }
  std::string platform() const override { return "egl-surfaceless-gles2"; }
  const Gles2Api& es() const override { return es_; }

 private:
  void init(int w, int h) {
    requireFramebufferSize(kWho, w, h);
    width_ = w;
    height_ = h;
    EglRequest r;
    r.who = kWho;
    r.entries = &linkedEglEntryPoints;
    r.api = EGL_OPENGL_ES_API;
    r.api_name = "EGL_OPENGL_ES_API";
    r.renderable = EGL_OPENGL_ES2_BIT;
    r.renderable_name = "EGL_OPENGL_ES2_BIT";
    r.context_attribs = {EGL_CONTEXT_CLIENT_VERSION, 2, EGL_NONE};
    r.context_name = "EGL_CONTEXT_CLIENT_VERSION 2";
    egl_.open(r);
    std::vector<std::string> missing;
    if (!es_.load(&eglProc, &libraryProc, &missing))
      throw BackendUnavailable(kWho, "missing GLES 2.0 entry points: " + joinNames(missing));
    api_.GetString = es_.GetString;
    api_.GetError = es_.GetError;
    // "OpenGL ES 2.0 ..." or a later, backwards-compatible version ("OpenGL ES 3.2 Mesa ...").
    const std::string v = version();
    const bool es2 = v.rfind("OpenGL ES 2.", 0) == 0;
    if (!es2 && v.rfind("OpenGL ES 3.", 0) != 0)
      throw BackendUnavailable(kWho, "asked for an OpenGL ES 2.0 context but got '" + v + "'");
    if (es2 && !hasExtension(getString(api_, GL_EXTENSIONS).c_str(), "GL_OES_rgb8_rgba8"))
      throw BackendUnavailable(kWho, "GL_OES_rgb8_rgba8 is missing (" + v + ")");
    makeFramebuffer();
  }

  void makeFramebuffer() {
    const Gles2Api& g = es_;
    while (g.GetError() != GL_NO_ERROR) {
    }
    g.GenFramebuffers(1, &fbo_);
    g.GenRenderbuffers(1, &rbo_);
    g.BindRenderbuffer(GL_RENDERBUFFER, rbo_);
    g.RenderbufferStorage(GL_RENDERBUFFER, kRgba8, width_, height_);  // GL_RGBA8_OES; GL_RGBA8 in ES 3.0
    g.BindFramebuffer(GL_FRAMEBUFFER, fbo_);
    g.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, rbo_);
    const GLenum status = g.CheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE)
      throw BackendUnavailable(kWho, "RGBA8 framebuffer object incomplete: status " + enumHex(status));
    g.Viewport(0, 0, width_, height_);
    if (const GLenum e = g.GetError(); e != GL_NO_ERROR) throw BackendUnavailable(kWho, "framebuffer setup: " + errorName(e));
  }

  void release() {
    if (egl_.hasContext()) {
      if (fbo_ && es_.DeleteFramebuffers) es_.DeleteFramebuffers(1, &fbo_);
      if (rbo_ && es_.DeleteRenderbuffers) es_.DeleteRenderbuffers(1, &rbo_);
    }
    egl_.release();
  }

  Gles2Api es_;
  EglDisplayContext egl_;
  GLuint fbo_ = 0, rbo_ = 0;
};

}  // namespace

std::unique_ptr<Gles2Context> createGles2Context(int width, int height) {
  return std::make_unique<EglGles2Context>(width, height);
}

}  // namespace glp::gl
