/* A shared library that is almost an OSMesa and almost an EGL 1.5 library: it exports
 * every entry point glparity opens an implementation's library for (gl/osmesa_context.cpp,
 * gl/egl_dispatch.cpp) but OSMesaCreateContextAttribs and eglGetPlatformDisplay, so that
 * the tests see the one missing symbol named (tests/unit/gl/test_implementations.cpp).
 * None of them is ever called: the load stops at the missing one. */
#define STUB(name) \
  void name(void) {}
STUB(OSMesaMakeCurrent)
STUB(OSMesaDestroyContext)
STUB(OSMesaGetProcAddress)
STUB(eglGetError)
STUB(eglQueryString)
STUB(eglGetProcAddress)
STUB(eglInitialize)
STUB(eglTerminate)
STUB(eglBindAPI)
STUB(eglChooseConfig)
STUB(eglCreateContext)
STUB(eglDestroyContext)
STUB(eglMakeCurrent)
