// The OpenGL ES 1.1 common-profile entry points the GLES1 evaluators call (backend_gles1.hpp),
// loaded at run time like the desktop ones (gl_api.hpp): through eglGetProcAddress of the
// GLES1 context, and where that returns nothing (an EGL before 1.5 without
// EGL_KHR_get_all_proc_addresses), from libGLESv1_CM.so.1 opened in the rendering child with
// RTLD_LOCAL. libGLESv1_CM is never linked: a non-glvnd one (ANGLE's, gl4es') exports the
// same gl* names as libOSMesa and libGL, and whichever the linker saw first would take every
// call of the process. The types and enums are the desktop headers' (same values).
//
// Members are named like the GLES functions without the "gl" prefix: es.Lightxv.
#pragma once
#include <string>
#include <vector>

#include <GL/gl.h>
#include <GL/glext.h>

namespace glp::gl {

// X(return type, name without "gl", parameter list)
#define GLP_GLES1_FUNCTIONS(X)                                                  \
  X(GLenum, GetError, (void))                                                   \
  X(const GLubyte*, GetString, (GLenum))                                        \
  X(void, GetIntegerv, (GLenum, GLint*))                                        \
  X(void, Enable, (GLenum))                                                     \
  X(void, Disable, (GLenum))                                                    \
  X(void, Viewport, (GLint, GLint, GLsizei, GLsizei))                           \
  X(void, ClearColor, (GLfloat, GLfloat, GLfloat, GLfloat))                     \
  X(void, Clear, (GLbitfield))                                                  \
  X(void, Finish, (void))                                                       \
  X(void, PixelStorei, (GLenum, GLint))                                         \
  X(void, ReadPixels, (GLint, GLint, GLsizei, GLsizei, GLenum, GLenum, void*))  \
  X(void, ShadeModel, (GLenum))                                                 \
  X(void, FrontFace, (GLenum))                                                  \
  X(void, PointSize, (GLfloat))                                                 \
  X(void, MatrixMode, (GLenum))                                                 \
  X(void, LoadIdentity, (void))                                                 \
  X(void, LoadMatrixf, (const GLfloat*))                                        \
  X(void, LoadMatrixx, (const GLfixed*))                                        \
  X(void, Lightf, (GLenum, GLenum, GLfloat))                                    \
  X(void, Lightfv, (GLenum, GLenum, const GLfloat*))                            \
  X(void, Lightx, (GLenum, GLenum, GLfixed))                                    \
  X(void, Lightxv, (GLenum, GLenum, const GLfixed*))                            \
  X(void, Materialf, (GLenum, GLenum, GLfloat))                                 \
  X(void, Materialfv, (GLenum, GLenum, const GLfloat*))                         \
  X(void, Materialx, (GLenum, GLenum, GLfixed))                                 \
  X(void, Materialxv, (GLenum, GLenum, const GLfixed*))                         \
  X(void, LightModelf, (GLenum, GLfloat))                                       \
  X(void, LightModelfv, (GLenum, const GLfloat*))                               \
  X(void, LightModelx, (GLenum, GLfixed))                                       \
  X(void, LightModelxv, (GLenum, const GLfixed*))                               \
  X(void, EnableClientState, (GLenum))                                          \
  X(void, DisableClientState, (GLenum))                                         \
  X(void, VertexPointer, (GLint, GLenum, GLsizei, const void*))                 \
  X(void, NormalPointer, (GLenum, GLsizei, const void*))                        \
  X(void, ColorPointer, (GLint, GLenum, GLsizei, const void*))                  \
  X(void, DrawArrays, (GLenum, GLint, GLsizei))                                 \
  /* GL_OES_framebuffer_object */                                               \
  X(void, GenFramebuffersOES, (GLsizei, GLuint*))                               \
  X(void, BindFramebufferOES, (GLenum, GLuint))                                 \
  X(void, DeleteFramebuffersOES, (GLsizei, const GLuint*))                      \
  X(void, GenRenderbuffersOES, (GLsizei, GLuint*))                              \
  X(void, BindRenderbufferOES, (GLenum, GLuint))                                \
  X(void, DeleteRenderbuffersOES, (GLsizei, const GLuint*))                     \
  X(void, RenderbufferStorageOES, (GLenum, GLenum, GLsizei, GLsizei))           \
  X(void, FramebufferRenderbufferOES, (GLenum, GLenum, GLenum, GLuint))         \
  X(GLenum, CheckFramebufferStatusOES, (GLenum))

/// Resolves an entry point by full name ("glLightxv"); nullptr when unknown.
using Gles1GetProc = void* (*)(const char* name);

struct Gles1Api {
#define GLP_GLES1_MEMBER(ret, name, params) ret(GLAPIENTRY* name) params = nullptr;
  GLP_GLES1_FUNCTIONS(GLP_GLES1_MEMBER)
#undef GLP_GLES1_MEMBER

  /// Resolves every entry point through `primary`, then `fallback` (may be null) for what
  /// `primary` lacks. Returns false when one is still missing; `missing` then lists them.
  bool load(Gles1GetProc primary, Gles1GetProc fallback, std::vector<std::string>* missing = nullptr);
};

/// GL_OES_rgb8_rgba8's GL_RGBA8_OES (the desktop GL_RGBA8 value).
inline constexpr GLenum kRgba8Oes = 0x8058;

}  // namespace glp::gl
