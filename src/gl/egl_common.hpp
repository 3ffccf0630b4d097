// What every EGL context of this layer does the same way (egl_context.cpp: desktop GL,
// egl_gles1_context.cpp: OpenGL ES 1.1, egl_gles2_context.cpp: OpenGL ES 2.0): choose a
// display (Mesa's surfaceless platform, or an EGL device), initialize it, pick a config,
// create the context, make it current without a surface, and release it all again.
// What differs stays with each context: the client API and version, the attribute list,
// which EGL library its calls go to (egl_dispatch.hpp), its GL entry points and its
// framebuffer object.
#pragma once
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <string>
#include <vector>

#include "gl/egl_dispatch.hpp"

namespace glp::gl {

/// Whether `name` is a whole word of the space-separated extension list `list` (EGL's or
/// GL's); false for a null list.
bool hasExtension(const char* list, const char* name);

/// "a, b, c".
std::string joinNames(const std::vector<std::string>& names);

/// Throws BackendUnavailable(who, "bad framebuffer size WxH") unless both are positive.
void requireFramebufferSize(const char* who, int width, int height);

/// What one kind of context asks EGL for, and how its refusals read.
struct EglRequest {
  /// The backend every BackendUnavailable names: "egl", "egl-gles1", "egl-gles2".
  const char* who = "egl";
  /// The EGL library every call goes to: eglEntryPoints (the process's, $GLP_EGL_LIBRARY)
  /// or linkedEglEntryPoints (the linked one). Asked again at each call, as the wrappers of
  /// egl_dispatch.hpp do.
  const EglEntryPoints& (*entries)() = &eglEntryPoints;
  /// EGL errors by name ("EGL_BAD_MATCH"); else as a number ("EGL error 0x3009").
  bool error_names = false;
  /// A missing EGL_MESA_platform_surfaceless is refused with the client extensions listed.
  bool list_client_extensions = false;
  /// Empty: EGL_MESA_platform_surfaceless. Otherwise an EGL device (EGL_EXT_platform_device)
  /// named by its index in listEglDevices() or by its DRM device file.
  std::string device;
  EGLenum api = EGL_OPENGL_API;
  const char* api_name = "EGL_OPENGL_API";
  /// The EGL_RENDERABLE_TYPE of the config chosen where EGL_KHR_no_config_context is missing.
  EGLint renderable = EGL_OPENGL_BIT;
  const char* renderable_name = "EGL_OPENGL_BIT";
  /// eglCreateContext's attributes, EGL_NONE last, and how its refusal names them
  /// ("eglCreateContext(" + context_name + ")").
  std::vector<EGLint> context_attribs{EGL_NONE};
  std::string context_name;
};

/// An initialized EGL display and a context made current on it without a surface.
class EglDisplayContext {
 public:
  EglDisplayContext() = default;
  EglDisplayContext(const EglDisplayContext&) = delete;
  EglDisplayContext& operator=(const EglDisplayContext&) = delete;
  ~EglDisplayContext() { release(); }

  /// Display, eglInitialize, eglBindAPI, the config, eglCreateContext, eglMakeCurrent.
  /// Throws BackendUnavailable(r.who) naming the failing call and the EGL error, or the
  /// missing extension or device. What was made before the failure stays for release().
  void open(const EglRequest& r);
  /// A context exists (and is current until release()).
  bool hasContext() const { return ctx_ != EGL_NO_CONTEXT; }
  /// The display's platform: "egl-surfaceless" or "egl-device" ("" before open()).
  const std::string& platform() const { return platform_; }
  /// Makes nothing current, destroys the context, terminates the display. Delete the
  /// context's GL objects first. Safe to call again.
  void release();

 private:
  void openDisplay(const EglRequest& r);
  [[noreturn]] void fail(const std::string& call) const;

  const EglEntryPoints& (*entries_)() = nullptr;
  const char* who_ = "egl";
  bool error_names_ = false;
  EGLDisplay dpy_ = EGL_NO_DISPLAY;
  EGLContext ctx_ = EGL_NO_CONTEXT;
  bool initialized_ = false;
  std::string platform_;
};

}  // namespace glp::gl
