// Uniform values of a generated GLSL lighting program, per pass.
#include <cmath>
#include <map>
#include <stdexcept>

#include "glsl/glsl_generator.hpp"
#include "reference/lighting.hpp"
#include "reference/terms.hpp"

namespace glp {

std::string glslBugName(GlslBug bug) {
  switch (bug) {
    case GlslBug::None: return "none";
    case GlslBug::SpecularWithoutFacingTest: return "specular-without-facing-test";
    case GlslBug::AttenuationOffAmbient: return "attenuation-off-ambient";
    case GlslBug::SpotIgnoredOnDirectional: return "spot-ignored-on-directional";
    case GlslBug::BackFaceFrontNormal: return "back-face-front-normal";
    case GlslBug::RescaleAsNormalize: return "rescale-as-normalize";
    case GlslBug::HalfVectorWrongViewer: return "half-vector-wrong-viewer";
    case GlslBug::UnguardedPow: return "unguarded-pow";
    case GlslBug::DiffuseHalfPercentHigh: return "diffuse-half-percent-high";
  }
  return "?";
}

glm::vec4 lightPositionEye(const Light& light, const dmat4& eyeFromLight) {
  // glLightfv(GL_POSITION) multiplies by the current modelview in float.
  return glm::mat4(eyeFromLight) * glm::vec4(light.position);
}

glm::vec3 spotDirectionEye(const Light& light, const dmat4& eyeFromLight) {
  // The upper 3x3 (not its inverse transpose), in float; normalized once, in float,
  // as ŝ_d is a unit vector in §2.14.1.
  const glm::vec3 d = glm::mat3(glm::mat4(eyeFromLight)) * glm::vec3(light.spot_direction);
  return d / std::sqrt(glm::dot(d, d));
}

namespace {

using Type = GlslUniform::Type;

bool isZero3(const dvec4& c) { return c.r == 0.0 && c.g == 0.0 && c.b == 0.0; }
using Values = std::map<std::string, std::pair<Type, std::vector<float>>>;

std::vector<float> f3(const dvec4& c) { return {float(c.x), float(c.y), float(c.z)}; }
std::vector<float> f3(const glm::vec3& c) { return {c.x, c.y, c.z}; }
std::vector<float> f4(const glm::vec4& c) { return {c.x, c.y, c.z, c.w}; }
template <int N> std::vector<float> fm(const glm::mat<N, N, float>& m) {
  std::vector<float> v;
  for (int c = 0; c < N; ++c)
    for (int r = 0; r < N; ++r) v.push_back(m[c][r]);  // column-major, as GL takes it
  return v;
}

void addFace(Values& v, const std::string& face, const Material& m) {
  const std::string u = "u_" + face + "_";
  v[u + "ambient"] = {Type::Vec3, f3(m.ambient)};
  v[u + "diffuse"] = {Type::Vec4, f4(glm::vec4(m.diffuse))};
  v[u + "specular"] = {Type::Vec3, f3(m.specular)};
  v[u + "emission"] = {Type::Vec3, f3(m.emission)};
  v[u + "shininess"] = {Type::Float, {float(m.shininess)}};
}

/// Every uniform any generated program may declare, for `s`.
Values allValues(const LightingState& s, const dmat4& eyeFromObject, const dmat4& clipFromEye, bool clamp) {
  Values v;
  v["u_clipFromObject"] = {Type::Mat4, fm<4>(glm::mat4(clipFromEye * eyeFromObject))};
  v["u_eyeFromObject"] = {Type::Mat4, fm<4>(glm::mat4(eyeFromObject))};
  // The normal matrix: inverse of the upper 3x3 in double (as the reference), then float.
  v["u_eyeFromObjectInv"] = {Type::Mat3, fm<3>(glm::mat3(glm::inverse(dmat3(eyeFromObject))))};
  v["u_clamp"] = {Type::Bool, {clamp ? 1.0f : 0.0f}};
  v["u_scene_ambient"] = {Type::Vec3, f3(s.model.ambient)};
  addFace(v, "front", s.front);
  addFace(v, "back", s.back);
  // The uber-shader variant's switches (GlslOptions::uber).
  auto flag = [](bool b) { return std::pair<Type, std::vector<float>>{Type::Bool, {b ? 1.0f : 0.0f}}; };
  v["u_rescale"] = flag(s.rescale_normal);
  v["u_normalize"] = flag(s.normalize);
  v["u_two_side"] = flag(s.model.two_side);
  v["u_local_viewer"] = flag(s.model.local_viewer);
  v["u_phong"] = flag(s.specular_model == SpecularModel::Phong);
  v["u_separate_specular"] = flag(s.model.separate_specular);
  for (bool front : {true, false}) {
    const std::string u = front ? "u_front_" : "u_back_";
    v[u + "track_ambient"] = flag(tracksColor(s, front, ColorMaterialMode::Ambient));
    v[u + "track_diffuse"] = flag(tracksColor(s, front, ColorMaterialMode::Diffuse));
    v[u + "track_specular"] = flag(tracksColor(s, front, ColorMaterialMode::Specular));
    v[u + "track_emission"] = flag(tracksColor(s, front, ColorMaterialMode::Emission));
  }
  for (int i = 0; i < kMaxLights; ++i) {
    const Light& L = s.lights[i];
    const std::string u = "u_light" + std::to_string(i) + "_";
    v[u + "position"] = {Type::Vec4, f4(lightPositionEye(L, s.eyeFromLight))};
    v[u + "spot_direction"] = {Type::Vec3, f3(spotDirectionEye(L, s.eyeFromLight))};
    // cos of the float cutoff in double (exact at 0, 60, 90: ref::cosDegrees), then float.
    v[u + "cos_cutoff"] = {Type::Float, {float(ref::cosDegrees<double>(double(float(L.spot_cutoff))))}};
    v[u + "spot_exponent"] = {Type::Float, {float(L.spot_exponent)}};
    v[u + "k"] = {Type::Vec3, {float(L.constant_attenuation), float(L.linear_attenuation),
                               float(L.quadratic_attenuation)}};
    v[u + "ambient"] = {Type::Vec3, f3(L.ambient)};
    v[u + "diffuse"] = {Type::Vec3, f3(L.diffuse)};
    v[u + "specular"] = {Type::Vec3, f3(L.specular)};
    v[u + "cutoff180"] = flag(L.spot_cutoff == 180.0);
  }
  // The uber-shader's light slots (GlslOptions::uber): the lights this pass needs,
  // packed. A light is left out when disabled, or when its colours are all zero in this
  // pass (every other light of a term pass): its terms are 0 * factor = 0 then, except
  // where a factor exceeds FLT_MAX (0 * Inf), and such samples are ambiguous
  // (kFloatRange, src/judge/tolerance.hpp), where any value is accepted. Unused slots
  // repeat slot 0's values (never read).
  int slot = 0;
  const auto fill = [&](int s_index, int light) {
    const std::string from = "u_light" + std::to_string(light) + "_";
    const std::string to = "u_L[" + std::to_string(s_index) + "].";
    for (const char* m : {"position", "spot_direction", "cutoff180", "cos_cutoff", "spot_exponent", "k", "ambient",
                          "diffuse", "specular"})
      v[to + m] = v.at(from + m);
  };
  for (int i = 0; i < kMaxLights; ++i) {
    const Light& L = s.lights[i];
    if (!L.enabled || (isZero3(L.ambient) && isZero3(L.diffuse) && isZero3(L.specular))) continue;
    fill(slot++, i);
  }
  v["u_nlights"] = {Type::Int, {float(slot)}};
  for (int k = slot; k < kMaxLights; ++k) fill(k, 0);
  return v;
}

}  // namespace

std::vector<GlslUniformValue> glslUniformValues(const GlslProgramSource& program,
                                                const LightingState& pass_state,
                                                const dmat4& eyeFromObject,
                                                const dmat4& clipFromEye, bool clamp) {
  const Values all = allValues(pass_state, eyeFromObject, clipFromEye, clamp);
  std::vector<GlslUniformValue> out;
  for (const GlslUniform& u : program.uniforms) {
    const auto it = all.find(u.name);
    if (it == all.end()) throw std::logic_error("glslUniformValues: no value for " + u.name);
    out.push_back({u.name, it->second.first, it->second.second});
  }
  return out;
}

}  // namespace glp
