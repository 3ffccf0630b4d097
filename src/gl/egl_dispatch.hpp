// The EGL entry points of this process's EGL library: the linked libEGL, or the one
// $GLP_EGL_LIBRARY names (an implementation's rendering child gets it,
// gl/implementations.hpp), opened with dlopen(RTLD_NOW | RTLD_LOCAL) on first use.
//
// The EGL set-up every context shares (egl_common.hpp) makes its calls through the table a
// context names (EglRequest::entries): eglEntryPoints() for the desktop GL and GLES 1.1
// contexts, so that every EGL call of theirs, and with eglGetProcAddress every GL entry
// point (gl_api.hpp, gles1_api.hpp), goes to the library of the process. The functions
// below, in namespace glp::gl, hide the global eglGetError, eglGetProcAddress, ... in the
// code that includes this header, with the same routing.
#pragma once
#include <EGL/egl.h>
#include <EGL/eglext.h>

namespace glp::gl {

struct EglEntryPoints {
  decltype(&::eglGetError) GetError = nullptr;
  decltype(&::eglQueryString) QueryString = nullptr;
  decltype(&::eglGetProcAddress) GetProcAddress = nullptr;
  decltype(&::eglGetPlatformDisplay) GetPlatformDisplay = nullptr;
  decltype(&::eglInitialize) Initialize = nullptr;
  decltype(&::eglTerminate) Terminate = nullptr;
  decltype(&::eglBindAPI) BindAPI = nullptr;
  decltype(&::eglChooseConfig) ChooseConfig = nullptr;
  decltype(&::eglCreateContext) CreateContext = nullptr;
  decltype(&::eglDestroyContext) DestroyContext = nullptr;
  decltype(&::eglMakeCurrent) MakeCurrent = nullptr;
};

/// The entry points of the library $GLP_EGL_LIBRARY names (each path opened once), or of
/// the linked libEGL when it is unset or empty. Throws BackendUnavailable ("egl") with
/// dlopen's error, or naming the entry point the library lacks.
const EglEntryPoints& eglEntryPoints();

/// The entry points of the linked libEGL, whatever $GLP_EGL_LIBRARY says (the GLES 2.0
/// context of egl_gles2_context.cpp calls these).
const EglEntryPoints& linkedEglEntryPoints();

inline EGLint eglGetError() { return eglEntryPoints().GetError(); }
inline const char* eglQueryString(EGLDisplay d, EGLint name) { return eglEntryPoints().QueryString(d, name); }
inline __eglMustCastToProperFunctionPointerType eglGetProcAddress(const char* name) {
  return eglEntryPoints().GetProcAddress(name);
}
inline EGLDisplay eglGetPlatformDisplay(EGLenum platform, void* native, const EGLAttrib* attribs) {
  return eglEntryPoints().GetPlatformDisplay(platform, native, attribs);
}
inline EGLBoolean eglInitialize(EGLDisplay d, EGLint* major, EGLint* minor) {
  return eglEntryPoints().Initialize(d, major, minor);
}
inline EGLBoolean eglTerminate(EGLDisplay d) { return eglEntryPoints().Terminate(d); }
inline EGLBoolean eglBindAPI(EGLenum api) { return eglEntryPoints().BindAPI(api); }
inline EGLBoolean eglChooseConfig(EGLDisplay d, const EGLint* attribs, EGLConfig* configs, EGLint size, EGLint* n) {
  return eglEntryPoints().ChooseConfig(d, attribs, configs, size, n);
}
inline EGLContext eglCreateContext(EGLDisplay d, EGLConfig c, EGLContext share, const EGLint* attribs) {
  return eglEntryPoints().CreateContext(d, c, share, attribs);
}
inline EGLBoolean eglDestroyContext(EGLDisplay d, EGLContext c) { return eglEntryPoints().DestroyContext(d, c); }
inline EGLBoolean eglMakeCurrent(EGLDisplay d, EGLSurface draw, EGLSurface read, EGLContext c) {
  return eglEntryPoints().MakeCurrent(d, draw, read, c);
}

}  // namespace glp::gl
