// Stability cases: modelview transforms, colours outside [0, 1], NaN and Inf inputs.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "tools/stability/catalogue_builder.hpp"

namespace glp::stability::hazards {

// ---- transforms -----------------------------------------------------------------------------

namespace {

/// n unit normals on a cone around +z.
std::vector<dvec3> spreadNormals(int n) {
  std::vector<dvec3> v;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * kPi * k / n;
    v.push_back(glm::normalize(dvec3(0.5 * std::cos(a), 0.5 * std::sin(a), 0.8)));
  }
  return v;
}

}  // namespace

Case transformNonUniform() {
  Builder b("transform-nonuniform-scale", "transforms", "Non-uniform scale (4, 0.25, 1000) under GL_NORMALIZE: the normal matrix is diag(1/4, 4, 1/1000)",
            16, 1, 1e-3, 1e-3);
  b.setModelview(glm::scale(dmat4(1.0), dvec3(4, 0.25, 1000)));
  LightingState& st = b.state();
  st.normalize = true;
  st.lights[0].position = {0.3, 0.2, 1, 0};
  b.axis("sample", AxisFrom::Given, false);
  b.focus(TermKind::Diffuse, 0);
  int k = 0;
  for (const dvec3& n : spreadNormals(12)) {
    Placed p = b.at(-1.0 - 0.1 * k);
    p.normal_eye = n;
    p.axis = k++;
    p.label = "sample " + std::to_string(p.axis);
    b.add(p);
  }
  return b.finish();
}

/// Modelview rows (1,0,0), (0,1,0), (a, b, c): det = c. Nearly singular with c = 2^-10
/// and a = b = 64 (condition ~4e6), singular with c = 0.
Case transformSingular(bool singular) {
  Builder b(singular ? "transform-singular" : "transform-nearly-singular", "transforms",
            singular ? "Singular modelview (depth row (64, 64, 0)): the normal matrix M^-1 does not exist"
                     : "Nearly singular modelview (depth row (64, 64, 2^-10), condition ~4e6): the normal matrix amplifies rounding",
            16, 1, 1e-3, 1e-3);
  dmat4 M(1.0);
  M[0][2] = 64;  // column 0, row 2
  M[1][2] = 64;
  M[2][2] = singular ? 0.0 : 0x1p-10;
  M[3][2] = -1;  // translation in depth
  b.setModelview(M);
  LightingState& st = b.state();
  st.normalize = true;
  st.lights[0].position = {0.3, 0.2, 1, 0};
  b.axis("eye normal x", AxisFrom::Given, false);
  b.focus(TermKind::Diffuse, 0);
  for (int k = 0; k < 12; ++k) {
    Placed p = b.at(-1.0);
    if (singular) p.eye.z = 64 * (p.eye.x + p.eye.y) - 1;  // what the singular matrix gives
    const double nx = 0.05 + 0.08 * k;
    p.normal_eye = glm::normalize(dvec3(nx, 0.1, 1));
    p.axis = p.normal_eye.x;
    p.label = "n.x=" + sci(p.normal_eye.x);
    b.add(p);
  }
  Case c = b.finish();
  if (singular) {
    c.notes_text.push_back("a singular modelview leaves the normal transform undefined (GL 2.1 section 2.11.3); Mesa falls "
                           "back to the identity inverse, the GLSL path gets Inf/NaN uniforms");
    notReplayable(c, "the reference rasterizer inverts the modelview to place the tiny triangles");
  } else {
    c.notes_text.push_back("the eye normal n_obj M^-1 cancels: (n.x + 64 n.z) - 64 n.z; one ULP of n_obj moves it by ~1e-5");
  }
  return c;
}

Case transformHugeTranslation() {
  Builder b("transform-huge-translation", "transforms",
            "Modelview translation 2^26 in depth with the light 1 away from the object (both in object space): float positions are multiples of 8",
            16, 1, 0.05, 0.05, 0.75, 0.75);
  const double T = -0x1p26;
  b.setModelview(glm::translate(dmat4(1.0), dvec3(0, 0, T)));
  LightingState& st = b.state();
  st.eyeFromLight = glm::translate(dmat4(1.0), dvec3(0, 0, T));  // glLight under the same modelview
  Light& L = st.lights[0];
  L.position = {0, 0, 2, 1};
  L.constant_attenuation = 0;
  L.quadratic_attenuation = 1;
  b.axis("object z", AxisFrom::Given, false);
  b.focus(TermKind::Diffuse, 0);
  const double zs[] = {-1, -0.75, -0.5, -0.3, -0.1, 0, 0.1, 0.3, 0.5, 0.75, 1, 1.25, 1.5};
  for (double z : zs) {
    Placed p = b.at(T + z);
    p.axis = z;
    p.label = "z_obj=" + sci(z);
    b.add(p);
  }
  Case c = b.finish();
  c.notes_text.push_back("double holds the object-space offsets exactly (2^26 + z needs < 53 bits): the reference is exact, "
                         "float keeps multiples of 8 and loses the geometry");
  return c;
}

