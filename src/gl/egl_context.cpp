// EGL context without a window: the Mesa surfaceless platform by default, or an
// EGL device (EGL_EXT_platform_device). Renders into an RGBA32F (or RGBA8) framebuffer object.
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdio>
#include <cstring>

#include "gl/common_context.hpp"
#include "gl/egl_dispatch.hpp"  // every egl* call below: the process's EGL library
#include "core/errors.hpp"

namespace glp::gl {
namespace {

std::string eglErrorName(EGLint e) {
  switch (e) {
    case EGL_SUCCESS: return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
    case EGL_BAD_SURFACE: return "EGL_BAD_SURFACE";
  }
  return enumHex(unsigned(e));
}

[[noreturn]] void fail(const std::string& call) {
  throw BackendUnavailable("egl", call + " failed: " + eglErrorName(eglGetError()));
}

bool hasExtension(const char* list, const char* name) {
  if (!list) return false;
  const size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)); p += n)
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

void* eglGetProc(const char* name) { return reinterpret_cast<void*>(eglGetProcAddress(name)); }

struct Devices {
  std::vector<EGLDeviceEXT> handles;
  PFNEGLQUERYDEVICESTRINGEXTPROC queryString = nullptr;
};

Devices queryDevices() {
  Devices d;
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!hasExtension(client, "EGL_EXT_device_enumeration") && !hasExtension(client, "EGL_EXT_device_base"))
    return d;
  auto queryDevicesExt = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProc("eglQueryDevicesEXT"));
  d.queryString = reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(eglGetProc("eglQueryDeviceStringEXT"));
  EGLint n = 0;
  if (!queryDevicesExt || !queryDevicesExt(0, nullptr, &n) || n <= 0) return d;
  d.handles.resize(size_t(n));
  if (!queryDevicesExt(n, d.handles.data(), &n)) n = 0;
  d.handles.resize(size_t(n));
  return d;
}

std::string deviceString(const Devices& d, EGLDeviceEXT dev, EGLint name) {
  const char* s = d.queryString ? d.queryString(dev, name) : nullptr;
  return s ? s : "";
}

class EglContext final : public GlContext {
 public:
  EglContext(const EglOptions& o, int w, int h) {
    try {
      init(o, w, h);
    } catch (...) {
      release();  // the destructor does not run for a throwing constructor
      throw;
    }
  }

  ~EglContext() override { release(); }
  std::string platform() const override { return platform_; }

 private:
  void init(const EglOptions& o, int w, int h) {
    if (w <= 0 || h <= 0)
      throw BackendUnavailable("egl", "bad framebuffer size " + std::to_string(w) + "x" + std::to_string(h));
    width_ = w;
    height_ = h;
    openDisplay(o);
    if (!eglInitialize(dpy_, nullptr, nullptr)) fail("eglInitialize");
    initialized_ = true;
    if (!eglBindAPI(EGL_OPENGL_API)) fail("eglBindAPI(EGL_OPENGL_API)");
    const char* ext = eglQueryString(dpy_, EGL_EXTENSIONS);
    if (!hasExtension(ext, "EGL_KHR_surfaceless_context"))
      throw BackendUnavailable("egl", "display lacks EGL_KHR_surfaceless_context");
    EGLConfig config = EGL_NO_CONFIG_KHR;
    if (!hasExtension(ext, "EGL_KHR_no_config_context")) {
      const EGLint want[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
      EGLint n = 0;
      if (!eglChooseConfig(dpy_, want, &config, 1, &n) || n < 1) fail("eglChooseConfig(EGL_OPENGL_BIT)");
    }
    std::vector<EGLint> attribs;
    if (o.major > 0) {
      attribs.insert(attribs.end(), {EGL_CONTEXT_MAJOR_VERSION, o.major, EGL_CONTEXT_MINOR_VERSION, o.minor});
    }
    attribs.insert(attribs.end(), {EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                   o.core_profile ? EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT
                                                  : EGL_CONTEXT_OPENGL_COMPATIBILITY_PROFILE_BIT,
                                   EGL_NONE});
    ctx_ = eglCreateContext(dpy_, config, EGL_NO_CONTEXT, attribs.data());
    if (ctx_ == EGL_NO_CONTEXT)
      fail("eglCreateContext(" + std::string(o.core_profile ? "core" : "compatibility") + " " +
           (o.major > 0 ? std::to_string(o.major) + "." + std::to_string(o.minor) : "default") + ")");
    if (!eglMakeCurrent(dpy_, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx_)) fail("eglMakeCurrent(no surface)");
    std::vector<std::string> missing;
    if (!api_.load(&eglGetProc, &missing)) {
      std::string list;
      for (const auto& m : missing) list += (list.empty() ? "" : ", ") + m;
      throw BackendUnavailable("egl", "missing GL entry points: " + list);
    }
    makeFramebuffer(o.rgba8);
  }

  void openDisplay(const EglOptions& o) {
    const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (o.device.empty()) {
      if (!hasExtension(client, "EGL_MESA_platform_surfaceless"))
        throw BackendUnavailable("egl", "EGL_MESA_platform_surfaceless is not offered (client extensions: " +
                                            std::string(client ? client : "none") + ")");
      platform_ = "egl-surfaceless";
      dpy_ = eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
      if (dpy_ == EGL_NO_DISPLAY) fail("eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA)");
      return;
    }
    if (!hasExtension(client, "EGL_EXT_platform_device"))
      throw BackendUnavailable("egl", "EGL_EXT_platform_device is not offered");
    const Devices d = queryDevices();
    EGLDeviceEXT chosen = nullptr;
    for (size_t i = 0; i < d.handles.size() && !chosen; ++i)
      if (o.device == std::to_string(i) || o.device == deviceString(d, d.handles[i], EGL_DRM_DEVICE_FILE_EXT))
        chosen = d.handles[i];
    if (!chosen)
      throw BackendUnavailable("egl", "no EGL device named '" + o.device + "' (" +
                                          std::to_string(d.handles.size()) + " devices)");
    platform_ = "egl-device";
    dpy_ = eglGetPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, chosen, nullptr);
    if (dpy_ == EGL_NO_DISPLAY) fail("eglGetPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, " + o.device + ")");
  }

