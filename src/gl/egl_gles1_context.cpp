// The GLES 1.1 context of gles1_context.hpp: EGL surfaceless, an RGBA8 OES framebuffer object.
#include "gl/gles1_context.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <dlfcn.h>

#include <cstdlib>
#include <cstring>

#include "core/errors.hpp"
#include "gl/egl_dispatch.hpp"  // every egl* call below: the process's EGL library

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

[[noreturn]] void fail(const std::string& call) {
  char hex[16];
  std::snprintf(hex, sizeof hex, "0x%04X", unsigned(eglGetError()));
  throw BackendUnavailable("egl-gles1", call + " failed: EGL error " + hex);
}

bool hasExtension(const char* list, const char* name) {
  if (!list) return false;
  const size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)); p += n)
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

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
    if (w <= 0 || h <= 0)
      throw BackendUnavailable("egl-gles1", "bad framebuffer size " + std::to_string(w) + "x" + std::to_string(h));
    width_ = w;
    height_ = h;
    const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (!hasExtension(client, "EGL_MESA_platform_surfaceless"))
      throw BackendUnavailable("egl-gles1", "EGL_MESA_platform_surfaceless is not offered");
    dpy_ = eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (dpy_ == EGL_NO_DISPLAY) fail("eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA)");
    if (!eglInitialize(dpy_, nullptr, nullptr)) fail("eglInitialize");
    initialized_ = true;
    if (!eglBindAPI(EGL_OPENGL_ES_API)) fail("eglBindAPI(EGL_OPENGL_ES_API)");
    const char* ext = eglQueryString(dpy_, EGL_EXTENSIONS);
    if (!hasExtension(ext, "EGL_KHR_surfaceless_context"))
      throw BackendUnavailable("egl-gles1", "display lacks EGL_KHR_surfaceless_context");
    EGLConfig config = EGL_NO_CONFIG_KHR;
    if (!hasExtension(ext, "EGL_KHR_no_config_context")) {
      const EGLint want[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_ES_BIT, EGL_NONE};
      EGLint n = 0;
      if (!eglChooseConfig(dpy_, want, &config, 1, &n) || n < 1) fail("eglChooseConfig(EGL_OPENGL_ES_BIT)");
    }
    const EGLint attribs[] = {EGL_CONTEXT_CLIENT_VERSION, 1, EGL_NONE};
    ctx_ = eglCreateContext(dpy_, config, EGL_NO_CONTEXT, attribs);
    if (ctx_ == EGL_NO_CONTEXT) fail("eglCreateContext(EGL_CONTEXT_CLIENT_VERSION 1)");
    if (!eglMakeCurrent(dpy_, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx_)) fail("eglMakeCurrent(no surface)");
    std::vector<std::string> missing;
    if (!es_.load(&eglProc, &libraryProc, &missing)) {
      std::string list;
      for (const auto& m : missing) list += (list.empty() ? "" : ", ") + m;
      throw BackendUnavailable("egl-gles1", "missing GLES 1.1 entry points: " + list);
    }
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
    if (ctx_ != EGL_NO_CONTEXT) {
      if (fbo_ && es_.DeleteFramebuffersOES) es_.DeleteFramebuffersOES(1, &fbo_);
      if (rbo_ && es_.DeleteRenderbuffersOES) es_.DeleteRenderbuffersOES(1, &rbo_);
      eglMakeCurrent(dpy_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      eglDestroyContext(dpy_, ctx_);
      ctx_ = EGL_NO_CONTEXT;
    }
    if (initialized_) eglTerminate(dpy_);
    initialized_ = false;
  }

  Gles1Api es_;
  EGLDisplay dpy_ = EGL_NO_DISPLAY;
  EGLContext ctx_ = EGL_NO_CONTEXT;
  bool initialized_ = false;
  GLuint fbo_ = 0, rbo_ = 0;
};

}  // namespace

std::unique_ptr<Gles1Context> createGles1Context(int width, int height) {
  return std::make_unique<EglGles1Context>(width, height);
}

}  // namespace glp::gl
