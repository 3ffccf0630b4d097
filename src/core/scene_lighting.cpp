// Scene file: the GL lighting state (GL 2.1 §2.14.2 validation rules).
#include <cmath>
#include <optional>
#include "core/scene_fields.hpp"
#include "core/scene_parts.hpp"

namespace glp::scene_detail {

namespace {

// The rules GL applies (glLight, glMaterial: GL 2.1 §2.14.2 and the error list of
// §2.5): a value outside them raises GL_INVALID_VALUE and leaves the state unchanged,
// so a scene holding one describes no GL state.
constexpr const char* kSpec = " (GL 2.1 §2.14.2: other values raise GL_INVALID_VALUE)";

/// One field of the table (core/scene_fields.hpp), read and validated at `ptr`.
FieldValue readField(const Reader& rd, const SceneField& f, const json& v, const std::string& ptr, bool eight_bit) {
  switch (f.type) {
    case FieldType::Boolean: return rd.boolean(v, ptr);
    case FieldType::Color: return rd.color(v, ptr, eight_bit);
    case FieldType::Vec3: return rd.vec3(v, ptr);
    case FieldType::Vec4: return rd.vec4(v, ptr);
    case FieldType::Choice: return rd.choice(v, ptr, f.choices);
    case FieldType::Number: {
      const double x = rd.number(v, ptr);
      if (f.valid && !f.valid(x)) rd.fail(ptr, std::string(f.rule) + kSpec + " (got " + formatFloat(x) + ")");
      return x;
    }
  }
  rd.fail(ptr, "unknown field type");
}

/// The keys of a group's object, for checkKeys (and its nearest-name suggestions).
std::vector<std::string_view> keysOf(FieldGroup g, std::initializer_list<std::string_view> more = {}) {
  std::vector<std::string_view> keys(more);
  for (const SceneField* f : fieldsOf(g)) keys.push_back(f->key);
  return keys;
}

/// The fields of group `g` that object `obj` (at `ptr`) gives, in table order, set in
/// `scene` for `index` (the light, or the material face).
void readGroup(const Reader& rd, const json& obj, const std::string& ptr, FieldGroup g, bool eight_bit, Scene& scene,
               int index) {
  for (const SceneField* f : fieldsOf(g))
    if (const json* v = field(obj, std::string(f->key).c_str()))
      f->set(scene, index, readField(rd, *f, *v, child(ptr, f->key), eight_bit));
}

Light readLight(const Reader& rd, const json& j, const std::string& ptr, int index, bool eight_bit) {
  Scene scratch;  // the light's fields are set in a scene model, then taken out
  scratch.state.lights[size_t(index)] = defaultLightingState().lights[size_t(index)];
  scratch.state.lights[size_t(index)].enabled = true;  // a listed light is on unless it says otherwise
  // In the object's key order (the first mistake in it is the one reported).
  for (auto it = j.begin(); it != j.end(); ++it) {
    const SceneField* f = findField(FieldGroup::Light, it.key());
    if (f != nullptr) f->set(scratch, index, readField(rd, *f, it.value(), child(ptr, it.key()), eight_bit));
  }
  const Light& l = scratch.state.lights[size_t(index)];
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

/// A material object: both faces (face -1, "material") or one (0 front, 1 back).
void readMaterial(const Reader& rd, const json& j, const std::string& ptr, bool eight_bit, Scene& scene, int face) {
  rd.expectObject(j, ptr);
  rd.checkKeys(j, ptr, keysOf(FieldGroup::Material));
  readGroup(rd, j, ptr, FieldGroup::Material, eight_bit, scene, face < 0 ? 0 : face);
  if (face < 0) scene.state.back = scene.state.front;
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
    rd.checkKeys(j, p, keysOf(FieldGroup::Light, {"index"}));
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

void readLighting(const Reader& rd, const json& root, bool eight_bit, const glm::dmat4& eyeFromWorld,
                  const glm::dmat4& worldFromObject, Scene& scene) {
  LightingState& s = scene.state;
  s = defaultLightingState();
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

  if (const json* v = field(root, "material")) readMaterial(rd, *v, "/material", eight_bit, scene, -1);
  if (const json* v = field(root, "front_material")) readMaterial(rd, *v, "/front_material", eight_bit, scene, 0);
  if (const json* v = field(root, "back_material")) readMaterial(rd, *v, "/back_material", eight_bit, scene, 1);

  if (const json* lm = field(root, "light_model")) {
    rd.expectObject(*lm, "/light_model");
    rd.checkKeys(*lm, "/light_model", keysOf(FieldGroup::LightModel));
    readGroup(rd, *lm, "/light_model", FieldGroup::LightModel, eight_bit, scene, 0);
  }
  if (const json* cm = field(root, "color_material")) {
    rd.expectObject(*cm, "/color_material");
    rd.checkKeys(*cm, "/color_material", keysOf(FieldGroup::ColorMaterial));
    s.color_material.enabled = true;  // giving the object turns it on unless it says otherwise
    readGroup(rd, *cm, "/color_material", FieldGroup::ColorMaterial, eight_bit, scene, 0);
  }
  // The scene object's own switches (normalize, ..., front_face, normal_type, sample_at).
  readGroup(rd, root, "", FieldGroup::TopLevel, eight_bit, scene, 0);
}

}  // namespace glp::scene_detail
