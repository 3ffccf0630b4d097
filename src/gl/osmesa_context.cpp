// OSMesa context with a GL_FLOAT RGBA colour buffer (compatibility profile).
#include <GL/osmesa.h>

#include <vector>

#include "gl/common_context.hpp"
#include "core/errors.hpp"

namespace glp::gl {
namespace {

void* osmesaGetProc(const char* name) {
  return reinterpret_cast<void*>(OSMesaGetProcAddress(name));
}

class OsmesaContext final : public GlContext {
 public:
  OsmesaContext(int w, int h) {
    if (w <= 0 || h <= 0)
      throw BackendUnavailable("osmesa", "bad buffer size " + std::to_string(w) + "x" + std::to_string(h));
    width_ = w;
    height_ = h;
    const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA,      OSMESA_DEPTH_BITS, 0,
                           OSMESA_STENCIL_BITS, 0,          OSMESA_ACCUM_BITS, 0,
                           OSMESA_PROFILE, OSMESA_COMPAT_PROFILE, 0};
    ctx_ = OSMesaCreateContextAttribs(attribs, nullptr);
    if (!ctx_)
      throw BackendUnavailable("osmesa", "OSMesaCreateContextAttribs(OSMESA_RGBA, compatibility profile) failed");
    buffer_.assign(size_t(w) * size_t(h) * 4, 0.0f);
    // GL_FLOAT makes Mesa back the colour buffer with R32G32B32A32_FLOAT, so
    // lit colours are stored without 8-bit quantization (and unclamped on request).
    if (!OSMesaMakeCurrent(ctx_, buffer_.data(), GL_FLOAT, w, h)) {
      OSMesaDestroyContext(ctx_);
      throw BackendUnavailable("osmesa", "OSMesaMakeCurrent(GL_FLOAT, " + std::to_string(w) + "x" +
                                             std::to_string(h) + ") failed");
    }
    std::vector<std::string> missing;
    if (!api_.load(&osmesaGetProc, &missing)) {
      std::string list;
      for (const auto& m : missing) list += (list.empty() ? "" : ", ") + m;
      OSMesaMakeCurrent(nullptr, nullptr, GL_FLOAT, 0, 0);
      OSMesaDestroyContext(ctx_);
      throw BackendUnavailable("osmesa", "missing GL entry points: " + list);
    }
    api_.Viewport(0, 0, w, h);
  }
  ~OsmesaContext() override {
    OSMesaMakeCurrent(nullptr, nullptr, GL_FLOAT, 0, 0);
    OSMesaDestroyContext(ctx_);
  }
  std::string platform() const override { return "osmesa"; }

 private:
  OSMesaContext ctx_ = nullptr;
  std::vector<float> buffer_;  // the colour buffer itself (bottom row first)
};

}  // namespace

std::unique_ptr<GlContext> createOsmesaContext(int width, int height) {
  return std::make_unique<OsmesaContext>(width, height);
}

}  // namespace glp::gl
