/* Stand-alone reproducer of the known deviation softpipe-glsl-points-back-facing
 * (src/judge/deviations.cpp), without glparity.
 *
 *   cc tests/repro/softpipe-glsl-points-back-facing.c -o repro -lEGL -lGL && GALLIUM_DRIVER=softpipe ./repro
 *
 * GL 3.3 section 3.4 (points) and the GLSL 3.30 built-in gl_FrontFacing: fragments of
 * points and lines are front facing. A core 3.3 context on EGL surfaceless draws two
 * GL_POINTS into an 8 x 8 RGBA32F framebuffer object, at window (2.2, 2.2) and (5.9, 5.1),
 * with a fragment shader writing red for gl_FrontFacing and green otherwise, at point
 * sizes 1 and 3, and prints the image ('F' front, 'B' back, '.' nothing).
 *
 * On Mesa 22.3.6 softpipe every fragment is 'B'. It also shows a second finding, not a
 * named deviation: the point at (5.9, 5.1) covers pixel (6, 4) at size 1 (GL 3.3: the
 * pixel whose centre lies in the 1 x 1 square around the point, (5, 5)) and the 3 x 3
 * square one pixel right and down. llvmpipe draws 'F' at the right pixels.
 * Exit status 0 when the deviation reproduces (a point fragment is back facing), 1 when
 * every one is front facing, 2 when no context is made (ctest reports that as skipped;
 * with GLP_REQUIRE_GL set it is a failure, 3).
 */
#include <EGL/egl.h>
#include <EGL/eglext.h>
#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>
#include <stdio.h>
#include <stdlib.h>

static int no_context(const char* why) {
  fprintf(stderr, "no context: %s\n", why);
  return getenv("GLP_REQUIRE_GL") ? 3 : 2;
}

static GLuint shader(GLenum type, const char* src) {
  GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &src, NULL);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[1024];
    glGetShaderInfoLog(s, sizeof log, NULL, log);
    fprintf(stderr, "compile: %s\n", log);
    exit(1);
  }
  return s;
}

int main(void) {
  PFNEGLGETPLATFORMDISPLAYEXTPROC get_display = (PFNEGLGETPLATFORMDISPLAYEXTPROC)eglGetProcAddress("eglGetPlatformDisplayEXT");
  if (!get_display) return no_context("no eglGetPlatformDisplayEXT");
  EGLDisplay dpy = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, NULL);
  if (dpy == EGL_NO_DISPLAY || !eglInitialize(dpy, NULL, NULL) || !eglBindAPI(EGL_OPENGL_API))
    return no_context("no surfaceless display");
  /* No config: the context draws into a framebuffer object only (EGL_KHR_no_config_context). */
  const EGLConfig config = (EGLConfig)0;
  const EGLint context_attribs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                                    EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
  EGLContext ctx = eglCreateContext(dpy, config, EGL_NO_CONTEXT, context_attribs);
  if (ctx == EGL_NO_CONTEXT || !eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx)) return no_context("no core 3.3 context");
  printf("%s, %s\n", (const char*)glGetString(GL_RENDERER), (const char*)glGetString(GL_VERSION));

  GLuint fbo, rb;
  glGenFramebuffers(1, &fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glGenRenderbuffers(1, &rb);
  glBindRenderbuffer(GL_RENDERBUFFER, rb);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA32F, 8, 8);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, rb);
  glViewport(0, 0, 8, 8);
  GLuint prog = glCreateProgram();
  glAttachShader(prog, shader(GL_VERTEX_SHADER, "#version 330\nlayout(location = 0) in vec2 pos;\n"
                                                "void main() { gl_Position = vec4(pos, 0.0, 1.0); }\n"));
  glAttachShader(prog, shader(GL_FRAGMENT_SHADER, "#version 330\nout vec4 color;\n"
                                                  "void main() { color = gl_FrontFacing ? vec4(1, 0, 0, 1) : vec4(0, 1, 0, 1); }\n"));
  glLinkProgram(prog);
  glUseProgram(prog);
  GLuint vao, vbo;
  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  glGenBuffers(1, &vbo);
  glBindBuffer(GL_ARRAY_BUFFER, vbo);
  const float v[4] = {2.2f / 4 - 1, 2.2f / 4 - 1, 5.9f / 4 - 1, 5.1f / 4 - 1};  /* window x = (ndc + 1) * 4 */
  glBufferData(GL_ARRAY_BUFFER, sizeof v, v, GL_STATIC_DRAW);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, NULL);
  glEnableVertexAttribArray(0);
  int front = 0, back = 0;
  for (int size = 1; size <= 3; size += 2) {
    glPointSize((float)size);
    glClearColor(0, 0, 0, 0);
    glClear(GL_COLOR_BUFFER_BIT);
    glDrawArrays(GL_POINTS, 0, 2);
    float px[8 * 8 * 4];
    glReadPixels(0, 0, 8, 8, GL_RGBA, GL_FLOAT, px);
    printf("point size %d ('F' front facing, 'B' back facing; row 7 first):\n", size);
    for (int y = 7; y >= 0; --y) {
      for (int x = 0; x < 8; ++x) {
        const float* p = px + 4 * (y * 8 + x);
        const char c = p[0] > 0 ? 'F' : p[1] > 0 ? 'B' : '.';
        front += c == 'F';
        back += c == 'B';
        putchar(c);
      }
      putchar('\n');
    }
  }
  /* The context and display stay until exit: eglTerminate would unload Mesa's driver, and
     a leak checker could then no longer tell the driver's allocations from the program's. */
  if (back > 0) {
    printf("reproduced: %d point fragments are back facing (gl_FrontFacing false), %d front facing\n", back, front);
    return 0;
  }
  printf("not reproduced: every point fragment is front facing\n");
  return 1;
}
