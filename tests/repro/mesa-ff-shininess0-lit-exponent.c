/* Stand-alone reproducer of the known deviation mesa-ff-shininess0-lit-exponent
 * (src/judge/deviations.cpp), without glparity.
 *
 *   cc tests/repro/mesa-ff-shininess0-lit-exponent.c -o repro -lOSMesa && ./repro
 *
 * GL 2.1 section 2.14.1: the specular factor is f_i (n.h)^s, and section 2.1.1 says
 * x^0 = 1 (0^0 = 1), so with shininess 0 a light's specular term is
 * att_i * spot_i * s_cm * s_cli wherever n.VP > 0, whatever n.h is.
 *
 * Mesa's fixed-function vertex program (src/mesa/main/ffvertex_prog.c, build_lighting)
 * with the state key's material_shininess_is_zero set computes the dot products with
 * one DP3 and no write mask, so n.VP lands in all four components of `dots`. For a
 * light without attenuation it then uses a "degenerate LIT" (factor 1): right. For an
 * attenuated light (k0, k1, k2 != 1, 0, 0) or a spot light (cutoff != 180) it runs
 * `LIT lit, dots`, whose exponent is dots.w = n.VP: the factor becomes
 * (n.VP)^(n.VP), e.g. 0.692 at n.VP = 1/e, instead of 1.
 *
 * One flat-shaded triangle, its provoking vertex at the origin with n.VP = 1/e, lit by
 * light 0 (specular only, 0.5) in three ways:
 *   directional, no cone      expected 0.5   (Mesa: right)
 *   positional, k1 = 1, d = 1 expected 0.25  (Mesa 22.3: 0.25 * 0.692 = 0.173)
 *   directional spot, 60 deg  expected 0.5   (Mesa 22.3: 0.5 * 0.692 = 0.346)
 * Exit status 0 when the deviation reproduces (both attenuated cases off by the factor,
 * the control right), 1 when Mesa gives the spec's values, 2 when no context is made
 * (ctest reports that as skipped; with GLP_REQUIRE_GL set it is a failure, 3).
 * Set GALLIUM_DRIVER=softpipe or llvmpipe to choose the driver (both deviate on 22.3.6).
 */
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

enum { W = 8, H = 8 };
static float buf[4 * W * H];

/* Lights the provoking vertex and returns the red channel of a pixel it covers. */
static float draw(int mode) {
  const float c = 0.36787944f; /* n.VP = 1/e */
  const float s = sqrtf(1.0f - c * c);
  const float zero[4] = {0, 0, 0, 1}, spec[4] = {0.5f, 0.5f, 0.5f, 1}, white[4] = {1, 1, 1, 1};
  const float positional[4] = {0, 0, 1, 1}, directional[4] = {0, 0, 1, 0}, down[3] = {0, 0, -1};
  glClearColor(0, 0, 0, 0);
  glClear(GL_COLOR_BUFFER_BIT);
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  glEnable(GL_LIGHTING);
  glEnable(GL_LIGHT0);
  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, zero);
  glLightfv(GL_LIGHT0, GL_AMBIENT, zero);
  glLightfv(GL_LIGHT0, GL_DIFFUSE, zero);
  glLightfv(GL_LIGHT0, GL_SPECULAR, spec);
  glLightfv(GL_LIGHT0, GL_POSITION, mode == 1 ? positional : directional);
  glLightf(GL_LIGHT0, GL_CONSTANT_ATTENUATION, 1);
  glLightf(GL_LIGHT0, GL_LINEAR_ATTENUATION, mode == 1 ? 1.0f : 0.0f);
  glLightfv(GL_LIGHT0, GL_SPOT_DIRECTION, down);
  glLightf(GL_LIGHT0, GL_SPOT_CUTOFF, mode == 2 ? 60.0f : 180.0f);
  glMaterialfv(GL_FRONT_AND_BACK, GL_AMBIENT, zero);
  glMaterialfv(GL_FRONT_AND_BACK, GL_DIFFUSE, zero);
  glMaterialfv(GL_FRONT_AND_BACK, GL_EMISSION, zero);
  glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, white);
  glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, 0);
  glShadeModel(GL_FLAT);
  glBegin(GL_TRIANGLES); /* counter-clockwise: front facing; the last vertex provokes */
  glNormal3f(s, 0, c);
  glVertex3f(-1, -1, 0);
  glVertex3f(1, -1, 0);
  glVertex3f(0, 0, 0); /* VP = (0, 0, 1), d = 1 from the positional light */
  glEnd();
  glFinish();
  return buf[4 * (2 * W + 4)]; /* pixel (4, 2): NDC (0.125, -0.375), inside */
}

int main(void) {
  OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 16, 0, 0, NULL);
  if (!ctx || !OSMesaMakeCurrent(ctx, buf, GL_FLOAT, W, H)) {
    fprintf(stderr, "no OSMesa context\n");
    return getenv("GLP_REQUIRE_GL") ? 3 : 2;
  }
  printf("%s, %s\n", (const char*)glGetString(GL_RENDERER), (const char*)glGetString(GL_VERSION));
  const double x = 0.36787944, factor = pow(x, x);
  const char* names[3] = {"directional, no cone", "positional, k1 = 1, d = 1", "directional spot, cutoff 60"};
  const double expected[3] = {0.5, 0.25, 0.5};
  int right = 0, deviates = 0;
  for (int mode = 0; mode < 3; ++mode) {
    const float v = draw(mode);
    const double mesa = mode == 0 ? expected[0] : expected[mode] * factor;
    const int is_right = fabs(v - expected[mode]) < 1e-4, is_mesa = fabs(v - mesa) < 1e-4;
    printf("%-28s specular %.6f  GL 2.1 says %.6f, (n.VP)^(n.VP) model %.6f  %s\n", names[mode], v, expected[mode], mesa,
           is_right ? "right" : is_mesa ? "DEVIATES: (n.VP)^(n.VP) instead of 1" : "wrong (neither)");
    if (mode == 0) right = is_right;
    else deviates += is_mesa && !is_right;
  }
  OSMesaDestroyContext(ctx);
  if (right && deviates == 2) {
    printf("reproduced: shininess 0 with an attenuated or spot light gives (n.VP)^(n.VP) = %.4f instead of 1\n", factor);
    return 0;
  }
  printf("not reproduced\n");
  return 1;
}