// ---- colours ---------------------------------------------------------------------------------

Case colors(int which) {
  const char* names[] = {"colors-negative", "colors-above-one", "colors-huge"};
  const char* desc[] = {"Negative light and material colours (legal): negative terms, the clamped sum stays in [0,1]",
                        "Colours above 1 (legal): terms above 1, clamped only after lighting",
                        "Huge colours: 1e30 x 1e-30 = 1, 1e30 x 1e30 overflows to Inf (expected), and 0 x (1e30 x 1e30) must stay 0"};
  Builder b(names[which], "colours", desc[which], 8, 2, 1e-3, 1e-3);
  LightingState& st = b.state();
  Light& L = st.lights[0];
  L.position = {0.3, 0.2, 1, 0};
  if (which == 0) {
    L.ambient = {-0.2, 0.1, 0, 1};
    L.diffuse = {-0.5, 0.25, 1, 1};
    L.specular = {0.5, -0.5, 1, 1};
    st.front.diffuse = {1, -1, 0.5, 1};
    st.front.emission = {-0.1, 0.2, 0.05, 1};
  } else if (which == 1) {
    L.ambient = {2, 1.5, 1, 1};
    L.diffuse = {4, 3, 2, 1};
    L.specular = {8, 4, 2, 1};
    st.front.ambient = {2, 2, 2, 1};
    st.front.diffuse = {1.5, 2, 3, 1};
  } else {
    st.front.ambient = {1e30, 1e30, 1e30, 1};
    st.front.diffuse = {1e-30, 1e-30, 1e-30, 1};
    st.front.specular = {1e30, 1e30, 1e30, 1};
    L.ambient = {1e-30, 2e-30, 3e-30, 1};
    L.diffuse = {1e30, 2e30, 3e30, 1};
    L.specular = {1e30, 1, 1e-30, 1};
  }
  st.back = st.front;
  b.axis("n.VP", AxisFrom::NdotVP, false);
  b.focus(TermKind::Sum, -1);
  for (int k = 0; k < 12; ++k) {
    Placed p = b.at(-1.0);
    // Half the samples face away from the light: f_i = 0 and n.VP < 0.
    p.normal_eye = k < 6 ? glm::normalize(dvec3(0.1 * k, 0.1, 1)) : glm::normalize(dvec3(-0.3, -0.2, -1 + 0.1 * (k - 6)));
    p.label = k < 6 ? "facing" : "away";
    b.add(p);
  }
  Case c = b.finish();
  c.color_rule = true;
  c.notes_text.push_back("GL 2.1: colours are unrestricted and clamped after lighting; clamping inputs first is a deviation");
  if (which == 2)
    c.notes_text.push_back("precomputing light x material products (Mesa's LIGHTPROD) gives 1e30 x 1e30 = Inf, then Inf x 0 = NaN "
                           "where the truth is 0");
  return c;
}

// ---- NaN and Inf -------------------------------------------------------------------------------

Case nanInputs() {
  Builder b("nan-inf-inputs", "non-finite",
            "NaN and Inf in per-vertex inputs (normal, colour under colour material) next to clean samples: containment",
            8, 2, 1e-3, 1e-3);
  LightingState& st = b.state();
  st.lights[0].position = {0.3, 0.2, 1, 0};
  st.color_material.enabled = true;
  st.color_material.mode = ColorMaterialMode::Diffuse;
  b.axis("sample", AxisFrom::Given, false);
  b.focus(TermKind::Diffuse, 0);
  for (int k = 0; k < 12; ++k) {
    Placed p = b.at(-1.0);
    p.normal_eye = glm::normalize(dvec3(0.1 * k, 0.05, 1));
    p.color = {0.9, 0.6, 0.3, 1};
    p.axis = k;
    p.label = "clean";
    switch (k % 4) {
      case 1:
        p.normal_eye = {kNaN, 0, 1};
        p.label = "normal NaN";
        break;
      case 2:
        p.color = {kNaN, 0.5, 0.5, 1};
        p.label = "colour NaN";
        break;
      case 3:
        p.normal_eye = {kInf, 0, 1};
        p.label = "normal Inf";
        break;
      default: break;
    }
    if (k % 4 != 0) {
      p.undefined = true;
      p.why = "a non-finite input (GL 2.1 section 2.1.1: unspecified, but must not interrupt GL)";
    }
    b.add(p);
  }
  Case c = b.finish();
  notReplayable(c, "the scene format takes finite floats only");
  c.notes_text.push_back("the clean samples must stay correct: NaN must not leak into neighbouring vertices");
  return c;
}

