// The GLES 2.0 context of gles2_context.hpp: EGL surfaceless, an RGBA8 framebuffer object.
#include "gl/gles2_context.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <dlfcn.h>

#include <cstdio>
#include <cstring>

#include "core/errors.hpp"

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

[[noreturn]] void fail(const std::string& call) {
  char hex[16];
  std::snprintf(hex, sizeof hex, "0x%04X", unsigned(eglGetError()));
  throw BackendUnavailable(kWho, call + " failed: EGL error " + hex);
}

bool hasExtension(const char* list, const char* name) {
  if (!list) return false;
  const size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)); p += n)
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

void* eglProc(const char* name) { return reinterpret_cast<void*>(eglGetProcAddress(name)); }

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
    if (w <= 0 || h <= 0)
      throw BackendUnavailable(kWho, "bad framebuffer size " + std::to_string(w) + "x" + std::to_string(h));
    width_ = w;
    height_ = h;
    const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (!hasExtension(client, "EGL_MESA_platform_surfaceless"))
      throw BackendUnavailable(kWho, "EGL_MESA_platform_surfaceless is not offered");
    dpy_ = eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (dpy_ == EGL_NO_DISPLAY) fail("eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA)");
    if (!eglInitialize(dpy_, nullptr, nullptr)) fail("eglInitialize");
    initialized_ = true;
    if (!eglBindAPI(EGL_OPENGL_ES_API)) fail("eglBindAPI(EGL_OPENGL_ES_API)");
    const char* ext = eglQueryString(dpy_, EGL_EXTENSIONS);
    if (!hasExtension(ext, "EGL_KHR_surfaceless_context"))
      throw BackendUnavailable(kWho, "display lacks EGL_KHR_surfaceless_context");
    EGLConfig config = EGL_NO_CONFIG_KHR;
    if (!hasExtension(ext, "EGL_KHR_no_config_context")) {
      const EGLint want[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_ES2_BIT, EGL_NONE};
      EGLint n = 0;
      if (!eglChooseConfig(dpy_, want, &config, 1, &n) || n < 1) fail("eglChooseConfig(EGL_OPENGL_ES2_BIT)");
    }
    const EGLint attribs[] = {EGL_CONTEXT_CLIENT_VERSION, 2, EGL_NONE};
    ctx_ = eglCreateContext(dpy_, config, EGL_NO_CONTEXT, attribs);
    if (ctx_ == EGL_NO_CONTEXT) fail("eglCreateContext(EGL_CONTEXT_CLIENT_VERSION 2)");
    if (!eglMakeCurrent(dpy_, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx_)) fail("eglMakeCurrent(no surface)");
    std::vector<std::string> missing;
    if (!es_.load(&eglProc, &libraryProc, &missing)) {
      std::string list;
      for (const auto& m : missing) list += (list.empty() ? "" : ", ") + m;
      throw BackendUnavailable(kWho, "missing GLES 2.0 entry points: " + list);
    }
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
    if (ctx_ != EGL_NO_CONTEXT) {
      if (fbo_ && es_.DeleteFramebuffers) es_.DeleteFramebuffers(1, &fbo_);
      if (rbo_ && es_.DeleteRenderbuffers) es_.DeleteRenderbuffers(1, &rbo_);
      eglMakeCurrent(dpy_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      eglDestroyContext(dpy_, ctx_);
      ctx_ = EGL_NO_CONTEXT;
    }
    if (initialized_) eglTerminate(dpy_);
    initialized_ = false;
  }

  Gles2Api es_;
  EGLDisplay dpy_ = EGL_NO_DISPLAY;
  EGLContext ctx_ = EGL_NO_CONTEXT;
  bool initialized_ = false;
  GLuint fbo_ = 0, rbo_ = 0;
};

}  // namespace

std::unique_ptr<Gles2Context> createGles2Context(int width, int height) {
  return std::make_unique<EglGles2Context>(width, height);
}

}  // namespace glp::gl
