// Stability cases: magnitudes of positions, normals and light vectors, denormal
// components, and the attenuation's extremes.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "tools/stability/catalogue_builder.hpp"

namespace glp::stability::hazards {

// ---- magnitudes -----------------------------------------------------------------------------

const double kExps[] = {-30, -25, -20, -19.5, -19, -15, -10, -5, 0, 5, 10, 15, 18, 19, 19.25, 19.5, 20, 25, 30, 35, 38};

Case magnitudePosition() {
  Builder b("magnitude-position", "magnitudes",
            "Vertex positions from 1e-30 to 1e38 with the light at the eye and a local viewer: |V|^2 overflows above ~1.8e19 and flushes below ~1e-19",
            16, 2, 1e-33, 1e-33, 0.75, 0.75);
  LightingState& st = b.state();
  st.lights[0].position = {0, 0, 0, 1};
  st.model.local_viewer = true;
  b.axis("|V|", AxisFrom::Given, true);
  b.focus(TermKind::Diffuse, 0);
  for (double e : kExps) {
    Placed p = b.at(-std::pow(10.0, e));
    p.normal_eye = {0.6, 0, 0.8};
    p.axis = std::abs(f32(p.eye.z));
    p.label = "|V|=1e" + sci(e);
    b.add(p);
  }
  Case c = b.finish();
  c.notes_text.push_back("the lighting depends only on directions here: the truth is the same at every magnitude");
  return c;
}

Case magnitudeNormal(bool normalize) {
  Builder b(normalize ? "magnitude-normal" : "magnitude-normal-unnormalized", "magnitudes",
            normalize ? "Normals of length 1e-40 (denormal components) to 1e38 under GL_NORMALIZE: |n|^2 overflows and flushes"
                      : "Normals of length 1e-30 to 1e30 without GL_NORMALIZE: the terms scale with |n| (legal, defined)",
            16, 2, 1e-3, 1e-3);
  LightingState& st = b.state();
  st.normalize = normalize;
  st.lights[0].position = {0, 0, 1, 0};
  st.front.shininess = st.back.shininess = normalize ? 8 : 1;
  b.axis("|n|", AxisFrom::Given, true);
  b.focus(TermKind::Diffuse, 0);
  std::vector<double> exps;
  if (normalize) exps = {-40, -38, -30, -20, -19.5, -19, -10, 0, 10, 19, 19.25, 19.5, 20, 30, 38};
  else exps = {-30, -20, -10, -5, 0, 5, 10, 20, 30};
  for (double e : exps) {
    Placed p = b.at(-1.0);
    p.normal_eye = std::pow(10.0, e) * dvec3(0.6, 0, 0.8);
    p.axis = glm::length(f32(p.normal_eye));
    p.label = "|n|=1e" + sci(e);
    b.add(p);
  }
  return b.finish();
}

/// Eight lights, one per magnitude of the light vector (directional or positional).
Case magnitudeLights(bool positional) {
  Builder b(positional ? "magnitude-light-position" : "magnitude-light-direction", "magnitudes",
            positional ? "Eight positional lights at distances 1 to 1e30 from the vertices: |P - V|^2 overflows above ~1.8e19"
                       : "Eight directional lights whose position vectors have lengths 1e-30 to 1e30: normalize(P) overflows and flushes",
            8, 2, 1e-3, 1e-3);
  LightingState& st = b.state();
  const double exps_dir[] = {-30, -20, -19.5, 0, 19, 19.5, 20, 30};
  const double exps_pos[] = {0, 10, 18, 19, 19.25, 19.5, 20, 30};
  const double* exps = positional ? exps_pos : exps_dir;
  for (int k = 0; k < kMaxLights; ++k) {
    Light& L = st.lights[size_t(k)];
    L = st.lights[0];
    L.enabled = true;
    const double m = std::pow(10.0, exps[k]);
    L.position = positional ? dvec4(0.6 * m, 0, 0.8 * m - 1, 1) : dvec4(0.6 * m, 0, 0.8 * m, 0);
    L.ambient = {0, 0, 0, 1};  // ambient terms would not see the magnitude
    b.c().per_light_axis.push_back(positional ? glm::length(dvec3(f32(L.position)) - dvec3(0, 0, -1))
                                              : glm::length(dvec3(f32(L.position))));
  }
  b.axis("|P|", AxisFrom::Given, true);
  b.focus(TermKind::Diffuse, 0);
  for (int k = 0; k < 12; ++k) {
    Placed p = b.at(-1.0);
    p.normal_eye = glm::normalize(dvec3(0.6 + 0.05 * k, 0.03 * k, 0.8));
    p.axis = k;
    p.label = "sample " + std::to_string(k);
    b.add(p);
  }
  return b.finish();
}

Case denormalComponents() {
  Builder b("denormal-components", "magnitudes",
            "Denormal components: normals (GL_NORMALIZE) and a directional light's position built from values below FLT_MIN",
            8, 2, 1e-3, 1e-3);
  LightingState& st = b.state();
  st.normalize = true;
  st.lights[0].position = {0, 0, 1, 0};
  st.lights[1] = st.lights[0];
  st.lights[1].position = {1e-40, 0, 1e-40, 0};
  st.lights[1].ambient = {0, 0, 0, 1};
  b.axis("smallest |component|", AxisFrom::Given, true);
  b.focus(TermKind::Diffuse, 0);
  const dvec3 ns[] = {{1e-40, 0, 1e-40}, {1e-40, 1e-40, 1e-40}, {3e-39, 0, 4e-39}, {0, 0, 1e-41}, {1e-40, 0, 1},
                      {0.6, 0, 0.8},     {1e-38, 0, 1e-38},     {2e-38, 0, 2e-38}, {1e-39, 0, 1e-39}, {0, 1e-45, 1e-45}};
  for (const dvec3& n : ns) {
    Placed p = b.at(-1.0);
    p.normal_eye = n;
    double m = kInf;
    for (int k = 0; k < 3; ++k)
      if (n[k] != 0) m = std::min(m, std::abs(f32(n[k])));
    p.axis = m;
    p.label = "n=(" + sci(n.x) + "," + sci(n.y) + "," + sci(n.z) + ")";
    b.add(p);
  }
  return b.finish();
}

// ---- attenuation -----------------------------------------------------------------------------

Case attenuationZero() {
  Builder b("attenuation-zero", "attenuation", "k0 = k1 = k2 = 0 (legal): the attenuation divides by zero everywhere", 8, 1, 0.1,
            0.1, 4.0, 0.75);
  LightingState& st = b.state();
  Light& L = st.lights[0];
  L.position = {0, 0, 1, 1};
  L.constant_attenuation = L.linear_attenuation = L.quadratic_attenuation = 0;
  b.axis("x", AxisFrom::Given, false);
  b.focus(TermKind::Diffuse, 0);
  for (int k = 0; k < 8; ++k) {
    Placed p = b.at(-1.0);
    p.axis = p.eye.x;
    p.label = "x=" + sci(p.eye.x);
    b.add(p);
  }
  Case c = b.finish();
  c.notes_text.push_back("1/(k0 + k1 d + k2 d^2) = 1/0: unspecified (GL 2.1 section 2.1.1), also for the light's ambient term");
  notReplayable(c, "the scene loader refuses k0 = k1 = k2 = 0 on a positional light (GL leaves the result undefined)");
  return c;
}

namespace {

/// One light's attenuation coefficients.
struct Coefficients {
  double k0, k1, k2;
};

/// An attenuation case of extreme coefficients: one light per entry of `lights`.
struct ExtremeAttenuation {
  const char* name;
  const char* description;
  std::vector<Coefficients> lights;
  const char* note;  // nullptr: none
};

const ExtremeAttenuation kExtremeAttenuations[] = {
    {"attenuation-tiny",
     "Tiny coefficients: k0 = 1e-30, k1 = 1e-30, k2 = 1e-30 (normal floats): attenuations up to 1e30",
     {{1e-30, 0, 0}, {0, 1e-30, 0}, {0, 0, 1e-30}},
     nullptr},
    {"attenuation-denormal",
     "Denormal coefficients: k0 = 1e-38 and 5e-39 (below FLT_MIN): attenuations of 1e38 and 2e38 (finite)",
     {{1e-38, 0, 0}, {5e-39, 0, 0}},
     "1e-38 and 5e-39 are denormal floats: an evaluator that flushes them divides by zero (Inf) "
     "where the truth is 1e38 or 2e38 (finite); in a term pass that Inf times the zeroed colour "
     "is NaN"},
    {"attenuation-huge",
     "Huge coefficients: k0 = 1e30, k2 = 1e30, k1 = 1e38, k0 = k1 = 3e38 (the sum overflows)",
     {{1e30, 0, 0}, {0, 0, 1e30}, {0, 1e38, 0}, {3e38, 3e38, 0}},
     "attenuations of 1e-30 ... 1e-39 scale the terms towards FLT_MIN: flushing them is within the floor"},
};

}  // namespace

/// Lights with tiny, denormal or huge coefficients (one per light; plotted per light):
/// row `which` of kExtremeAttenuations.
Case attenuationExtreme(int which) {
  const ExtremeAttenuation& row = kExtremeAttenuations[which];
  Builder b(row.name, "attenuation", row.description, 8, 1, 1e-3, 1e-3);
  LightingState& st = b.state();
  const std::vector<Coefficients>& ks = row.lights;
  for (size_t k = 0; k < ks.size(); ++k) {
    Light& L = st.lights[k];
    L = st.lights[0];
    L.enabled = true;
    L.position = {0.3 * double(k), 0.2, 0, 1};  // about 1 from the vertices
    L.ambient = {0, 0, 0, 1};
    L.specular = {0, 0, 0, 1};
    L.diffuse = {0.5, 0.25, 0.125, 1};
    L.constant_attenuation = ks[k].k0;
    L.linear_attenuation = ks[k].k1;
    L.quadratic_attenuation = ks[k].k2;
    b.c().per_light_axis.push_back(f32(std::max({ks[k].k0, ks[k].k1, ks[k].k2})));
  }
  b.axis("coefficient", AxisFrom::Given, true);
  b.focus(TermKind::Diffuse, 0);
  for (int k = 0; k < 8; ++k) {
    Placed p = b.at(-1.0);
    p.normal_eye = glm::normalize(dvec3(0.1 * k, 0.1, 1));
    p.axis = k;
    p.label = "sample " + std::to_string(k);
    b.add(p);
  }
  Case c = b.finish();
  if (row.note) c.notes_text.push_back(row.note);
  return c;
}

Case attenuationK2Overflow() {
  Builder b("attenuation-k2d2-overflow", "attenuation",
            "k2 = 1e-36 and vertices at d = 1e17 ... 1e22 from the light: k2 d^2 is moderate but d^2 overflows float above ~1.8e19",
            16, 1, 1e-33, 1e-33, 0.75, 0.75);
  LightingState& st = b.state();
  Light& L = st.lights[0];
  L.position = {0, 0, 0, 1};
  L.constant_attenuation = 1;
  L.quadratic_attenuation = 1e-36;
  b.axis("d", AxisFrom::Given, true);
  b.focus(TermKind::Diffuse, 0);
  const double ds[] = {1e17, 1e18, 3e18, 1e19, 1.5e19, 1.8e19, 1.9e19, 2e19, 3e19, 1e20, 1e21, 1e22};
  for (double d : ds) {
    Placed p = b.at(-d);
    p.axis = f32(d);
    p.label = "d=" + sci(d);
    b.add(p);
  }
  Case c = b.finish();
  c.notes_text.push_back("the truth is 1/(1 + 1e-36 d^2): 0.5 at 1e18, 1e-4 at 1e20; (k2 d) d stays finite, d^2 does not");
  return c;
}

}  // namespace glp::stability::hazards
