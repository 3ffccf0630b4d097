// An OpenGL ES 2.0 context (EGL, EGL_OPENGL_ES_API, EGL_CONTEXT_CLIENT_VERSION 2) on Mesa's
// surfaceless platform, drawing into an RGBA8 renderbuffer of a framebuffer object (GLES 2.0
// has no float colour buffers). Made in the rendering child only (common_isolate.hpp), like
// every context of this project.
#pragma once
#include <memory>
#include <string>

#include "gl/common_context.hpp"
#include "gl/gles2_api.hpp"

namespace glp::gl {

class Gles2Context : public GlContext {
 public:
  /// The GLES 2.0 entry points (GlContext::api() holds only GetString and GetError, for
  /// renderer() and version()).
  virtual const Gles2Api& es() const = 0;
};

/// A GLES 2.0 context (an implementation may give a later, compatible OpenGL ES version)
/// with a complete RGBA8 framebuffer object of width x height bound and the viewport over
/// it. Throws BackendUnavailable (backend "egl-gles2") naming the failing call, the missing
/// entry points, the missing GL_OES_rgb8_rgba8 of an ES 2.0 context, or a context that is
/// not OpenGL ES 2 or later.
std::unique_ptr<Gles2Context> createGles2Context(int width, int height);

}  // namespace glp::gl
