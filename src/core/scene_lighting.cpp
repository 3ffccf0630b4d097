// Scene file: the GL lighting state (GL 2.1 §2.14.2 validation rules).
#include <cmath>
#include <optional>
#include "core/scene_parts.hpp"

namespace glp::scene_detail {

namespace {

// The rules GL applies (glLight, glMaterial: GL 2.1 §2.14.2 and the error list of
// §2.5): a value outside them raises GL_INVALID_VALUE and leaves the state unchanged,
// so a scene holding one describes no GL state.
constexpr const char* kSpec = " (GL 2.1 §2.14.2: other values raise GL_INVALID_VALUE)";

double readExponent(const Reader& rd, const json& v, const std::string& ptr, const char* gl_name) {
  return rd.numberIn(v, ptr, 0, 128, std::string(gl_name) + " must be in [0,128]" + kSpec);
}

Light readLight(const Reader& rd, const json& j, const std::string& ptr, int index, bool eight_bit) {
  Light l = defaultLightingState().lights[size_t(index)];
  l.enabled = true;  // a listed light is on unless it says otherwise
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string& k = it.key();
    const std::string p = child(ptr, k);
    const json& v = it.value();
    if (k == "index") continue;
    if (k == "enabled") l.enabled = rd.boolean(v, p);
    else if (k == "ambient") l.ambient = rd.color(v, p, eight_bit);
    else if (k == "diffuse") l.diffuse = rd.color(v, p, eight_bit);
    else if (k == "specular") l.specular = rd.color(v, p, eight_bit);
    else if (k == "position") l.position = rd.vec4(v, p);
    else if (k == "spot_direction") l.spot_direction = rd.vec3(v, p);
    else if (k == "spot_exponent") l.spot_exponent = readExponent(rd, v, p, "GL_SPOT_EXPONENT");
    else if (k == "spot_cutoff") {
      l.spot_cutoff = rd.number(v, p);
      if (!((l.spot_cutoff >= 0 && l.spot_cutoff <= 90) || l.spot_cutoff == 180))
        rd.fail(p, "GL_SPOT_CUTOFF must be in [0,90] or be 180" + std::string(kSpec) + " (got " +
                       formatFloat(l.spot_cutoff) + ")");
    } else {
      double* att = k == "constant_attenuation"    ? &l.constant_attenuation
                    : k == "linear_attenuation"    ? &l.linear_attenuation
                    : k == "quadratic_attenuation" ? &l.quadratic_attenuation
                                                   : nullptr;
      if (att == nullptr) continue;  // refused by checkKeys
      std::string gl = "GL_" + k;
      for (char& c : gl) c = char(std::toupper(static_cast<unsigned char>(c)));
      *att = rd.numberIn(v, p, 0, HUGE_VAL, gl + " must be >= 0" + kSpec);
    }
  }
  // GL accepts these, but its result is undefined (a division by zero, §2.1.1), so
  // no two evaluators could be compared on them.
  if (!l.enabled) return l;
  if (l.position == glm::dvec4(0))
    rd.fail(child(ptr, "position"), "position (0,0,0,0) is neither a point (w != 0) nor a direction (w = 0 "
                                    "needs a non-zero x, y, z): the light vector is undefined");
  if (l.spot_cutoff != 180 && l.spot_direction == glm::dvec3(0))
    rd.fail(child(ptr, "spot_direction"), "spot_direction (0,0,0) has no direction: with GL_SPOT_CUTOFF " +
                                              formatFloat(l.spot_cutoff) + " the spot factor is undefined");
  if (l.position.w != 0 && l.constant_attenuation == 0 && l.linear_attenuation == 0 && l.quadratic_attenuation == 0)
    rd.fail(child(ptr, "constant_attenuation"),
            "all three attenuation factors are 0: a positional light's attenuation 1/(k0 + k1 d + k2 d^2) "
            "divides by zero");
  return l;
}

void readMaterial(const Reader& rd, const json& j, const std::string& ptr, bool eight_bit, Material& m) {
  rd.expectObject(j, ptr);
  rd.checkKeys(j, ptr, {"ambient", "diffuse", "specular", "emission", "shininess"});
  if (const json* v = field(j, "ambient")) m.ambient = rd.color(*v, child(ptr, "ambient"), eight_bit);
  if (const json* v = field(j, "diffuse")) m.diffuse = rd.color(*v, child(ptr, "diffuse"), eight_bit);
  if (const json* v = field(j, "specular")) m.specular = rd.color(*v, child(ptr, "specular"), eight_bit);
  if (const json* v = field(j, "emission")) m.emission = rd.color(*v, child(ptr, "emission"), eight_bit);
  if (const json* v = field(j, "shininess")) m.shininess = readExponent(rd, *v, child(ptr, "shininess"), "GL_SHININESS");
}

void readLights(const Reader& rd, const json& root, bool eight_bit, LightingState& s) {
  const json* lights = field(root, "lights");
  if (lights == nullptr) return;
  if (!lights->is_array()) rd.fail("/lights", "expected an array of light objects, got " + typeName(*lights));
  if (lights->size() > size_t(kMaxLights))
    rd.fail("/lights", "at most 8 lights: GL_MAX_LIGHTS is 8 (GL_LIGHT0 to GL_LIGHT7), got " +
                           std::to_string(lights->size()));
  std::array<std::optional<size_t>, kMaxLights> given_at{};
  for (size_t i = 0; i < lights->size(); ++i) {
    const json& j = (*lights)[i];
    const std::string p = child("/lights", i);
    rd.expectObject(j, p);
    rd.checkKeys(j, p, {"index", "enabled", "ambient", "diffuse", "specular", "position", "spot_direction",
                        "spot_exponent", "spot_cutoff", "constant_attenuation", "linear_attenuation",
                        "quadratic_attenuation"});
    int index = int(i);
    if (const json* v = field(j, "index")) {
      if (!v->is_number_integer()) rd.fail(child(p, "index"), "expected an integer light index, got " + typeName(*v));
      if (v->is_number_unsigned() ? v->get<unsigned long long>() >= unsigned(kMaxLights) : v->get<long long>() < 0)
        rd.fail(child(p, "index"), "light index must be in [0,7]: GL_LIGHT0 to GL_LIGHT7 (GL_MAX_LIGHTS is 8) (got " +
                                       v->dump() + ")");
      index = int(v->get<long long>());
    }
    if (given_at[size_t(index)])
      rd.fail(child(p, "index"), "light " + std::to_string(index) + " is already given at /lights/" +
                                     std::to_string(*given_at[size_t(index)]));
    given_at[size_t(index)] = i;
    s.lights[size_t(index)] = readLight(rd, j, p, index, eight_bit);
  }
}

}  // namespace

