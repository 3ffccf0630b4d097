/* Stand-alone reproducer of the known deviation mesa-signed-normalized-gl42-rule
 * (src/judge/deviations.cpp), without glparity.
 *
 *   cc tests/repro/mesa-signed-normalized-gl42-rule.c -o repro -lOSMesa && ./repro
 *
 * GL 2.1 Table 2.9 converts a signed normalized component c of b bits to
 * (2c + 1) / (2^b - 1): a GL_BYTE normal (0, 0, 0) is (1/255, 1/255, 1/255), and
 * (64, 0, 0) is 129/255 = 0.50588 in x. GL 4.2 changed the rule to
 * max(c / (2^(b-1) - 1), -1): 0 and 64/127 = 0.50394.
 *
 * One flat-shaded triangle lit by one white directional light along +x, diffuse only,
 * no ambient, so the lit red channel is n.x: its normals given with glNormalPointer as
 * GL_BYTE (64, 0, 0) and as GL_SHORT (16384, 0, 0).
 *   GL 2.1: byte 129/255 = 0.505882, short 32769/65535 = 0.500023
 *   GL 4.2: byte 64/127 = 0.503937, short 16384/32767 = 0.500015
 * Exit status 0 when the deviation reproduces (the byte normal converts by GL 4.2's rule),
 * 1 when Mesa gives GL 2.1's value, 2 when no context is made (ctest reports that as
 * skipped; with GLP_REQUIRE_GL set it is a failure, 3). Set GALLIUM_DRIVER=softpipe or
 * llvmpipe to choose the driver (both deviate on 22.3.6).
 */
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

enum { W = 8, H = 8 };
static float buf[4 * W * H];

/* Lights the triangle with its normal array of `type` and returns the red channel. */
static float draw(GLenum type, const void* normals) {
  static const float vertices[9] = {-1, -1, 0, 3, -1, 0, -1, 3, 0};
  const float zero[4] = {0, 0, 0, 1}, white[4] = {1, 1, 1, 1}, dir[4] = {1, 0, 0, 0};
  glClearColor(0, 0, 0, 0);
  glClear(GL_COLOR_BUFFER_BIT);
  glEnable(GL_LIGHTING);
  glEnable(GL_LIGHT0);
  glLightfv(GL_LIGHT0, GL_POSITION, dir);
  glLightfv(GL_LIGHT0, GL_DIFFUSE, white);
  glLightfv(GL_LIGHT0, GL_SPECULAR, zero);
  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, zero);
  glMaterialfv(GL_FRONT_AND_BACK, GL_AMBIENT, zero);
  glMaterialfv(GL_FRONT_AND_BACK, GL_DIFFUSE, white);
  glShadeModel(GL_FLAT);
  glEnableClientState(GL_VERTEX_ARRAY);
  glEnableClientState(GL_NORMAL_ARRAY);
  glVertexPointer(3, GL_FLOAT, 0, vertices);
  glNormalPointer(type, 0, normals);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glFinish();
  return buf[4 * (2 * W + 2)];
}

int main(void) {
  OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 16, 0, 0, NULL);
  if (!ctx || !OSMesaMakeCurrent(ctx, buf, GL_FLOAT, W, H)) {
    fprintf(stderr, "no OSMesa context\n");
    return getenv("GLP_REQUIRE_GL") ? 3 : 2;
  }
  printf("%s, %s\n", (const char*)glGetString(GL_RENDERER), (const char*)glGetString(GL_VERSION));
  static const signed char bytes[9] = {64, 0, 0, 64, 0, 0, 64, 0, 0};
  static const short shorts[9] = {16384, 0, 0, 16384, 0, 0, 16384, 0, 0};
  const float b = draw(GL_BYTE, bytes), s = draw(GL_SHORT, shorts);
  const double b21 = 129.0 / 255.0, b42 = 64.0 / 127.0, s21 = 32769.0 / 65535.0, s42 = 16384.0 / 32767.0;
  printf("GL_BYTE 64:     %.7f  GL 2.1 says %.7f, GL 4.2's rule %.7f\n", b, b21, b42);
  printf("GL_SHORT 16384: %.7f  GL 2.1 says %.7f, GL 4.2's rule %.7f\n", s, s21, s42);
  OSMesaDestroyContext(ctx);
  if (fabs(b - b42) < 1e-5 && fabs(b - b21) > 1e-3) {
    printf("reproduced: signed normalized normals convert by GL 4.2's c / (2^(b-1) - 1), not GL 2.1's (2c + 1) / (2^b - 1)\n");
    return 0;
  }
  printf("not reproduced\n");
  return 1;
}
