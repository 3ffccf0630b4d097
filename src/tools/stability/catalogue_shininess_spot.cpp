// Stability cases: specular exponents, spot cones and the steps (n.VP, cone edges).
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "reference/lighting.hpp"
#include "tools/stability/catalogue_builder.hpp"

namespace glp::stability::hazards {

// ---- exponents ------------------------------------------------------------------------

/// Shininess 0: n·VP > 0 everywhere, n·ĥ from −0.6 to 0.96, exactly 0 at φ = −45°.
Case shininessZero(bool attenuated) {
  Builder b(attenuated ? "shininess-0-attenuated" : "shininess-0", "exponents",
            attenuated ? "Shininess 0 with a positional attenuated light: x^0 = 1 wherever n.VP > 0, 0^0 = 1 where n.h <= 0"
                       : "Shininess 0, directional light: x^0 = 1 wherever n.VP > 0, 0^0 = 1 where n.h <= 0 (exactly 0 at one sample)",
            16, 2, 1e-3, 1e-3);
  LightingState& st = b.state();
  st.front.shininess = st.back.shininess = 0;
  Light& L = st.lights[0];
  if (attenuated) {
    // Far along +x: VP ≈ (1, 0, 0) at every sample; att = 1/(1 + 1e-6·d) ≈ 0.5.
    L.position = {1e6, 0, -1, 1};
    L.linear_attenuation = 1e-6;
  } else {
    L.position = {1, 0, 0, 0};
  }
  b.axis("n.h", AxisFrom::NdotH, false);
  b.focus(TermKind::Specular, 0);
  const double phis[] = {-89, -85, -80, -75, -70, -65, -60, -55, -50, -47, -46, -45.5, -44.5, -44, -43,
                         -40, -30, -20, -10, 0, 10, 20, 30, 45, 60, 75, 85, 89};
  for (double phi : phis) {
    Placed p = b.at(-1.0);
    p.normal_eye = unitXZ(phi);
    p.label = "phi=" + sci(phi);
    b.add(p);
  }
  // Exactly n·ĥ = 0: n = (a, 0, −a) and ĥ = (c, 0, c).
  {
    Placed p = b.at(-1.0);
    const double a = f32(std::sqrt(0.5));
    p.normal_eye = {a, 0, -a};
    p.label = "n.h=0 (0^0)";
    b.add(p);
  }
  Case c = b.finish();
  c.notes_text.push_back("GL 2.1 section 2.1.1: 0^0 = 1, so the specular term is s_cm*s_cli at every sample (n.VP > 0)");
  c.notes_text.push_back("docs/lighting-facts.md §6: Mesa ffvertex gives 1, Mesa classic tnl, ANGLE and gl4es give 0 where n.h <= 0");
  if (attenuated)
    c.notes_text.push_back("Mesa ffvertex with an attenuated or spot light and shininess 0 issues LIT with the exponent "
                           "slot holding n.VP (dots = DP3 into all four components): the factor becomes (n.VP)^(n.VP)");
  return c;
}

/// ĥ = VP = (0,0,1) (directional light from the viewer, infinite viewer), n = (√(1−t²), 0, t):
/// n·ĥ = n·VP = t exactly, from 1 down to denormals, 0 and negative.
Case shininess(double s, const std::string& name) {
  Builder b(name, "exponents", "Shininess " + sci(s) + ": (n.h)^s for n.h = n.VP from 1 down to denormals, 0 and below", 16, 2,
            1e-3, 1e-3);
  LightingState& st = b.state();
  st.front.shininess = st.back.shininess = s;
  st.lights[0].position = {0, 0, 1, 0};
  b.axis("n.h", AxisFrom::NdotH, true);
  b.focus(TermKind::Specular, 0);
  const double ts[] = {1.0, 1 - 1e-7, 1 - 1e-6, 1 - 1e-5, 1 - 1e-4, 1 - 1e-3, 0.99, 0.95, 0.9, 0.8, 0.7, 0.5, 0.3,
                       0.1, 1e-2, 1e-3, 1e-4, 1e-6, 1e-8, 1e-12, 1e-20, 1e-30, 1e-37, 1e-40, 1e-44, 0.0, -1e-8, -0.5};
  for (double t : ts) {
    Placed p = b.at(-1.0);
    p.normal_eye = normalWithZ(t);
    p.label = "n.h=" + sci(t);
    b.add(p);
  }
  Case c = b.finish();
  c.notes_text.push_back("x^s has condition number s (docs/lighting-facts.md §7); x^s with s < 1 is steep at 0");
  c.notes_text.push_back("n.h below FLT_MIN (1.2e-38) is a denormal: an evaluator that flushes it gives 0^s");
  return c;
}

// ---- spot cones and steps --------------------------------------------------------------

const double kDeltas[] = {1e-2, -1e-2, 1e-3, -1e-3, 1e-4, -1e-4, 1e-5, -1e-5, 1e-6, -1e-6, 1e-7, -1e-7, 1e-8, -1e-8, 0};

/// A spot light at the eye pointing down −z; samples on the row y = 0 at cosines
/// cos(cutoff) + δ (−VP·ŝ = −z/|V|): z = −x·c/√(1−c²).
Case spotCone(const std::string& name, double cutoff_deg, double exponent, const std::string& description) {
  Builder b(name, "steps", description, 16, 2, 1e-4, 1e-4, 0.0, 0.75);
  LightingState& st = b.state();
  Light& L = st.lights[0];
  L.position = {0, 0, 0, 1};
  L.spot_direction = {0, 0, -1};
  L.spot_cutoff = cutoff_deg;
  L.spot_exponent = exponent;
  st.front.shininess = st.back.shininess = 4;
  b.axis("cos - cos(cutoff)", AxisFrom::SpotMinusCutoff, true);
  b.focus(TermKind::Diffuse, 0);
  const double cc = std::cos(f32(cutoff_deg) * double(3.14159265358979323846264338327950288L) / 180.0);
  for (double d : kDeltas) {
    auto [px, py] = b.nextPixel();
    const double x = b.ex(px), c = cc + d;
    Placed p;
    p.px = px;
    p.py = py;
    p.eye = {x, b.ey(py), -x * c / std::sqrt(1 - c * c)};
    p.normal_eye = {0, 0, 1};
    p.label = "d=" + sci(d);
    b.add(p);
  }
  Case c = b.finish();
  c.notes_text.push_back("the spot factor jumps from cos(cutoff)^e to 0 at the cone edge; samples within ~1e-6 may "
                         "legally land on either side (docs/lighting-facts.md §7)");
  c.notes_text.push_back("Mesa's cone test is strict (cos_cutoff < dot): on the edge it gives 0, the spec's >= gives cos^e");
  return c;
}

/// n·VP straddling 0 with n·ĥ ≈ 0.7: the specular switch f_i.
Case stepNdotVP() {
  Builder b("step-n-dot-vp", "steps", "n.VP straddling 0 at distances 1e-1 ... 1e-8 and exactly 0, n.h ~ 0.71: the specular switch f_i",
            16, 2, 1e-3, 1e-3);
  LightingState& st = b.state();
  st.lights[0].position = {1, 0, 0, 0};
  st.front.shininess = st.back.shininess = 2;
  b.axis("n.VP", AxisFrom::NdotVP, true);
  b.focus(TermKind::Specular, 0);
  const double ts[] = {1e-1, -1e-1, 1e-2, -1e-2, 1e-3, -1e-3, 1e-4, -1e-4, 1e-5, -1e-5,
                       1e-6, -1e-6, 1e-7, -1e-7, 1e-8, -1e-8, 0};
  for (double t : ts) {
    Placed p = b.at(-1.0);
    const double tf = f32(t);
    p.normal_eye = {tf, 0, std::sqrt(1 - tf * tf)};
    p.label = "n.VP=" + sci(t);
    b.add(p);
  }
  Case c = b.finish();
  c.notes_text.push_back("f_i = 0 for n.VP <= 0: the specular term jumps from (n.h)^2 ~ 0.5 to 0; within ~1e-6 either side is legal");
  return c;
}

/// Cutoff 0: only the axis itself is inside (cos = 1 exactly there).
Case spotCutoff0() {
  Builder b("spot-cutoff-0", "steps", "Spot cutoff 0: a vertex exactly on the axis (inside, cos = 1) and at angles 1e-7 ... 0.1 off it",
            16, 1, 1e-4, 1e-4, 0.75, 0.75);
  LightingState& st = b.state();
  Light& L = st.lights[0];
  L.position = {0, 0, 0, 1};
  L.spot_direction = {0, 0, -1};
  L.spot_cutoff = 0;
  L.spot_exponent = 1;
  b.axis("1 - cos", AxisFrom::OneMinusSpotCos, true);
  b.focus(TermKind::Diffuse, 0);
  {
    Placed p = b.at(-1.0);  // pixel 0: x = y = 0, on the axis; |z| a power of two
    p.label = "on axis";
    b.add(p);
  }
  const double thetas[] = {1e-7, 3e-7, 1e-6, 1e-5, 1e-4, 3e-4, 1e-3, 1e-2, 1e-1};
  for (double th : thetas) {
    auto [px, py] = b.nextPixel();
    const double x = b.ex(px);
    Placed p;
    p.px = px;
    p.py = py;
    p.eye = {x, b.ey(py), -x / std::tan(th)};
    p.label = "theta=" + sci(th);
    b.add(p);
  }
  Case c = b.finish();
  c.notes_text.push_back("cos(0) = 1: only -VP.s >= 1 is inside; float rounds cos to 1 within ~3e-4 rad of the axis");
  return c;
}

/// Cutoff 90 with exponent 0: the plane through the light perpendicular to the axis.
Case spotCutoff90() {
  Builder b("spot-cutoff-90", "steps", "Spot cutoff 90, exponent 0: -VP.s straddling 0 (the light's half space) and exactly 0 (on the edge, 0^0)",
            16, 1, 1e-4, 1e-4, 0.0, 0.75);
  LightingState& st = b.state();
  Light& L = st.lights[0];
  L.position = {0, 0, 0, 1};
  L.spot_direction = {0, 0, -1};
  L.spot_cutoff = 90;
  L.spot_exponent = 0;
  b.axis("cos - cos(cutoff)", AxisFrom::SpotMinusCutoff, true);
  b.focus(TermKind::Diffuse, 0);
  for (double d : kDeltas) {
    auto [px, py] = b.nextPixel();
    const double x = b.ex(px);
    Placed p;
    p.px = px;
    p.py = py;
    // −VP·ŝ = −z/|V| = d: z = −x·d/√(1−d²); d = 0 puts the vertex in the plane z = 0.
    p.eye = {x, b.ey(py), -x * d / std::sqrt(1 - d * d)};
    p.normal_eye = {-1, 0, 0};  // facing the light (VP ≈ (−1, 0, 0))
    p.label = "d=" + sci(d);
    b.add(p);
  }
  Case c = b.finish();
  c.notes_text.push_back("on the edge (-VP.s = 0) the spec's >= cos(90) = 0 puts the vertex inside with 0^0 = 1, and the "
                         "reference takes cos(90 deg) = 0 exactly (ref::cosDegrees); an implementation computing "
                         "cos(90 * pi/180) gets -4.4e-8 in float (inside) or 6.1e-17 in double (outside), and Mesa's "
                         "strict test puts it outside: the sample is on a step, either side is legal");
  return c;
}

/// Cutoff 180: no cone at all, whatever the direction or exponent.
Case spotCutoff180() {
  Builder b("spot-cutoff-180", "steps", "Spot cutoff 180 (no cone) with exponent 128: vertices all around the light get spot = 1",
            16, 1, 0.05, 0.05, 8.0, 0.75);
  LightingState& st = b.state();
  Light& L = st.lights[0];
  L.position = {0, 0, -1, 1};
  L.spot_direction = {0, 0, 1};
  L.spot_cutoff = 180;
  L.spot_exponent = 128;
  b.axis("angle from the spot axis (deg)", AxisFrom::Given, false);
  b.focus(TermKind::Diffuse, 0);
  const double zs[] = {-3, -2, -1.5, -1.2, -1.05, -1.01, -1.0, -0.99, -0.95, -0.8, -0.5, 0, 0.5, 1, 2, 4};
  for (double z : zs) {
    Placed p = b.at(z);
    const dvec3 to_v = p.eye - dvec3(0, 0, -1);
    p.axis = std::acos(std::clamp(to_v.z / glm::length(to_v), -1.0, 1.0)) * 180 / kPi;
    p.normal_eye = glm::normalize(dvec3(0, 0, -1) - p.eye);  // facing the light
    p.label = "z=" + sci(z);
    b.add(p);
  }
  return b.finish();
}

/// Vertices as close to the 60° cone edge as float allows, and two controls.
Case spotConeEdge() {
  Builder b("spot-cone-edge-60", "steps", "Vertices exactly on the 60 degree cone edge (as nearly as float inputs allow), exponent 1",
            16, 1, 1e-4, 1e-4, 0.0, 0.75);
  LightingState& st = b.state();
  Light& L = st.lights[0];
  L.position = {0, 0, 0, 1};
  L.spot_direction = {0, 0, -1};
  L.spot_cutoff = 60;
  L.spot_exponent = 1;
  b.axis("cos - cos(cutoff)", AxisFrom::SpotMinusCutoff, true);
  b.focus(TermKind::Diffuse, 0);
  const double cc = ref::cosDegrees<double>(60.0);  // 1/2 exactly
  for (int k = 0; k < 14; ++k) {
    auto [px, py] = b.nextPixel();
    const double x = b.ex(px);
    const double d = k == 12 ? 1e-3 : k == 13 ? -1e-3 : 0.0;
    const double c = cc + d;
    Placed p;
    p.px = px;
    p.py = py;
    p.eye = {x, b.ey(py), -x * c / std::sqrt(1 - c * c)};
    p.label = d == 0 ? "edge" : "d=" + sci(d);
    b.add(p);
  }
  Case c = b.finish();
  c.notes_text.push_back("a vertex on the edge: the spec's >= lights it (0.5), Mesa's strict test does not; both are within rounding");
  return c;
}

}  // namespace glp::stability::hazards
