// The OpenGL ES 2.0 entry points the user-GLES2 evaluator calls (backend_user_gles2.hpp),
// loaded at run time as the GLES 1.1 ones are (gles1_api.hpp): through eglGetProcAddress of
// the GLES2 context, and where that returns nothing, from libGLESv2.so.2 opened in the
// rendering child with RTLD_LOCAL. libGLESv2 is never linked (a non-glvnd one exports the
// same gl* names as libOSMesa and libGL). The types and enums are the desktop headers'
// (same values).
//
// Members are named like the GLES functions without the "gl" prefix: es.UseProgram.
#pragma once
#include <string>
#include <vector>

#include <GL/gl.h>
#include <GL/glext.h>

namespace glp::gl {

// X(return type, name without "gl", parameter list)
#define GLP_GLES2_FUNCTIONS(X)                                                            \
  X(GLenum, GetError, (void))                                                             \
  X(const GLubyte*, GetString, (GLenum))                                                  \
  X(void, GetIntegerv, (GLenum, GLint*))                                                  \
  X(void, Enable, (GLenum))                                                               \
  X(void, Disable, (GLenum))                                                              \
  X(void, FrontFace, (GLenum))                                                            \
  X(void, Viewport, (GLint, GLint, GLsizei, GLsizei))                                     \
  X(void, ClearColor, (GLfloat, GLfloat, GLfloat, GLfloat))                               \
  X(void, Clear, (GLbitfield))                                                            \
  X(void, Finish, (void))                                                                 \
  X(void, PixelStorei, (GLenum, GLint))                                                   \
  X(void, ReadPixels, (GLint, GLint, GLsizei, GLsizei, GLenum, GLenum, void*))            \
  /* shaders and programs */                                                              \
  X(GLuint, CreateShader, (GLenum))                                                       \
  X(void, ShaderSource, (GLuint, GLsizei, const GLchar* const*, const GLint*))            \
  X(void, CompileShader, (GLuint))                                                        \
  X(void, GetShaderiv, (GLuint, GLenum, GLint*))                                          \
  X(void, GetShaderInfoLog, (GLuint, GLsizei, GLsizei*, GLchar*))                         \
  X(void, DeleteShader, (GLuint))                                                         \
  X(GLuint, CreateProgram, (void))                                                        \
  X(void, AttachShader, (GLuint, GLuint))                                                 \
  X(void, BindAttribLocation, (GLuint, GLuint, const GLchar*))                            \
  X(void, LinkProgram, (GLuint))                                                          \
  X(void, GetProgramiv, (GLuint, GLenum, GLint*))                                         \
  X(void, GetProgramInfoLog, (GLuint, GLsizei, GLsizei*, GLchar*))                        \
  X(void, DeleteProgram, (GLuint))                                                        \
  X(void, UseProgram, (GLuint))                                                           \
  X(void, GetActiveUniform, (GLuint, GLuint, GLsizei, GLsizei*, GLint*, GLenum*, GLchar*)) \
  X(void, GetActiveAttrib, (GLuint, GLuint, GLsizei, GLsizei*, GLint*, GLenum*, GLchar*))  \
  X(GLint, GetUniformLocation, (GLuint, const GLchar*))                                   \
  X(GLint, GetAttribLocation, (GLuint, const GLchar*))                                    \
  X(void, Uniform1i, (GLint, GLint))                                                      \
  X(void, Uniform1f, (GLint, GLfloat))                                                    \
  X(void, Uniform3fv, (GLint, GLsizei, const GLfloat*))                                   \
  X(void, Uniform4fv, (GLint, GLsizei, const GLfloat*))                                   \
  X(void, UniformMatrix3fv, (GLint, GLsizei, GLboolean, const GLfloat*))                  \
  X(void, UniformMatrix4fv, (GLint, GLsizei, GLboolean, const GLfloat*))                  \
  /* vertex arrays */                                                                     \
  X(void, EnableVertexAttribArray, (GLuint))                                              \
  X(void, DisableVertexAttribArray, (GLuint))                                             \
  X(void, VertexAttribPointer, (GLuint, GLint, GLenum, GLboolean, GLsizei, const void*))  \
  X(void, DrawArrays, (GLenum, GLint, GLsizei))                                           \
  /* framebuffer objects (core in ES 2.0) */                                              \
  X(void, GenFramebuffers, (GLsizei, GLuint*))                                            \
  X(void, BindFramebuffer, (GLenum, GLuint))                                              \
  X(void, DeleteFramebuffers, (GLsizei, const GLuint*))                                   \
  X(void, GenRenderbuffers, (GLsizei, GLuint*))                                           \
  X(void, BindRenderbuffer, (GLenum, GLuint))                                             \
  X(void, DeleteRenderbuffers, (GLsizei, const GLuint*))                                  \
  X(void, RenderbufferStorage, (GLenum, GLenum, GLsizei, GLsizei))                        \
  X(void, FramebufferRenderbuffer, (GLenum, GLenum, GLenum, GLuint))                      \
  X(GLenum, CheckFramebufferStatus, (GLenum))

/// Resolves an entry point by full name ("glUseProgram"); nullptr when unknown.
using Gles2GetProc = void* (*)(const char* name);

struct Gles2Api {
#define GLP_GLES2_MEMBER(ret, name, params) ret(GLAPIENTRY* name) params = nullptr;
  GLP_GLES2_FUNCTIONS(GLP_GLES2_MEMBER)
#undef GLP_GLES2_MEMBER

  /// Resolves every entry point through `primary`, then `fallback` (may be null) for what
  /// `primary` lacks. Returns false when one is still missing; `missing` then lists them.
  bool load(Gles2GetProc primary, Gles2GetProc fallback, std::vector<std::string>* missing = nullptr);
};

}  // namespace glp::gl
