#include "gl/egl_common.hpp"

#include <cstdio>
#include <cstring>

#include "core/errors.hpp"
#include "gl/common_context.hpp"
#include "gl/gl_api.hpp"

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

std::string eglErrorNumber(EGLint e) {
  char hex[16];
  std::snprintf(hex, sizeof hex, "0x%04X", unsigned(e));
  return std::string("EGL error ") + hex;
}

struct Devices {
  std::vector<EGLDeviceEXT> handles;
  PFNEGLQUERYDEVICESTRINGEXTPROC queryString = nullptr;
};

Devices queryDevices(const EglEntryPoints& (*entries)()) {
  Devices d;
  const char* client = entries().QueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!hasExtension(client, "EGL_EXT_device_enumeration") && !hasExtension(client, "EGL_EXT_device_base"))
    return d;
  auto queryDevicesExt =
      reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(entries().GetProcAddress("eglQueryDevicesEXT"));
  d.queryString =
      reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(entries().GetProcAddress("eglQueryDeviceStringEXT"));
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

}  // namespace

bool hasExtension(const char* list, const char* name) {
  if (!list) return false;
  const size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)); p += n)
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

std::string joinNames(const std::vector<std::string>& names) {
  std::string list;
  for (const auto& m : names) list += (list.empty() ? "" : ", ") + m;
  return list;
}

void requireFramebufferSize(const char* who, int w, int h) {
  if (w <= 0 || h <= 0)
    throw BackendUnavailable(who, "bad framebuffer size " + std::to_string(w) + "x" + std::to_string(h));
}

void EglDisplayContext::fail(const std::string& call) const {
  const EGLint e = entries_().GetError();
  throw BackendUnavailable(who_, call + " failed: " + (error_names_ ? eglErrorName(e) : eglErrorNumber(e)));
}

void EglDisplayContext::open(const EglRequest& r) {
  entries_ = r.entries;
  who_ = r.who;
  error_names_ = r.error_names;
  openDisplay(r);
  if (!entries_().Initialize(dpy_, nullptr, nullptr)) fail("eglInitialize");
  initialized_ = true;
  if (!entries_().BindAPI(r.api)) fail("eglBindAPI(" + std::string(r.api_name) + ")");
  const char* ext = entries_().QueryString(dpy_, EGL_EXTENSIONS);
  if (!hasExtension(ext, "EGL_KHR_surfaceless_context"))
    throw BackendUnavailable(who_, "display lacks EGL_KHR_surfaceless_context");
  EGLConfig config = EGL_NO_CONFIG_KHR;
  if (!hasExtension(ext, "EGL_KHR_no_config_context")) {
    const EGLint want[] = {EGL_RENDERABLE_TYPE, r.renderable, EGL_NONE};
    EGLint n = 0;
    if (!entries_().ChooseConfig(dpy_, want, &config, 1, &n) || n < 1)
      fail("eglChooseConfig(" + std::string(r.renderable_name) + ")");
  }
  ctx_ = entries_().CreateContext(dpy_, config, EGL_NO_CONTEXT, r.context_attribs.data());
  if (ctx_ == EGL_NO_CONTEXT) fail("eglCreateContext(" + r.context_name + ")");
  if (!entries_().MakeCurrent(dpy_, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx_)) fail("eglMakeCurrent(no surface)");
}

void EglDisplayContext::openDisplay(const EglRequest& r) {
  const char* client = entries_().QueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (r.device.empty()) {
    if (!hasExtension(client, "EGL_MESA_platform_surfaceless"))
      throw BackendUnavailable(who_, r.list_client_extensions
                                         ? "EGL_MESA_platform_surfaceless is not offered (client extensions: " +
                                               std::string(client ? client : "none") + ")"
                                         : std::string("EGL_MESA_platform_surfaceless is not offered"));
    platform_ = "egl-surfaceless";
    dpy_ = entries_().GetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (dpy_ == EGL_NO_DISPLAY) fail("eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA)");
    return;
  }
  if (!hasExtension(client, "EGL_EXT_platform_device"))
    throw BackendUnavailable(who_, "EGL_EXT_platform_device is not offered");
  const Devices d = queryDevices(entries_);
  EGLDeviceEXT chosen = nullptr;
  for (size_t i = 0; i < d.handles.size() && !chosen; ++i)
    if (r.device == std::to_string(i) || r.device == deviceString(d, d.handles[i], EGL_DRM_DEVICE_FILE_EXT))
      chosen = d.handles[i];
  if (!chosen)
    throw BackendUnavailable(who_, "no EGL device named '" + r.device + "' (" + std::to_string(d.handles.size()) +
                                       " devices)");
  platform_ = "egl-device";
  dpy_ = entries_().GetPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, chosen, nullptr);
  if (dpy_ == EGL_NO_DISPLAY) fail("eglGetPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, " + r.device + ")");
}

void EglDisplayContext::release() {
  if (ctx_ != EGL_NO_CONTEXT) {
    entries_().MakeCurrent(dpy_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    entries_().DestroyContext(dpy_, ctx_);
    ctx_ = EGL_NO_CONTEXT;
  }
  if (initialized_) entries_().Terminate(dpy_);
  initialized_ = false;
}

std::vector<std::string> listEglDevices() {
  const Devices d = queryDevices(&eglEntryPoints);
  std::vector<std::string> out;
  for (size_t i = 0; i < d.handles.size(); ++i) {
    std::string drm = deviceString(d, d.handles[i], EGL_DRM_DEVICE_FILE_EXT);
    std::string ext = deviceString(d, d.handles[i], EGL_EXTENSIONS);
    out.push_back(std::to_string(i) + ": " + (drm.empty() ? "(no DRM file)" : drm) + " (" + ext + ")");
  }
  return out;
}

}  // namespace glp::gl
