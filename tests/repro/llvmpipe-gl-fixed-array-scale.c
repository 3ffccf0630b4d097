/* Stand-alone reproducer of the known deviation llvmpipe-gl-fixed-array-scale
 * (src/judge/deviations.cpp), without glparity: plain C against libEGL and libGLESv1_CM.
 *
 *   cc tests/repro/llvmpipe-gl-fixed-array-scale.c -o repro -lEGL -lGLESv1_CM && ./repro
 *
 * OpenGL ES 1.1 (its fixed data type, the one OES_fixed_point adds): a GLfixed is a
 * two's-complement S15.16 fixed-point number, the integer k standing for k / 2^16. An
 * array given with glNormalPointer(GL_FIXED) or glColorPointer(4, GL_FIXED) must
 * therefore reach the lighting as k / 65536.
 *
 * llvmpipe's vertex fetch (gallivm, src/gallium/auxiliary/gallivm/lp_bld_format_soa.c,
 * lp_build_extract_soa_chan, case UTIL_FORMAT_TYPE_FIXED) converts a fixed-point channel
 * of n bits as (float)k * (1.0 / ((1 << (n/2)) - 1)), that is k / 65535 for GL_FIXED:
 * every GL_FIXED vertex attribute is 65536/65535 = 1 + 1.53e-5 times too large (1.1e-5 at
 * 0.7). softpipe, whose vertex fetch does not go through gallivm, reads k / 65536.
 *
 * The program draws 65537 points, one per pixel of a 257x256 RGBA8 framebuffer object,
 * lit by a white directional light along +x with a white diffuse material: point k gets
 * the normal (k/65536, 0, 0), so its red byte is round(255 * n_x). It draws them three
 * ways and compares the bytes:
 *   A  normals GL_FLOAT k/65536 (the value the spec gives the GLfixed k)
 *   B  normals GL_FIXED k
 *   C  normals GL_FLOAT fl(k * fl(1/65535)) (llvmpipe's conversion, sent as floats)
 * and the same with the colour array (lighting off): point k's colour (k/65536, ...).
 * A correct implementation gives B == A everywhere. llvmpipe gives B == C everywhere and
 * B != A where k/65536 lies just below a rounding boundary (j + 0.5)/255 (127 of the 65537
 * normals on Mesa 22.3.6).
 * Exit status 0 when the deviation reproduces (B == C everywhere, B != A somewhere, for
 * normals and colours), 1 when the fixed arrays are read as k/65536, 2 when no context
 * is made (ctest reports that as skipped; with GLP_REQUIRE_GL set it is a failure, 3).
 * Set GALLIUM_DRIVER=llvmpipe or softpipe to choose the driver (llvmpipe deviates).
 */
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GLES/gl.h>
#include <GLES/glext.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { W = 257, H = 256, N = 65537 };
static GLfixed fixed_attr[4 * N];
static float spec_attr[4 * N], llvmpipe_attr[4 * N], position[3 * N];
static unsigned char bytes[3][4 * W * H];

/* Draws the N points with the normal (lit) or colour (unlit) array `attr`, GL_FIXED or
 * GL_FLOAT, into `out`. */
static void draw(int lit, GLenum type, const void* attr, unsigned char* out) {
  const GLfloat zero[4] = {0, 0, 0, 1}, one[4] = {1, 1, 1, 1}, along_x[4] = {1, 0, 0, 0};
  glClear(GL_COLOR_BUFFER_BIT);
  glEnableClientState(GL_VERTEX_ARRAY);
  glVertexPointer(3, GL_FLOAT, 0, position);
  if (lit) {
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    glLightModelfv(GL_LIGHT_MODEL_AMBIENT, zero);
    glLightfv(GL_LIGHT0, GL_AMBIENT, zero);
    glLightfv(GL_LIGHT0, GL_DIFFUSE, one);
    glLightfv(GL_LIGHT0, GL_SPECULAR, zero);
    glLightfv(GL_LIGHT0, GL_POSITION, along_x);
    glMaterialfv(GL_FRONT_AND_BACK, GL_AMBIENT, zero);
    glMaterialfv(GL_FRONT_AND_BACK, GL_DIFFUSE, one);
    glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, zero);
    glMaterialfv(GL_FRONT_AND_BACK, GL_EMISSION, zero);
    glDisableClientState(GL_COLOR_ARRAY);
    glEnableClientState(GL_NORMAL_ARRAY);
    glNormalPointer(type, 4 * (type == GL_FIXED ? sizeof(GLfixed) : sizeof(float)), attr);
  } else {
    glDisable(GL_LIGHTING);
    glDisableClientState(GL_NORMAL_ARRAY);
    glEnableClientState(GL_COLOR_ARRAY);
    glColorPointer(4, type, 0, attr);
  }
  glDrawArrays(GL_POINTS, 0, N);
  glFinish();
  glReadPixels(0, 0, W, H, GL_RGBA, GL_UNSIGNED_BYTE, out);
}

/* How many points' red bytes differ between a and b; the first one in *first. */
static int differ(const unsigned char* a, const unsigned char* b, int* first) {
  int n = 0;
  *first = -1;
  for (int k = 0; k < N; ++k)
    if (a[4 * k] != b[4 * k]) {
      if (*first < 0) *first = k;
      ++n;
    }
  return n;
}

