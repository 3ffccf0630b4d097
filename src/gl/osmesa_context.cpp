// OSMesa context with a GL_FLOAT (or an 8-bit) RGBA colour buffer (compatibility
// profile), from a libOSMesa opened on first use (common_context.hpp preloadOsmesa).
#include <GL/osmesa.h>
#include <dlfcn.h>

#include <atomic>
#include <cstdlib>
#include <map>
#include <mutex>
#include <vector>

#include "gl/common_context.hpp"
#include "core/errors.hpp"
#include "gl/implementations.hpp"

#ifndef GLP_OSMESA_LIBRARY
#define GLP_OSMESA_LIBRARY "libOSMesa.so"
#endif

namespace glp::gl {
namespace {

/// The four OSMesa entry points glparity calls.
struct OsmesaLib {
  decltype(&::OSMesaCreateContextAttribs) CreateContextAttribs = nullptr;
  decltype(&::OSMesaMakeCurrent) MakeCurrent = nullptr;
  decltype(&::OSMesaDestroyContext) DestroyContext = nullptr;
  decltype(&::OSMesaGetProcAddress) GetProcAddress = nullptr;
  std::string error;  // why it could not be loaded ("" when loaded)
};

/// The names to open: $GLP_OSMESA_LIBRARY alone when set (an implementation's rendering
/// child gets it, gl/implementations.hpp), else libOSMesa.so.8, then the configure-time path.
std::vector<std::string> requestedNames() {
  if (const char* env = std::getenv("GLP_OSMESA_LIBRARY"); env && *env) return {env};
  return {"libOSMesa.so.8", GLP_OSMESA_LIBRARY};
}

OsmesaLib loadOsmesa(const std::vector<std::string>& names) {
  OsmesaLib lib;
  std::string tried;
  for (const std::string& n : names) {
    void* h = ::dlopen(n.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!h) {
      const char* why = ::dlerror();
      tried += (tried.empty() ? "" : "; ") + std::string(why ? why : n + ": dlopen failed");
      continue;
    }
    std::string missing;
    auto sym = [&](const char* name) {
      void* p = ::dlsym(h, name);
      if (!p) missing += (missing.empty() ? "" : ", ") + std::string(name);
      return p;
    };
    lib.CreateContextAttribs = reinterpret_cast<decltype(lib.CreateContextAttribs)>(sym("OSMesaCreateContextAttribs"));
    lib.MakeCurrent = reinterpret_cast<decltype(lib.MakeCurrent)>(sym("OSMesaMakeCurrent"));
    lib.DestroyContext = reinterpret_cast<decltype(lib.DestroyContext)>(sym("OSMesaDestroyContext"));
    lib.GetProcAddress = reinterpret_cast<decltype(lib.GetProcAddress)>(sym("OSMesaGetProcAddress"));
    if (missing.empty()) return lib;
    tried += (tried.empty() ? "" : "; ") + n + ": not an OSMesa library (it lacks " + missing + ")";
    lib = OsmesaLib{};
  }
  lib.error = "cannot open libOSMesa: " + tried;
  return lib;
}

/// The library of requestedNames(), opened once per name list: a child that inherited
/// the parent's preloaded library still opens the one its environment names. The last
/// one is found without a lock (a child forked while another thread of the parent held
/// the lock would wait forever).
const OsmesaLib& osmesaLib() {
  struct Entry {
    std::vector<std::string> names;
    OsmesaLib lib;
  };
  static std::atomic<const Entry*> last{nullptr};
  static std::mutex m;
  static auto* libs = new std::map<std::vector<std::string>, const Entry*>;  // never destroyed
  const std::vector<std::string> names = requestedNames();
  if (const Entry* e = last.load(std::memory_order_acquire); e && e->names == names) return e->lib;
  std::lock_guard<std::mutex> lock(m);
  const Entry*& e = (*libs)[names];
  if (!e) e = new Entry{names, loadOsmesa(names)};
  last.store(e, std::memory_order_release);
  return e->lib;
}

void* osmesaGetProc(const char* name) {
  return reinterpret_cast<void*>(osmesaLib().GetProcAddress(name));
}

class OsmesaContext final : public GlContext {
 public:
  OsmesaContext(int w, int h, bool rgba8) {
    if (w <= 0 || h <= 0)
      throw BackendUnavailable("osmesa", "bad buffer size " + std::to_string(w) + "x" + std::to_string(h));
    width_ = w;
    height_ = h;
    const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA,      OSMESA_DEPTH_BITS, 0,
                           OSMESA_STENCIL_BITS, 0,          OSMESA_ACCUM_BITS, 0,
                           OSMESA_PROFILE, OSMESA_COMPAT_PROFILE, 0};
    const OsmesaLib& lib = osmesaLib();
    if (!lib.error.empty()) throw BackendUnavailable("osmesa", lib.error);
    ctx_ = lib.CreateContextAttribs(attribs, nullptr);
    if (!ctx_)
      throw BackendUnavailable("osmesa", "OSMesaCreateContextAttribs(OSMESA_RGBA, compatibility profile) failed");
    // GL_FLOAT makes Mesa back the colour buffer with R32G32B32A32_FLOAT, so
    // lit colours are stored without 8-bit quantization (and unclamped on request);
    // GL_UNSIGNED_BYTE gives the 8-bit RGBA buffer of an ordinary window.
    const GLenum type = rgba8 ? GL_UNSIGNED_BYTE : GL_FLOAT;
    void* storage = nullptr;
    if (rgba8) {
      bytes_.assign(size_t(w) * size_t(h) * 4, 0);
      storage = bytes_.data();
    } else {
      buffer_.assign(size_t(w) * size_t(h) * 4, 0.0f);
      storage = buffer_.data();
    }
    if (!lib.MakeCurrent(ctx_, storage, type, w, h)) {
      lib.DestroyContext(ctx_);
      throw BackendUnavailable("osmesa", std::string("OSMesaMakeCurrent(") + (rgba8 ? "GL_UNSIGNED_BYTE" : "GL_FLOAT") +
                                             ", " + std::to_string(w) + "x" + std::to_string(h) + ") failed");
    }
    std::vector<std::string> missing;
    if (!api_.load(&osmesaGetProc, &missing)) {
      std::string list;
      for (const auto& m : missing) list += (list.empty() ? "" : ", ") + m;
      lib.MakeCurrent(nullptr, nullptr, GL_FLOAT, 0, 0);
      lib.DestroyContext(ctx_);
      throw BackendUnavailable("osmesa", "missing GL entry points: " + list);
    }
    api_.Viewport(0, 0, w, h);
  }
  ~OsmesaContext() override {
    const OsmesaLib& lib = osmesaLib();
    lib.MakeCurrent(nullptr, nullptr, GL_FLOAT, 0, 0);
    lib.DestroyContext(ctx_);
  }
  std::string platform() const override { return "osmesa"; }

 private:
  OSMesaContext ctx_ = nullptr;
  std::vector<float> buffer_;  // the colour buffer itself (bottom row first)
  std::vector<unsigned char> bytes_;  // the same, 8-bit
};

}  // namespace

void preloadOsmesa() {
  if (osmesaPreloadEnabled()) (void)osmesaLib();
}

std::unique_ptr<GlContext> createOsmesaContext(int width, int height, bool rgba8) {
  return std::make_unique<OsmesaContext>(width, height, rgba8);
}

}  // namespace glp::gl
