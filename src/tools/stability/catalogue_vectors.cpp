// Stability cases: degenerate vectors (half vector zero, vertex at the light, zero
// normals and spot directions).
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "tools/stability/catalogue_builder.hpp"

namespace glp::stability::hazards {

// ---- degenerate vectors -----------------------------------------------------------------

/// Infinite viewer, positional light behind the vertices on the eye's axis: VP → (0,0,−1),
/// h = VP + (0,0,1) → 0. Exactly 0 at pixel 0 (x = y = 0).
Case halfVectorZeroInfinite() {
  Builder b("half-vector-zero-infinite", "degenerate",
            "Half vector zero, infinite viewer: the light straight behind the vertex (VP = (0,0,-1)), and angles 1e-7 ... 0.3 from it",
            16, 1, 1e-8, 1e-8, 0.75, 0.75);
  LightingState& st = b.state();
  // The light at the eye's position, the vertices behind it (z > 0; nothing clips
  // here): VP = (−x, 0, −z)/d → (0, 0, −1) as x/z → 0, so h = VP + (0,0,1) → 0.
  st.lights[0].position = {0, 0, 0, 1};
  st.front.shininess = st.back.shininess = 1;
  b.axis("|h|", AxisFrom::Given, true);
  b.focus(TermKind::Specular, 0);
  const dvec3 n = glm::normalize(dvec3(-0.6, 0, -0.8));  // facing the light in front of it
  {
    Placed p = b.at(1.0);
    p.normal_eye = n;
    p.axis = 0;
    p.label = "h=0 (specular unspecified: normalize(0))";
    b.add(p);
  }
  const double thetas[] = {1e-7, 1e-6, 1e-5, 1e-4, 1e-3, 1e-2, 3e-2, 0.1, 0.3};
  for (double th : thetas) {
    auto [px, py] = b.nextPixel();
    const double x = b.ex(px);
    Placed p;
    p.px = px;
    p.py = py;
    p.reference_limited = th < 2e-4;
    p.eye = {x, b.ey(py), x / std::tan(th)};
    p.normal_eye = n;
    const dvec3 v = f32(p.eye);
    p.axis = glm::length(glm::normalize(-v) + dvec3(0, 0, 1));
    p.label = "theta=" + sci(th);
    b.add(p);
  }
  Case c = b.finish();
  c.notes_text.push_back("h = 0 exactly is unspecified; near it h = VP + (0,0,1) cancels in z but its lateral direction is well defined");
  c.notes_text.push_back("below |h| ~ 2e-4 the double reference itself loses ~1e-16/|h| (it forms h from rounded unit vectors): "
                         "those samples are marked reference-limited");
  return c;
}

/// Local viewer: the light on the eye ray beyond the vertex, VP = −VPe.
Case halfVectorZeroLocal() {
  Builder b("half-vector-zero-local", "degenerate",
            "Half vector zero, local viewer: the light on the eye ray beyond the vertex (VP = -VPe), and angles 1e-8 ... 0.1 from it",
            16, 1, 1e-2, 1e-2, 0.75, 0.75);
  LightingState& st = b.state();
  const double Lz = 1e8;  // the light at (0, 0, −Lz)
  st.lights[0].position = {0, 0, -Lz, 1};
  st.model.local_viewer = true;
  st.front.shininess = st.back.shininess = 1;
  b.axis("|h|", AxisFrom::Given, true);
  b.focus(TermKind::Specular, 0);
  const dvec3 n = glm::normalize(dvec3(-0.6, 0, -0.8));
  {
    Placed p = b.at(-Lz / 2);
    p.normal_eye = n;
    p.axis = 0;
    p.label = "h=0 (specular unspecified: normalize(0))";
    b.add(p);
  }
  const double thetas[] = {1e-8, 3e-8, 1e-7, 1e-6, 1e-5, 1e-4, 1e-3, 1e-2, 1e-1};
  for (double th : thetas) {
    auto [px, py] = b.nextPixel();
    const double x = b.ex(px);
    // Angle between VP and −VPe: θ = x(1/a + 1/(L − a)) for the vertex at depth a.
    const double q = x * Lz / th, disc = Lz * Lz - 4 * q;
    const double a = disc > 0 ? 2 * q / (Lz + std::sqrt(disc)) : Lz / 2;
    Placed p;
    p.px = px;
    p.py = py;
    p.reference_limited = th < 2e-4;
    p.eye = {x, b.ey(py), -a};
    p.normal_eye = n;
    const dvec3 v = f32(p.eye);
    const dvec3 vpe = glm::normalize(-v), vp = glm::normalize(dvec3(0, 0, -Lz) - v);
    p.axis = glm::length(vp + vpe);
    p.label = "theta=" + sci(th);
    b.add(p);
  }
  Case c = b.finish();
  c.notes_text.push_back("below |h| ~ 2e-4 the double reference itself loses ~1e-16/|h| (it forms h from rounded unit vectors): "
                         "those samples are marked reference-limited");
  return c;
}

/// The light at the eye, vertices approaching it down to 1e-33, and exactly on it.
Case vertexAtLight() {
  Builder b("vertex-at-light", "degenerate",
            "A positional attenuated light and vertices at distances 1 ... 1e-33 from it (|VP|^2 flushes below ~1e-19), and exactly on it",
            16, 1, 1e-36, 1e-36, 0.75, 0.75);
  LightingState& st = b.state();
  Light& L = st.lights[0];
  L.position = {0, 0, 0, 1};
  L.constant_attenuation = 1;
  L.linear_attenuation = 0.5;
  L.quadratic_attenuation = 0.25;
  b.axis("d = |P - V|", AxisFrom::Given, true);
  b.focus(TermKind::Diffuse, 0);
  {
    Placed p = b.at(0.0);
    p.axis = 0;
    p.label = "d=0 (VP = 0/0: diffuse and specular unspecified)";
    b.add(p);
  }
  const double ds[] = {1, 1e-5, 1e-10, 1e-15, 1e-18, 1e-19, 3e-20, 1e-20, 1e-22, 1e-25, 1e-30, 1e-33};
  for (double d : ds) {
    Placed p = b.at(-d);
    p.axis = glm::length(dvec3(f32(p.eye.x), f32(p.eye.y), f32(p.eye.z)));
    p.label = "d=" + sci(d);
    b.add(p);
  }
  return b.finish();
}

Case spotDirectionZero() {
  Builder b("spot-direction-zero", "degenerate", "Zero spot direction with cutoff 45: the spot factor divides by zero everywhere",
            8, 1, 0.1, 0.1, 4.0, 0.75);
  LightingState& st = b.state();
  Light& L = st.lights[0];
  L.position = {0, 0, 1, 1};
  L.spot_direction = {0, 0, 0};
  L.spot_cutoff = 45;
  L.spot_exponent = 1;
  b.axis("x", AxisFrom::Given, false);
  b.focus(TermKind::Diffuse, 0);
  for (int k = 0; k < 8; ++k) {
    Placed p = b.at(-1.0);
    p.axis = p.eye.x;
    p.label = "x=" + sci(p.eye.x);
    b.add(p);
  }
  Case c = b.finish();
  c.notes_text.push_back("normalize(0) of the spot direction is unspecified: every term of the light is, too");
  notReplayable(c, "the scene loader refuses a zero spot direction with a cone (GL leaves the result undefined)");
  return c;
}

Case normalZero(bool normalize) {
  Builder b(normalize ? "normal-zero-normalize" : "normal-zero", "degenerate",
            normalize ? "Zero normals under GL_NORMALIZE (unspecified) next to ordinary ones"
                      : "Zero normals without GL_NORMALIZE: n.VP = 0, so only the ambient term remains (defined)",
            8, 2, 1e-3, 1e-3);
  LightingState& st = b.state();
  st.normalize = normalize;
  st.lights[0].position = {0.3, 0.2, 1, 0};
  b.axis("|n|", AxisFrom::Given, false);
  b.focus(TermKind::Diffuse, 0);
  for (int k = 0; k < 12; ++k) {
    Placed p = b.at(-1.0);
    const bool zero = k % 2 == 0;
    p.normal_eye = zero ? dvec3(0) : glm::normalize(dvec3(0.1 * k, 0.05 * k, 1));
    p.axis = zero ? 0 : 1;
    p.label = zero ? "n=0" : "n unit";
    if (zero && normalize) {
      p.undefined = true;
      p.why = "normalize(0) divides by zero (unspecified)";
    }
    b.add(p);
  }
  Case c = b.finish();
  notReplayable(c, "mesh files refuse zero normals");
  return c;
}

}  // namespace glp::stability::hazards
