// The stability catalogue's shared machinery: float rounding of the inputs, the base
// state, and Builder::finish, which turns placed samples into a scene and a SampleSet.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <glm/gtc/matrix_transform.hpp>

#include "reference/lighting.hpp"
#include "tools/stability/catalogue_builder.hpp"

namespace glp::stability::hazards {

void roundToFloat(LightingState& s) {
  for (Light& L : s.lights) {
    L.ambient = f32(L.ambient);
    L.diffuse = f32(L.diffuse);
    L.specular = f32(L.specular);
    L.position = f32(L.position);
    L.spot_direction = f32(L.spot_direction);
    L.spot_exponent = f32(L.spot_exponent);
    L.spot_cutoff = f32(L.spot_cutoff);
    L.constant_attenuation = f32(L.constant_attenuation);
    L.linear_attenuation = f32(L.linear_attenuation);
    L.quadratic_attenuation = f32(L.quadratic_attenuation);
  }
  for (Material* m : {&s.front, &s.back}) {
    m->ambient = f32(m->ambient);
    m->diffuse = f32(m->diffuse);
    m->specular = f32(m->specular);
    m->emission = f32(m->emission);
    m->shininess = f32(m->shininess);
  }
  s.model.ambient = f32(s.model.ambient);
  s.eyeFromLight = f32(s.eyeFromLight);
}

LightingState baseState() {
  LightingState s = defaultLightingState();
  s.model.ambient = {0, 0, 0, 1};
  s.eyeFromLight = dmat4(1.0);
  Light& L = s.lights[0];
  L.enabled = true;
  L.ambient = {0.1, 0.1, 0.1, 1};
  L.diffuse = {0.7, 0.6, 0.5, 1};
  L.specular = {1.0, 0.9, 0.8, 1};
  L.position = {0, 0, 1, 0};
  s.front.ambient = {0.3, 0.3, 0.3, 1};
  s.front.diffuse = {0.8, 0.7, 0.6, 1};
  s.front.specular = {0.9, 0.9, 0.9, 1};
  s.front.emission = {0, 0, 0, 1};
  s.front.shininess = 8;
  s.back = s.front;
  return s;
}

std::string sci(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

Case Builder::finish() {
  roundToFloat(c_.scene.state);
  Scene& sc = c_.scene;
  sc.eyeFromObject = M_;
  double zmax = 0;
  for (const Placed& p : placed_)
    if (std::isfinite(p.eye.z)) zmax = std::max(zmax, std::abs(p.eye.z));
  const double zs = zmax > 0 ? 0.5 / zmax : 1.0;
  dmat4 P(0.0);
  P[0][0] = 2.0 / (w_ * sx_);
  P[3][0] = 2.0 * ax_ / w_ - 1.0;
  P[1][1] = 2.0 / (h_ * sy_);
  P[3][1] = 2.0 * ay_ / h_ - 1.0;
  P[2][2] = zs;
  P[3][3] = 1.0;
  sc.clipFromEye = f32(P);
  const dmat4 Minv = glm::inverse(M_);
  const bool invertible = std::isfinite(Minv[0][0]) && std::isfinite(Minv[3][2]) && glm::determinant(M_) != 0;
  const dmat3 MT = glm::transpose(dmat3(M_));

  SampleSet& s = c_.samples;
  s.width = w_;
  s.height = h_;
  s.resize(placed_.size());
  c_.notes.resize(placed_.size());
  auto toObject = [&](const dvec3& eye) -> dvec3 {
    if (invertible) return dvec3(Minv * dvec4(eye, 1.0));
    // Singular upper 3x3 (the z row only, by construction): keep x and y, solve nothing
    // for depth; object z = 0 (the eye depth then follows from x and y).
    return {eye.x / M_[0][0], eye.y / M_[1][1], 0.0};
  };
  for (size_t i = 0; i < placed_.size(); ++i) {
    const Placed& p = placed_[i];
    s.px[i] = p.px;
    s.py[i] = p.py;
    const dvec3 pos = toObject(p.eye);
    const double wxA = p.px + double(kSampleOffset), wyA = p.py + double(kCornerNear);
    const double wxB = p.px + double(kCornerNear), wyB = p.py + double(kSampleOffset);
    const dvec3 a = toObject({sx_ * (wxA - ax_), sy_ * (wyA - ay_), p.eye.z});
    const dvec3 b = toObject({sx_ * (wxB - ax_), sy_ * (wyB - ay_), p.eye.z});
    // n_eye ∝ (M⁻¹)ᵀ n_obj, so n_obj = Mᵀ n_eye gives the wanted eye direction.
    const dvec3 n = invertible ? MT * p.normal_eye : p.normal_eye;
    for (int k = 0; k < 3; ++k) {
      s.pos_obj[k][i] = float(pos[k]);
      s.tri_a_obj[k][i] = float(a[k]);
      s.tri_b_obj[k][i] = float(b[k]);
      s.nrm_obj[k][i] = float(n[k]);
    }
    for (int k = 0; k < 4; ++k) s.color[k][i] = float(p.color[k]);
    s.front_facing[i] = p.front ? 1 : 0;
    s.triangle[i] = uint32_t(i);
    s.bary[0][i] = 0;
    s.bary[1][i] = 0;
    s.bary[2][i] = 1;
    c_.notes[i].axis = p.axis;
    c_.notes[i].label = p.label;
    c_.notes[i].undefined = p.undefined;
    c_.notes[i].undefined_reason = p.why;
    c_.notes[i].reference_limited = p.reference_limited;
  }
  // Integer or 16.16 normals and colours: what GL receives (docs/vertex-inputs.md).
  applyAttribTypes(c_.scene.state.normal_type, c_.scene.state.color_type, s);
  // Axis values the reference knows best (computed from the float inputs, in double).
  if (from_ != AxisFrom::Given) {
    const auto ev = ref::evaluateSamples<double>(sc.state, sc.eyeFromObject, s, 1);
    const int l = ev.lights.empty() ? -1 : 0;
    const Light& L = sc.state.lights[size_t(ev.lights.empty() ? 0 : ev.lights[0])];
    const double cos_cut = ref::cosDegrees<double>(L.spot_cutoff);
    for (size_t i = 0; i < s.size(); ++i) {
      if (!std::isnan(c_.notes[i].axis) || l < 0) continue;
      switch (from_) {
        case AxisFrom::NdotH: c_.notes[i].axis = ev.n_dot_h[0][i]; break;
        case AxisFrom::NdotVP: c_.notes[i].axis = ev.n_dot_vp[0][i]; break;
        case AxisFrom::SpotMinusCutoff: c_.notes[i].axis = ev.spot_cos[0][i] - cos_cut; break;
        case AxisFrom::OneMinusSpotCos: c_.notes[i].axis = 1.0 - ev.spot_cos[0][i]; break;
        case AxisFrom::Given: break;
      }
    }
  }
  c_.scene_file = c_.replayable ? "scenes/stability/" + c_.name + ".json" : "";
  return std::move(c_);
}

void notReplayable(Case& c, const std::string& why) {
  c.replayable = false;
  c.not_replayable_reason = why;
  c.scene_file.clear();
}

dvec3 unitXZ(double deg) { return {std::cos(deg * kPi / 180), 0, std::sin(deg * kPi / 180)}; }

/// Normal (sqrt(1 − t²), 0, t): n·(0,0,1) = t exactly (t is a float).
dvec3 normalWithZ(double t) {
  const double tf = f32(t);
  return {std::sqrt(std::max(0.0, 1 - tf * tf)), 0, tf};
}

}  // namespace glp::stability::hazards