Case infLight() {
  Builder b("inf-light", "non-finite", "An Inf component in one light's position and a clean second light: the clean light's terms are defined",
            8, 1, 1e-3, 1e-3);
  LightingState& st = b.state();
  st.lights[0].position = {kInf, 0, 1, 0};
  st.lights[1] = st.lights[0];
  st.lights[1].position = {0.3, 0.2, 1, 0};
  b.axis("sample", AxisFrom::Given, false);
  b.focus(TermKind::Diffuse, 1);
  for (int k = 0; k < 8; ++k) {
    Placed p = b.at(-1.0);
    p.normal_eye = glm::normalize(dvec3(0.1 * k, 0.05, 1));
    p.axis = k;
    p.label = "sample " + std::to_string(k);
    b.add(p);
  }
  Case c = b.finish();
  notReplayable(c, "the scene format takes finite floats only");
  c.undefined_lights = {0};
  c.undefined_lights_reason = "light 0 has an Inf position component (GL 2.1 section 2.1.1: unspecified)";
  return c;
}

// ---- integer and 16.16 vertex arrays ------------------------------------------------------------

Case byteNormalExtremes() {
  Builder b("byte-normal-extremes", "conversion",
            "GL_BYTE normals at the ends of the range and at 0, lit by a light along +x: n.VP is the converted x "
            "component itself (GL 2.1 Table 2.9: (2c + 1) / 255; GL 4.2: max(c / 127, -1); a naive c / 127 "
            "gives -1.008 at -128)",
            8, 2, 1e-3, 1e-3);
  LightingState& st = b.state();
  st.lights[0].position = {1, 0, 0, 0};
  st.normal_type = AttribType::Byte;
  b.axis("byte", AxisFrom::Given, false);
  b.focus(TermKind::Diffuse, 0);
  // The x components that store as these bytes; y and z as small as a byte gets (0 -> 1/255).
  for (int c : {-128, -127, -64, -1, 0, 1, 63, 64, 126, 127}) {
    Placed p = b.at(-1.0);
    p.normal_eye = {convertComponent(AttribType::Byte, c), convertComponent(AttribType::Byte, 0),
                    convertComponent(AttribType::Byte, 0)};
    p.axis = c;
    p.label = "byte " + std::to_string(c);
    b.add(p);
  }
  Case c = b.finish();
  c.notes_text.push_back("GL 2.1 reaches -1 at -128 and has no 0: a normal (0, 0, 127) is (1/255, 1/255, 1); Mesa's "
                         "GL 4.2 rule is the known deviation mesa-signed-normalized-gl42-rule");
  return c;
}

Case fixedNormalOverflow() {
  Builder b("fixed-normal-overflow", "conversion",
            "GL_FIXED (16.16) normals near the format's end at +-32768, with GL_NORMALIZE: a component beyond "
            "[-32768, 32768) does not fit; the nearest GLfixed is the end of the range, which turns the normal",
            8, 2, 1e-3, 1e-3);
  LightingState& st = b.state();
  st.lights[0].position = {1, 0, 1, 0};
  st.normalize = true;
  st.normal_type = AttribType::Fixed;
  b.axis("|n.x|", AxisFrom::Given, true);
  b.focus(TermKind::Diffuse, 0);
  for (double x : {1000.0, 16384.0, 32767.0, 32767.99, 32768.0, 40000.0, 65536.0, 1e6}) {
    Placed p = b.at(-1.0);
    p.normal_eye = {x, 0, 32000};
    p.axis = x;
    p.label = "n.x " + sci(x);
    b.add(p);
  }
  Case c = b.finish();
  c.notes_text.push_back("OpenGL ES 1.1's GL_FIXED only: the desktop evaluators are n/a; the reference lights the "
                         "clamped 16.16 value, as a program storing the float in a GLfixed would send");
  return c;
}

}  // namespace glp::stability::hazards