  void makeFramebuffer(bool rgba8) {
    const Api& g = api_;
    while (g.GetError() != GL_NO_ERROR) {
    }
    g.GenFramebuffers(1, &fbo_);
    g.GenRenderbuffers(1, &rbo_);
    g.BindRenderbuffer(GL_RENDERBUFFER, rbo_);
    g.RenderbufferStorage(GL_RENDERBUFFER, rgba8 ? kRgba8 : kRgba32f, width_, height_);
    g.BindFramebuffer(GL_FRAMEBUFFER, fbo_);
    g.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, rbo_);
    const GLenum status = g.CheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
      throw BackendUnavailable("egl", std::string(rgba8 ? "RGBA8" : "RGBA32F") + " framebuffer incomplete: status " +
                                          enumHex(status));
    }
    const GLenum draw = GL_COLOR_ATTACHMENT0;
    g.DrawBuffers(1, &draw);
    g.ReadBuffer(GL_COLOR_ATTACHMENT0);
    g.Viewport(0, 0, width_, height_);
    if (const GLenum e = g.GetError(); e != GL_NO_ERROR)
      throw BackendUnavailable("egl", "framebuffer setup: " + errorName(e));
  }

  void release() {
    if (ctx_ != EGL_NO_CONTEXT) {
      if (fbo_ && api_.DeleteFramebuffers) api_.DeleteFramebuffers(1, &fbo_);
      if (rbo_ && api_.DeleteRenderbuffers) api_.DeleteRenderbuffers(1, &rbo_);
      eglMakeCurrent(dpy_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      eglDestroyContext(dpy_, ctx_);
      ctx_ = EGL_NO_CONTEXT;
    }
    if (initialized_) eglTerminate(dpy_);
    initialized_ = false;
  }

  EGLDisplay dpy_ = EGL_NO_DISPLAY;
  EGLContext ctx_ = EGL_NO_CONTEXT;
  bool initialized_ = false;
  GLuint fbo_ = 0, rbo_ = 0;
  std::string platform_;
};

}  // namespace

std::unique_ptr<GlContext> createEglContext(const EglOptions& options, int width, int height) {
  return std::make_unique<EglContext>(options, width, height);
}

std::vector<std::string> listEglDevices() {
  const Devices d = queryDevices();
  std::vector<std::string> out;
  for (size_t i = 0; i < d.handles.size(); ++i) {
    std::string drm = deviceString(d, d.handles[i], EGL_DRM_DEVICE_FILE_EXT);
    std::string ext = deviceString(d, d.handles[i], EGL_EXTENSIONS);
    out.push_back(std::to_string(i) + ": " + (drm.empty() ? "(no DRM file)" : drm) + " (" + ext + ")");
  }
  return out;
}

}  // namespace glp::gl
