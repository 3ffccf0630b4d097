// A table of GL entry points loaded at run time.
//
// The binary never links libGL/libOpenGL: libOSMesa exports its own gl* symbols
// bound to its own dispatch, and glvnd's libGLdispatch has another. Calling gl*
// directly would bind every call to whichever library the linker saw first, so
// every GL call in this project goes through a glp::gl::Api filled in from the
// context's own getProc (OSMesaGetProcAddress or eglGetProcAddress).
//
// Members are named like the GL functions without the "gl" prefix: api.Lightfv.
#pragma once
#include <string>
#include <vector>

#include <GL/gl.h>
#include <GL/glext.h>

namespace glp::gl {

// X(return type, name without "gl", parameter list, required)
// `required` = false for entry points that only some contexts have.
#define GLP_GL_FUNCTIONS(X)                                                           \
  /* state, errors, queries */                                                        \
  X(GLenum, GetError, (void), true)                                                   \
  X(const GLubyte*, GetString, (GLenum), true)                                        \
  X(const GLubyte*, GetStringi, (GLenum, GLuint), false)                              \
  X(void, GetIntegerv, (GLenum, GLint*), true)                                        \
  X(void, GetFloatv, (GLenum, GLfloat*), true)                                        \
  X(void, Enable, (GLenum), true)                                                     \
  X(void, Disable, (GLenum), true)                                                    \
  X(GLboolean, IsEnabled, (GLenum), true)                                             \
  X(void, Viewport, (GLint, GLint, GLsizei, GLsizei), true)                           \
  X(void, ClearColor, (GLfloat, GLfloat, GLfloat, GLfloat), true)                     \
  X(void, Clear, (GLbitfield), true)                                                  \
  X(void, Finish, (void), true)                                                       \
  X(void, Flush, (void), true)                                                        \
  X(void, PixelStorei, (GLenum, GLint), true)                                         \
  X(void, ReadPixels, (GLint, GLint, GLsizei, GLsizei, GLenum, GLenum, void*), true)  \
  X(void, ReadBuffer, (GLenum), true)                                                 \
  X(void, DrawBuffer, (GLenum), true)                                                 \
  X(void, ClampColor, (GLenum, GLenum), false)                                        \
  X(void, ProvokingVertex, (GLenum), false)                                           \
  X(void, FrontFace, (GLenum), true)                                                  \
  X(void, PointSize, (GLfloat), true)                                                 \
  /* legacy (compatibility profile) lighting and matrices */                          \
  X(void, Lightfv, (GLenum, GLenum, const GLfloat*), true)                            \
  X(void, Lightf, (GLenum, GLenum, GLfloat), true)                                    \
  X(void, GetLightfv, (GLenum, GLenum, GLfloat*), true)                               \
  X(void, Materialfv, (GLenum, GLenum, const GLfloat*), true)                         \
  X(void, Materialf, (GLenum, GLenum, GLfloat), true)                                 \
  X(void, GetMaterialfv, (GLenum, GLenum, GLfloat*), true)                            \
  X(void, LightModelfv, (GLenum, const GLfloat*), true)                               \
  X(void, LightModeli, (GLenum, GLint), true)                                         \
  X(void, ColorMaterial, (GLenum, GLenum), true)                                      \
  X(void, MatrixMode, (GLenum), true)                                                 \
  X(void, LoadMatrixf, (const GLfloat*), true)                                        \
  X(void, LoadMatrixd, (const GLdouble*), true)                                       \
  X(void, LoadIdentity, (void), true)                                                 \
  X(void, ShadeModel, (GLenum), true)                                                 \
  X(void, Color4f, (GLfloat, GLfloat, GLfloat, GLfloat), true)                        \
  X(void, Normal3f, (GLfloat, GLfloat, GLfloat), true)                                \
  X(void, EnableClientState, (GLenum), true)                                          \
  X(void, DisableClientState, (GLenum), true)                                         \
  X(void, VertexPointer, (GLint, GLenum, GLsizei, const void*), true)                 \
  X(void, NormalPointer, (GLenum, GLsizei, const void*), true)                        \
  X(void, ColorPointer, (GLint, GLenum, GLsizei, const void*), true)                  \
  X(void, DrawArrays, (GLenum, GLint, GLsizei), true)                                 \
  X(void, DrawElements, (GLenum, GLsizei, GLenum, const void*), true)                \
  X(void, DepthFunc, (GLenum), true)                                                  \
  X(void, DepthMask, (GLboolean), true)                                               \
  X(void, ClearDepth, (GLdouble), true)                                               \
  /* shaders and programs */                                                          \
  X(GLuint, CreateShader, (GLenum), true)                                             \
  X(void, ShaderSource, (GLuint, GLsizei, const GLchar* const*, const GLint*), true)  \
  X(void, CompileShader, (GLuint), true)                                              \
  X(void, GetShaderiv, (GLuint, GLenum, GLint*), true)                                \
  X(void, GetShaderInfoLog, (GLuint, GLsizei, GLsizei*, GLchar*), true)               \
  X(void, DeleteShader, (GLuint), true)                                               \
  X(GLuint, CreateProgram, (void), true)                                              \
  X(void, AttachShader, (GLuint, GLuint), true)                                       \
  X(void, BindAttribLocation, (GLuint, GLuint, const GLchar*), true)                  \
  X(void, BindFragDataLocation, (GLuint, GLuint, const GLchar*), false)               \
  X(void, LinkProgram, (GLuint), true)                                                \
  X(void, GetProgramiv, (GLuint, GLenum, GLint*), true)                               \
  X(void, GetProgramInfoLog, (GLuint, GLsizei, GLsizei*, GLchar*), true)              \
  X(void, UseProgram, (GLuint), true)                                                 \
  X(void, DeleteProgram, (GLuint), true)                                              \
  X(GLint, GetUniformLocation, (GLuint, const GLchar*), true)                         \
  X(GLint, GetAttribLocation, (GLuint, const GLchar*), true)                          \
  X(void, Uniform1i, (GLint, GLint), true)                                            \
  X(void, Uniform1f, (GLint, GLfloat), true)                                          \
  X(void, Uniform3fv, (GLint, GLsizei, const GLfloat*), true)                         \
  X(void, Uniform4fv, (GLint, GLsizei, const GLfloat*), true)                         \
  X(void, UniformMatrix3fv, (GLint, GLsizei, GLboolean, const GLfloat*), true)        \
  X(void, UniformMatrix4fv, (GLint, GLsizei, GLboolean, const GLfloat*), true)        \
  /* vertex arrays and buffers */                                                     \
  X(void, GenVertexArrays, (GLsizei, GLuint*), true)                                  \
  X(void, BindVertexArray, (GLuint), true)                                            \
  X(void, DeleteVertexArrays, (GLsizei, const GLuint*), true)                         \
  X(void, GenBuffers, (GLsizei, GLuint*), true)                                       \
  X(void, BindBuffer, (GLenum, GLuint), true)                                         \
  X(void, BufferData, (GLenum, GLsizeiptr, const void*, GLenum), true)                \
  X(void, DeleteBuffers, (GLsizei, const GLuint*), true)                              \
  X(void, VertexAttribPointer, (GLuint, GLint, GLenum, GLboolean, GLsizei, const void*), true) \
  X(void, EnableVertexAttribArray, (GLuint), true)                                    \
  X(void, DisableVertexAttribArray, (GLuint), true)                                   \
  /* framebuffers */                                                                  \
  X(void, GenFramebuffers, (GLsizei, GLuint*), true)                                  \
  X(void, BindFramebuffer, (GLenum, GLuint), true)                                    \
  X(void, DeleteFramebuffers, (GLsizei, const GLuint*), true)                         \
  X(void, FramebufferRenderbuffer, (GLenum, GLenum, GLenum, GLuint), true)            \
  X(void, FramebufferTexture2D, (GLenum, GLenum, GLenum, GLuint, GLint), true)        \
  X(GLenum, CheckFramebufferStatus, (GLenum), true)                                   \
  X(void, GenRenderbuffers, (GLsizei, GLuint*), true)                                 \
  X(void, BindRenderbuffer, (GLenum, GLuint), true)                                   \
  X(void, RenderbufferStorage, (GLenum, GLenum, GLsizei, GLsizei), true)              \
  X(void, DeleteRenderbuffers, (GLsizei, const GLuint*), true)                        \
  X(void, DrawBuffers, (GLsizei, const GLenum*), true)                                \
  X(void, GenTextures, (GLsizei, GLuint*), true)                                      \
  X(void, BindTexture, (GLenum, GLuint), true)                                        \
  X(void, TexImage2D, (GLenum, GLint, GLint, GLsizei, GLsizei, GLint, GLenum, GLenum, const void*), true) \
  X(void, TexParameteri, (GLenum, GLenum, GLint), true)                               \
  X(void, DeleteTextures, (GLsizei, const GLuint*), true)

/// Resolves a GL entry point by full name ("glLightfv"); nullptr when unknown.
using GetProc = void* (*)(const char* name);

/// The loaded entry points. Every member is nullptr until load() resolves it.
struct Api {
#define GLP_GL_MEMBER(ret, name, params, required) ret(GLAPIENTRY* name) params = nullptr;
  GLP_GL_FUNCTIONS(GLP_GL_MEMBER)
#undef GLP_GL_MEMBER

  /// Resolves every entry point through `getProc`. Returns false when a required
  /// one is missing; `missing` (if given) then lists the missing full names.
  /// Optional ones (ClampColor, ProvokingVertex, GetStringi, BindFragDataLocation)
  /// stay nullptr without failing the load.
  bool load(GetProc getProc, std::vector<std::string>* missing = nullptr);
};

/// An enum value as GL headers write it, "0x0B50": the name of a value no table knows.
std::string enumHex(unsigned value);

/// Symbolic name of a glGetError() code ("GL_INVALID_ENUM", ...), hex if unknown.
std::string errorName(GLenum error);

/// glGetString(name) as a std::string ("" when null).
std::string getString(const Api& api, GLenum name);

}  // namespace glp::gl
