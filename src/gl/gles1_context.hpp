// An OpenGL ES 1.1 context (EGL, EGL_OPENGL_ES_API, EGL_CONTEXT_CLIENT_VERSION 1) on Mesa's
// surfaceless platform, drawing into an RGBA8 renderbuffer of a GL_OES_framebuffer_object
// framebuffer object (GLES 1.1 has no float colour buffers). Made in the rendering child
// only (common_isolate.hpp), like every context of this project.
#pragma once
#include <memory>
#include <string>

#include "gl/common_context.hpp"
#include "gl/gles1_api.hpp"

namespace glp::gl {

class Gles1Context : public GlContext {
 public:
  /// The GLES 1.1 entry points (GlContext::api() holds only GetString and GetError, for
  /// renderer() and version()).
  virtual const Gles1Api& es() const = 0;
};

/// A GLES 1.1 context with a complete RGBA8 framebuffer object of width x height bound and
/// the viewport over it. Throws BackendUnavailable (backend "egl-gles1") naming the failing
/// call, the missing entry points or extension (GL_OES_framebuffer_object, GL_OES_rgb8_rgba8),
/// or a context that is not OpenGL ES-CM 1.x.
std::unique_ptr<Gles1Context> createGles1Context(int width, int height);

}  // namespace glp::gl