LightingState readLighting(const Reader& rd, const json& root, bool eight_bit,
                           const glm::dmat4& eyeFromWorld, const glm::dmat4& worldFromObject) {
  LightingState s = defaultLightingState();
  readLights(rd, root, eight_bit, s);

  // Which modelview was current when glLight(GL_POSITION / GL_SPOT_DIRECTION) ran.
  const json* space = field(root, "light_space");
  const json* lmv = field(root, "light_modelview");
  if (space != nullptr && lmv != nullptr)
    rd.fail("/light_modelview", "give either 'light_space' or 'light_modelview', not both");
  s.eyeFromLight = eyeFromWorld;
  if (space != nullptr) {
    const std::string sp = rd.choice(*space, "/light_space", {"world", "eye", "object"});
    if (sp == "eye") s.eyeFromLight = glm::dmat4(1.0);
    if (sp == "object") s.eyeFromLight = eyeFromWorld * worldFromObject;
  }
  if (lmv != nullptr) s.eyeFromLight = rd.mat4(*lmv, "/light_modelview");
  s.eyeFromLight = toFloat(s.eyeFromLight);

  if (const json* v = field(root, "material")) {
    readMaterial(rd, *v, "/material", eight_bit, s.front);
    s.back = s.front;
  }
  if (const json* v = field(root, "front_material")) readMaterial(rd, *v, "/front_material", eight_bit, s.front);
  if (const json* v = field(root, "back_material")) readMaterial(rd, *v, "/back_material", eight_bit, s.back);

  if (const json* lm = field(root, "light_model")) {
    rd.expectObject(*lm, "/light_model");
    rd.checkKeys(*lm, "/light_model", {"ambient", "local_viewer", "two_side", "separate_specular"});
    if (const json* v = field(*lm, "ambient")) s.model.ambient = rd.color(*v, "/light_model/ambient", eight_bit);
    if (const json* v = field(*lm, "local_viewer")) s.model.local_viewer = rd.boolean(*v, "/light_model/local_viewer");
    if (const json* v = field(*lm, "two_side")) s.model.two_side = rd.boolean(*v, "/light_model/two_side");
    if (const json* v = field(*lm, "separate_specular"))
      s.model.separate_specular = rd.boolean(*v, "/light_model/separate_specular");
  }

  if (const json* cm = field(root, "color_material")) {
    rd.expectObject(*cm, "/color_material");
    rd.checkKeys(*cm, "/color_material", {"enabled", "face", "mode"});
    s.color_material.enabled = true;  // giving the object turns it on unless it says otherwise
    if (const json* v = field(*cm, "enabled")) s.color_material.enabled = rd.boolean(*v, "/color_material/enabled");
    if (const json* v = field(*cm, "face")) {
      const std::string f = rd.choice(*v, "/color_material/face", {"front", "back", "front_and_back"});
      s.color_material.face = f == "front" ? Face::Front : f == "back" ? Face::Back : Face::FrontAndBack;
    }
    if (const json* v = field(*cm, "mode")) {
      const std::string m = rd.choice(*v, "/color_material/mode",
                                      {"ambient", "diffuse", "specular", "emission", "ambient_and_diffuse"});
      s.color_material.mode = m == "ambient"    ? ColorMaterialMode::Ambient
                              : m == "diffuse"  ? ColorMaterialMode::Diffuse
                              : m == "specular" ? ColorMaterialMode::Specular
                              : m == "emission" ? ColorMaterialMode::Emission
                                                : ColorMaterialMode::AmbientAndDiffuse;
    }
  }

  if (const json* v = field(root, "normalize")) s.normalize = rd.boolean(*v, "/normalize");
  if (const json* v = field(root, "rescale_normal")) s.rescale_normal = rd.boolean(*v, "/rescale_normal");
  if (const json* v = field(root, "clamp_color")) s.clamp_color = rd.boolean(*v, "/clamp_color");
  if (const json* v = field(root, "specular_model"))
    s.specular_model = rd.choice(*v, "/specular_model", {"blinn", "phong"}) == "phong" ? SpecularModel::Phong
                                                                                       : SpecularModel::Blinn;
  return s;
}

}  // namespace glp::scene_detail
