// EGL context without a window: the Mesa surfaceless platform by default, or an
// EGL device (EGL_EXT_platform_device), egl_common.hpp. Renders into an RGBA32F (or RGBA8)
// framebuffer object.
#include "gl/common_context.hpp"
#include "gl/egl_common.hpp"
#include "gl/egl_dispatch.hpp"  // eglGetProcAddress below: the process's EGL library
#include "core/errors.hpp"

namespace glp::gl {
namespace {

void* eglGetProc(const char* name) { return reinterpret_cast<void*>(eglGetProcAddress(name)); }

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
  std::string platform() const override { return egl_.platform(); }

 private:
  void init(const EglOptions& o, int w, int h) {
    requireFramebufferSize("egl", w, h);
    width_ = w;
    height_ = h;
    EglRequest r;
    r.who = "egl";
    r.entries = &eglEntryPoints;
    r.error_names = true;
    r.list_client_extensions = true;
    r.device = o.device;
    r.api = EGL_OPENGL_API;
    r.api_name = "EGL_OPENGL_API";
    r.renderable = EGL_OPENGL_BIT;
    r.renderable_name = "EGL_OPENGL_BIT";
    r.context_attribs.clear();
    if (o.major > 0) {
      r.context_attribs.insert(r.context_attribs.end(),
                               {EGL_CONTEXT_MAJOR_VERSION, o.major, EGL_CONTEXT_MINOR_VERSION, o.minor});
    }
    r.context_attribs.insert(r.context_attribs.end(),
                             {EGL_CONTEXT_OPENGL_PROFILE_MASK,
                              o.core_profile ? EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT
                                             : EGL_CONTEXT_OPENGL_COMPATIBILITY_PROFILE_BIT,
                              EGL_NONE});
    r.context_name = std::string(o.core_profile ? "core" : "compatibility") + " " +
                     (o.major > 0 ? std::to_string(o.major) + "." + std::to_string(o.minor) : "default");
    egl_.open(r);
    std::vector<std::string> missing;
    if (!api_.load(&eglGetProc, &missing))
      throw BackendUnavailable("egl", "missing GL entry points: " + joinNames(missing));
    makeFramebuffer(o.rgba8);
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
    if (egl_.hasContext()) {
      if (fbo_ && api_.DeleteFramebuffers) api_.DeleteFramebuffers(1, &fbo_);
      if (rbo_ && api_.DeleteRenderbuffers) api_.DeleteRenderbuffers(1, &rbo_);
    }
    egl_.release();
  }

  EglDisplayContext egl_;
  GLuint fbo_ = 0, rbo_ = 0;
};

}  // namespace

std::unique_ptr<GlContext> createEglContext(const EglOptions& options, int width, int height) {
  return std::make_unique<EglContext>(options, width, height);
}

}  // namespace glp::gl
