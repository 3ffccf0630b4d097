// A current GL context with a float RGBA colour buffer of width x height, made
// through OSMesa or EGL. Each is made in an isolated child process (see
// common_isolate.hpp): Mesa creates its screen, and so picks llvmpipe or softpipe
// from GALLIUM_DRIVER / LIBGL_ALWAYS_SOFTWARE, once per process.
#pragma once
#include <memory>
#include <string>
#include <vector>
#include "gl/gl_api.hpp"

namespace glp::gl {

class GlContext {
 public:
  virtual ~GlContext() = default;
  /// Entry points resolved through this context's getProc.
  const Api& api() const { return api_; }
  /// GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
  std::string renderer() const { return getString(api_, GL_RENDERER); }
  /// GL_VERSION, e.g. "4.5 (Compatibility Profile) Mesa 22.3.6".
  std::string version() const { return getString(api_, GL_VERSION); }
  int width() const { return width_; }
  int height() const { return height_; }
  /// Which path made it: "osmesa" or "egl-surfaceless" / "egl-device".
  virtual std::string platform() const = 0;

 protected:
  Api api_;
  int width_ = 0, height_ = 0;
};

/// OSMesa, compatibility profile, colour buffer GL_FLOAT RGBA (OSMesaMakeCurrent
/// with type GL_FLOAT), or with `rgba8` an 8-bit RGBA one (type GL_UNSIGNED_BYTE), no
/// depth/stencil/accum. Row 0 of the buffer is the bottom.
/// Throws BackendUnavailable (backend "osmesa") with the reason when it cannot be
/// made or when OSMesa was left out at configure time.
std::unique_ptr<GlContext> createOsmesaContext(int width, int height, bool rgba8 = false);

/// libOSMesa is not linked: it (and the LLVM it brings, about 60 ms of dynamic loading)
/// is opened on first use, so that commands and tests that make no OSMesa context never
/// map it. The library: $GLP_OSMESA_LIBRARY when set (a Mesa build of your own, say),
/// else libOSMesa.so.8, else the one found at configure time. The evaluators call this
/// in the parent before forking, so their children inherit the mapping; it never throws
/// (a library that cannot be opened is reported when a context is made).
void preloadOsmesa();

struct EglOptions {
  bool core_profile = false;  // else compatibility profile
  int major = 0, minor = 0;   // 0.0 = the implementation's default version
  /// Empty: EGL_MESA_platform_surfaceless. Otherwise an EGL device (platform
  /// EGL_EXT_platform_device) named by its index in listEglDevices() ("0") or by
  /// its DRM device file ("/dev/dri/renderD128").
  std::string device;
  /// The framebuffer object's colour buffer: RGBA32F, or with `rgba8` GL_RGBA8.
  bool rgba8 = false;
};

/// EGL context, no surface; a complete RGBA32F (EglOptions::rgba8: RGBA8) framebuffer object of width x height
/// is bound as draw and read framebuffer, the viewport covers it. Throws
/// BackendUnavailable (backend "egl") with the failing call and EGL error.
std::unique_ptr<GlContext> createEglContext(const EglOptions& options, int width, int height);

/// EGL devices (EGL_EXT_device_enumeration), one line each: "index: drm-file
/// (extensions)". Initializes EGL in the calling process, so call it from an
/// isolated child when the process will make contexts later. Empty when EGL or the
/// extension is missing.
std::vector<std::string> listEglDevices();

/// GL_RGBA32F, GL_CLAMP_* and friends, which older headers may lack.
inline constexpr GLenum kRgba32f = 0x8814;
inline constexpr GLenum kRgba8 = 0x8058;
inline constexpr GLenum kClampVertexColor = 0x891A;
inline constexpr GLenum kClampFragmentColor = 0x891B;
inline constexpr GLenum kClampReadColor = 0x891C;
inline constexpr GLenum kFixedOnly = 0x891D;  // the initial fragment and read clamp

}  // namespace glp::gl