int main(void) {
  EGLDisplay dpy = eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, NULL);
  const EGLint attribs[] = {EGL_CONTEXT_CLIENT_VERSION, 1, EGL_NONE};
  EGLContext ctx = EGL_NO_CONTEXT;
  if (dpy != EGL_NO_DISPLAY && eglInitialize(dpy, NULL, NULL) && eglBindAPI(EGL_OPENGL_ES_API))
    ctx = eglCreateContext(dpy, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attribs);
  if (ctx == EGL_NO_CONTEXT || !eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx)) {
    fprintf(stderr, "no EGL surfaceless OpenGL ES 1.1 context\n");
    return getenv("GLP_REQUIRE_GL") ? 3 : 2;
  }
  PFNGLGENFRAMEBUFFERSOESPROC genFramebuffers = (PFNGLGENFRAMEBUFFERSOESPROC)eglGetProcAddress("glGenFramebuffersOES");
  PFNGLBINDFRAMEBUFFEROESPROC bindFramebuffer = (PFNGLBINDFRAMEBUFFEROESPROC)eglGetProcAddress("glBindFramebufferOES");
  PFNGLGENRENDERBUFFERSOESPROC genRenderbuffers =
      (PFNGLGENRENDERBUFFERSOESPROC)eglGetProcAddress("glGenRenderbuffersOES");
  PFNGLBINDRENDERBUFFEROESPROC bindRenderbuffer =
      (PFNGLBINDRENDERBUFFEROESPROC)eglGetProcAddress("glBindRenderbufferOES");
  PFNGLRENDERBUFFERSTORAGEOESPROC renderbufferStorage =
      (PFNGLRENDERBUFFERSTORAGEOESPROC)eglGetProcAddress("glRenderbufferStorageOES");
  PFNGLFRAMEBUFFERRENDERBUFFEROESPROC framebufferRenderbuffer =
      (PFNGLFRAMEBUFFERRENDERBUFFEROESPROC)eglGetProcAddress("glFramebufferRenderbufferOES");
  PFNGLCHECKFRAMEBUFFERSTATUSOESPROC checkFramebufferStatus =
      (PFNGLCHECKFRAMEBUFFERSTATUSOESPROC)eglGetProcAddress("glCheckFramebufferStatusOES");
  if (!genFramebuffers || !bindFramebuffer || !genRenderbuffers || !bindRenderbuffer || !renderbufferStorage ||
      !framebufferRenderbuffer || !checkFramebufferStatus) {
    fprintf(stderr, "no GL_OES_framebuffer_object\n");
    return getenv("GLP_REQUIRE_GL") ? 3 : 2;
  }
  GLuint fbo = 0, rbo = 0;
  genFramebuffers(1, &fbo);
  genRenderbuffers(1, &rbo);
  bindRenderbuffer(GL_RENDERBUFFER_OES, rbo);
  renderbufferStorage(GL_RENDERBUFFER_OES, GL_RGBA8_OES, W, H);
  bindFramebuffer(GL_FRAMEBUFFER_OES, fbo);
  framebufferRenderbuffer(GL_FRAMEBUFFER_OES, GL_COLOR_ATTACHMENT0_OES, GL_RENDERBUFFER_OES, rbo);
  if (checkFramebufferStatus(GL_FRAMEBUFFER_OES) != GL_FRAMEBUFFER_COMPLETE_OES) {
    fprintf(stderr, "RGBA8 framebuffer object incomplete\n");
    return getenv("GLP_REQUIRE_GL") ? 3 : 2;
  }
  printf("%s, %s\n", (const char*)glGetString(GL_RENDERER), (const char*)glGetString(GL_VERSION));
  glViewport(0, 0, W, H);
  glDisable(GL_DITHER);
  glClearColor(0, 0, 0, 0);
  const float llvmpipe_scale = (float)(1.0 / 65535);
  for (int k = 0; k < N; ++k) {
    position[3 * k] = ((float)(k % W) + 0.5f) / W * 2 - 1;
    position[3 * k + 1] = ((float)(k / W) + 0.5f) / H * 2 - 1;
    position[3 * k + 2] = 0;
    for (int c = 0; c < 4; ++c) {
      const int v = c == 3 ? 65536 : c == 0 ? k : 0; /* (k/65536, 0, 0, 1) */
      fixed_attr[4 * k + c] = v;
      spec_attr[4 * k + c] = (float)v / 65536.0f;
      llvmpipe_attr[4 * k + c] = (float)v * llvmpipe_scale;
    }
  }
  int reproduced = 1;
  for (int lit = 1; lit >= 0; --lit) {
    const char* what = lit ? "glNormalPointer (lit, diffuse n_x)" : "glColorPointer (unlit)";
    draw(lit, GL_FLOAT, spec_attr, bytes[0]);
    draw(lit, GL_FIXED, fixed_attr, bytes[1]);
    draw(lit, GL_FLOAT, llvmpipe_attr, bytes[2]);
    int first_spec = -1, first_model = -1;
    const int off_spec = differ(bytes[1], bytes[0], &first_spec), off_model = differ(bytes[1], bytes[2], &first_model);
    printf("%s: GL_FIXED k against GL_FLOAT k/65536: %d of %d bytes differ", what, off_spec, N);
    if (first_spec >= 0)
      printf(" (first k = %d = %.9f: %d instead of %d)", first_spec, first_spec / 65536.0, bytes[1][4 * first_spec],
             bytes[0][4 * first_spec]);
    printf("; against GL_FLOAT fl(k * fl(1/65535)): %d differ\n", off_model);
    reproduced = reproduced && off_spec > 0 && off_model == 0;
  }
  /* The context and display stay until exit: eglTerminate would unload Mesa's driver, and
     a leak checker could then no longer tell the driver's allocations from the program's. */
  if (reproduced) {
    printf("reproduced: GL_FIXED vertex arrays are read as k / 65535 instead of k / 65536 (x 1.0000153)\n");
    return 0;
  }
  printf("not reproduced\n");
  return 1;
}
