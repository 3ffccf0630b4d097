// Implementation of reference/lighting.hpp (templates).
#pragma once

namespace glp::ref {

namespace detail {
template <class T> bool nonZero(const vec3<T>& c) {
  return c.x != T(0) || c.y != T(0) || c.z != T(0);
}
template <class T> vec3<T> rgb(const dvec4& c) { return vec3<T>(T(c.x), T(c.y), T(c.z)); }
template <class T> vec4<T> v4(const dvec4& c) { return vec4<T>(T(c.x), T(c.y), T(c.z), T(c.w)); }

template <class T> FaceMaterial<T> resolveFace(const LightingState& s, const Material& m, bool front) {
  FaceMaterial<T> f;
  f.ambient = v4<T>(m.ambient);
  f.diffuse = v4<T>(m.diffuse);
  f.specular = v4<T>(m.specular);
  f.emission = v4<T>(m.emission);
  f.shininess = T(m.shininess);
  const bool on = s.color_material.enabled &&
                  (front ? faceHasFront(s.color_material.face) : faceHasBack(s.color_material.face));
  if (on) {
    const ColorMaterialMode mode = s.color_material.mode;
    f.track_ambient = mode == ColorMaterialMode::Ambient || mode == ColorMaterialMode::AmbientAndDiffuse;
    f.track_diffuse = mode == ColorMaterialMode::Diffuse || mode == ColorMaterialMode::AmbientAndDiffuse;
    f.track_specular = mode == ColorMaterialMode::Specular;
    f.track_emission = mode == ColorMaterialMode::Emission;
  }
  return f;
}
}  // namespace detail

template <class T> Plan<T> makePlan(const LightingState& s, const dmat4& eyeFromObject) {
  using detail::nonZero;
  using detail::rgb;
  Plan<T> p;
  p.eyeFromObject = mat4<T>(eyeFromObject);
  p.eyeFromObjectInv = glm::inverse(mat3<T>(p.eyeFromObject));
  p.normalize = s.normalize;
  p.rescale = s.rescale_normal;
  p.local_viewer = s.model.local_viewer;
  p.two_side = s.model.two_side;
  p.separate_specular = s.model.separate_specular;
  p.phong = s.specular_model == SpecularModel::Phong;
  p.clamp = s.clamp_color;
  p.scene_ambient = rgb<T>(s.model.ambient);
  p.front = detail::resolveFace<T>(s, s.front, true);
  p.back = detail::resolveFace<T>(s, s.back, false);

  // A property "may be non-zero" on a face the state can use: tracked by colour
  // material (the vertex colour decides), or a non-zero material colour.
  auto anyFace = [&](auto pick) {
    bool r = pick(p.front);
    if (p.two_side) r = r || pick(p.back);
    return r;
  };
  const bool mat_emission = anyFace([](const FaceMaterial<T>& f) { return f.track_emission || nonZero(vec3<T>(f.emission)); });
  const bool mat_ambient = anyFace([](const FaceMaterial<T>& f) { return f.track_ambient || nonZero(vec3<T>(f.ambient)); });
  const bool mat_diffuse = anyFace([](const FaceMaterial<T>& f) { return f.track_diffuse || nonZero(vec3<T>(f.diffuse)); });
  const bool mat_specular = anyFace([](const FaceMaterial<T>& f) { return f.track_specular || nonZero(vec3<T>(f.specular)); });
  p.has_emission = mat_emission;
  p.has_scene_ambient = mat_ambient && nonZero(p.scene_ambient);

  const mat4<T> eyeFromLight(s.eyeFromLight);
  for (int i = 0; i < kMaxLights; ++i) {
    const Light& L = s.lights[i];
    if (!L.enabled) continue;
    LightPlan<T> lp;
    lp.index = i;
    lp.position_eye = eyeFromLight * detail::v4<T>(L.position);
    // ŝ_d: the upper 3x3 of the modelview (not its inverse transpose), then normalized.
    lp.spot_dir_eye = normalizeVec(mat3<T>(eyeFromLight) *
                                   vec3<T>(T(L.spot_direction.x), T(L.spot_direction.y), T(L.spot_direction.z)));
    lp.cutoff180 = L.spot_cutoff == 180.0;
    lp.cos_cutoff = cosDegrees<T>(L.spot_cutoff);
    lp.positional = lp.position_eye.w != T(0);
    lp.k0 = T(L.constant_attenuation);
    lp.k1 = T(L.linear_attenuation);
    lp.k2 = T(L.quadratic_attenuation);
    lp.spot_exponent = T(L.spot_exponent);
    lp.ambient = rgb<T>(L.ambient);
    lp.diffuse = rgb<T>(L.diffuse);
    lp.specular = rgb<T>(L.specular);
    lp.has_ambient = mat_ambient && nonZero(lp.ambient);
    lp.has_diffuse = mat_diffuse && nonZero(lp.diffuse);
    lp.has_specular = mat_specular && nonZero(lp.specular);
    if (lp.has_ambient || lp.has_diffuse || lp.has_specular) p.lights.push_back(lp);
  }
  return p;
}

namespace detail {
/// The value of a clamp to [0, 1] on the branch `side` forces (Forced's clamp fields).
template <class T> T clampBranch(T v, int side) {
  return side == 0 ? T(1) : side == 1 ? T(0) : side == 2 ? v : std::clamp(v, T(0), T(1));
}
}  // namespace detail

template <class T>
Lit<T> evaluate(const Plan<T>& plan, const vec3<T>& pos_obj, const vec3<T>& nrm_obj,
                const vec4<T>& color, bool front_facing, const Forced& force) {
  Lit<T> r;
  const vec4<T> v = plan.eyeFromObject * vec4<T>(pos_obj, T(1));
  r.position_eye = vec3<T>(v) / v.w;
  vec3<T> n = eyeNormal(plan.eyeFromObjectInv, nrm_obj, plan.rescale, plan.normalize);
  // Two-sided lighting: back faces use the back material and −n (§2.14.1).
  r.back = plan.two_side && !front_facing;
  if (force.flip_face == 1) r.back = !r.back;
  if (r.back) n = -n;
  r.normal_eye = n;
  const FaceMaterial<T>& m = r.back ? plan.back : plan.front;
  const vec3<T> a_cm = m.track_ambient ? vec3<T>(color) : vec3<T>(m.ambient);
  const vec3<T> d_cm = m.track_diffuse ? vec3<T>(color) : vec3<T>(m.diffuse);
  const vec3<T> s_cm = m.track_specular ? vec3<T>(color) : vec3<T>(m.specular);
  const vec3<T> e_cm = m.track_emission ? vec3<T>(color) : vec3<T>(m.emission);
  const T alpha = m.track_diffuse ? color.w : m.diffuse.w;  // lit alpha = d_cm's alpha

  r.emission = plan.has_emission ? e_cm : vec3<T>(0);
  r.scene_ambient = plan.has_scene_ambient ? a_cm * plan.scene_ambient : vec3<T>(0);
  vec3<T> pri = r.emission + r.scene_ambient;
  vec3<T> sec(0);
  for (const LightPlan<T>& L : plan.lights) {
    LightEval<T>& e = r.light[L.index];
    const bool forced = L.index == force.light;
    e.vp = lightVector(L.position_eye, r.position_eye, &e.distance);
    e.attenuation = attenuationFactor(L.positional, L.k0, L.k1, L.k2, e.distance);
    const T minus_vp_dot_sd = glm::dot(-e.vp, L.spot_dir_eye);
    e.spot = spotFactor(minus_vp_dot_sd, L.cos_cutoff, L.spot_exponent, L.cutoff180);
    if (forced) {
      if (force.attenuation == 0) e.attenuation = T(1);
      if (force.attenuation == 1 && !L.positional) {
        const vec3<T> to_p = vec3<T>(L.position_eye) - r.position_eye;
        e.attenuation = attenuationFactor(true, L.k0, L.k1, L.k2, T(std::sqrt(glm::dot(to_p, to_p))));
      }
      if (force.spot == 0) e.spot = T(1);
      if (force.spot == 1)
        e.spot = spotFactor(minus_vp_dot_sd, L.cutoff180 ? T(-1) : L.cos_cutoff, L.spot_exponent, false);
      if (force.cone == 0) e.spot = std::pow(std::max(minus_vp_dot_sd, T(0)), L.spot_exponent);
      if (force.cone == 1) e.spot = T(0);
    }
    e.n_dot_vp = glm::dot(n, e.vp);
    if (plan.phong) {
      e.h = reflectVector(n, e.vp);
      const vec3<T> to_eye = plan.local_viewer ? normalizeVec(-r.position_eye) : vec3<T>(0, 0, 1);
      e.n_dot_h = glm::dot(e.h, to_eye);
    } else {
      e.h = halfVector(e.vp, r.position_eye, plan.local_viewer);
      e.n_dot_h = glm::dot(n, e.h);
    }
    e.f = e.n_dot_vp > T(0) ? T(1) : T(0);
    const T att_spot = e.attenuation * e.spot;
    T dif = std::max(e.n_dot_vp, T(0));
    if (forced && force.diffuse >= 0) dif = force.diffuse == 0 ? e.n_dot_vp : T(0);
    e.ambient = L.has_ambient ? att_spot * (a_cm * L.ambient) : vec3<T>(0);
    e.diffuse = L.has_diffuse ? att_spot * dif * (d_cm * L.diffuse) : vec3<T>(0);
    if (L.has_specular) {
      e.spec_factor = specularFactor(e.n_dot_vp, std::max(e.n_dot_h, T(0)), m.shininess);
      if (forced && (force.f >= 0 || force.base >= 0 || force.zero_power >= 0)) {
        if (force.f >= 0) e.f = T(force.f);
        T base = std::max(e.n_dot_h, T(0));
        if (force.base >= 0) base = force.base == 0 ? e.n_dot_h : T(0);
        e.spec_factor = e.f > T(0) ? std::pow(base, m.shininess) : T(0);
        if (force.zero_power >= 0 && e.f > T(0) && base == T(0)) e.spec_factor = T(force.zero_power);
      }
      e.specular = att_spot * e.spec_factor * (s_cm * L.specular);
    } else {
      e.specular = vec3<T>(0);
    }
    pri += e.ambient + e.diffuse;
    if (plan.separate_specular) sec += e.specular; else pri += e.specular;
  }
  r.primary = vec4<T>(pri, alpha);
  r.secondary = sec;
  if (plan.clamp && (force.clamp_primary >= 0 || force.clamp_secondary >= 0 || force.clamp_sum >= 0 ||
                     force.clamp_alpha >= 0)) {
    vec3<T> c;
    for (int ch = 0; ch < 3; ++ch) {
      const T s = detail::clampBranch(pri[ch], force.clamp_primary) + detail::clampBranch(sec[ch], force.clamp_secondary);
      c[ch] = force.clamp_sum == 0 ? T(1) : force.clamp_sum == 1 ? s : std::clamp(s, T(0), T(1));
    }
    r.color = vec4<T>(c, detail::clampBranch(alpha, force.clamp_alpha));
  } else if (plan.clamp) {
    const vec3<T> c = glm::clamp(glm::clamp(pri, T(0), T(1)) + glm::clamp(sec, T(0), T(1)), T(0), T(1));
    r.color = vec4<T>(c, std::clamp(alpha, T(0), T(1)));
  } else {
    r.color = vec4<T>(pri + sec, alpha);
  }
  return r;
}

}  // namespace glp::ref
