// Stand-ins for the context factories whose library was left out at configure time.
#include "gl/common_context.hpp"

#include "core/errors.hpp"

namespace glp::gl {

#ifndef GLP_HAVE_OSMESA
std::unique_ptr<GlContext> createOsmesaContext(int, int, bool) {
  throw BackendUnavailable("osmesa", "built without OSMesa (libosmesa6-dev not found at configure time)");
}
void preloadOsmesa() {}
#endif

#ifndef GLP_HAVE_EGL
std::unique_ptr<GlContext> createEglContext(const EglOptions&, int, int) {
  throw BackendUnavailable("egl", "built without EGL (libegl-dev not found at configure time)");
}
std::vector<std::string> listEglDevices() { return {}; }
#endif

}  // namespace glp::gl
