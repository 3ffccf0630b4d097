// The scene-field table (core/scene_fields.hpp). Each row is one field of the format;
// the GL rules of the number fields are GL 2.1 §2.14.2's (values outside them raise
// GL_INVALID_VALUE, so a scene holding one describes no GL state).
#include "core/scene_fields.hpp"

#include <cmath>
#include <cstring>
#include <stdexcept>

#include "core/scene_json.hpp"

namespace glp {
namespace {

using nlohmann::json;

// ---- accessors ----------------------------------------------------------------------------
// A field's storage is named once, by a captureless lambda `(auto& scene, int index) -> T&`;
// Access<R> turns it into the table's get and set.

FieldValue toValue(bool v) { return v; }
FieldValue toValue(double v) { return v; }
FieldValue toValue(const glm::dvec3& v) { return v; }
FieldValue toValue(const glm::dvec4& v) { return v; }
template <class T> void fromValue(T& slot, const FieldValue& v) { slot = std::get<T>(v); }

template <class R> struct Access {
  static FieldValue get(const Scene& s, int i) { return toValue(R{}(s, i)); }
  static void set(Scene& s, int i, const FieldValue& v) { fromValue(R{}(s, i), v); }
};

template <class R>
SceneField row(FieldGroup g, std::string_view key, FieldType t, std::string_view gl, std::string_view dflt,
               std::string_view valid, FieldWrite w, json simplest, R) {
  SceneField f{g, key, t, gl, dflt, valid, w, nullptr, "", {}, std::move(simplest), &Access<R>::get, &Access<R>::set};
  return f;
}

/// A number field with GL's rule.
template <class R>
SceneField number(FieldGroup g, std::string_view key, std::string_view gl, std::string_view dflt, std::string_view valid,
                  bool (*ok)(double), std::string_view rule, json simplest, R r) {
  SceneField f = row(g, key, FieldType::Number, gl, dflt, valid, FieldWrite::UnlessDefault, std::move(simplest), r);
  f.valid = ok;
  f.rule = rule;
  return f;
}

/// A choice field: its names and the functions that map them to the model and back.
SceneField choice(FieldGroup g, std::string_view key, std::string_view gl, std::string_view dflt, std::string_view valid,
                  FieldWrite w, std::vector<std::string_view> names, json simplest,
                  FieldValue (*get)(const Scene&, int), void (*set)(Scene&, int, const FieldValue&)) {
  SceneField f{g, key, FieldType::Choice, gl, dflt, valid, w, nullptr, "", std::move(names), std::move(simplest), get, set};
  return f;
}

Light& lightOf(Scene& s, int i) { return s.state.lights[size_t(i)]; }
const Light& lightOf(const Scene& s, int i) { return s.state.lights[size_t(i)]; }
Material& faceOf(Scene& s, int i) { return i == 0 ? s.state.front : s.state.back; }
const Material& faceOf(const Scene& s, int i) { return i == 0 ? s.state.front : s.state.back; }

bool exponentOk(double x) { return x >= 0 && x <= 128; }
bool cutoffOk(double x) { return (x >= 0 && x <= 90) || x == 180; }
bool attenuationOk(double x) { return x >= 0; }

const std::string& name(const FieldValue& v) { return std::get<std::string>(v); }

constexpr std::string_view kFaceNames[] = {"front", "back", "front_and_back"};
constexpr std::string_view kModeNames[] = {"emission", "ambient", "diffuse", "specular", "ambient_and_diffuse"};

AttribType attribNamed(const std::string& n) {
  for (AttribType t : {AttribType::Float, AttribType::Byte, AttribType::UnsignedByte, AttribType::Short,
                       AttribType::Int, AttribType::Fixed})
    if (attribTypeName(t) == n) return t;
  return AttribType::Float;
}

std::vector<SceneField> buildTable() {
  using G = FieldGroup;
  using T = FieldType;
  const FieldWrite always = FieldWrite::Always, unless = FieldWrite::UnlessDefault;
  const json none;  // no simpler value: the reducer leaves the field alone
  std::vector<SceneField> t;

  // ---- each light: glLightfv / glLightf (GL 2.1 table 2.10) ----
  t.push_back(row(G::Light, "enabled", T::Boolean, "`glEnable(GL_LIGHTi)`", "`true` for a listed light", "boolean",
                  always, none, [](auto& s, int i) -> auto& { return lightOf(s, i).enabled; }));
  t.push_back(row(G::Light, "ambient", T::Color, "`glLightfv(GL_LIGHTi, GL_AMBIENT, …)`", "", "a colour", unless,
                  none, [](auto& s, int i) -> auto& { return lightOf(s, i).ambient; }));
  t.push_back(row(G::Light, "diffuse", T::Color, "`glLightfv(…, GL_DIFFUSE, …)`",
                  "`GL_LIGHT0` (1, 1, 1, 1), the others (0, 0, 0, 1)", "a colour", unless,
                  none, [](auto& s, int i) -> auto& { return lightOf(s, i).diffuse; }));
  t.push_back(row(G::Light, "specular", T::Color, "`glLightfv(…, GL_SPECULAR, …)`", "as `diffuse`", "a colour", unless,
                  none, [](auto& s, int i) -> auto& { return lightOf(s, i).specular; }));
  t.push_back(row(G::Light, "position", T::Vec4, "`glLightfv(…, GL_POSITION, …)`", "",
                  "4 numbers: w = 0 directional, any other w positional (w outside {0, 1} allowed); not (0, 0, 0, 0)",
                  unless, none, [](auto& s, int i) -> auto& { return lightOf(s, i).position; }));
  t.push_back(row(G::Light, "spot_direction", T::Vec3, "`glLightfv(…, GL_SPOT_DIRECTION, …)`", "",
                  "3 numbers; not zero when the cutoff is not 180", unless, none,
                  [](auto& s, int i) -> auto& { return lightOf(s, i).spot_direction; }));
  t.push_back(number(G::Light, "spot_exponent", "`glLightf(…, GL_SPOT_EXPONENT, …)`", "", "[0, 128]", exponentOk,
                     "GL_SPOT_EXPONENT must be in [0,128]", none,
                     [](auto& s, int i) -> auto& { return lightOf(s, i).spot_exponent; }));
  t.push_back(number(G::Light, "spot_cutoff", "`glLightf(…, GL_SPOT_CUTOFF, …)`", "", "[0, 90] or exactly 180", cutoffOk,
                     "GL_SPOT_CUTOFF must be in [0,90] or be 180", none,
                     [](auto& s, int i) -> auto& { return lightOf(s, i).spot_cutoff; }));
  t.push_back(number(G::Light, "constant_attenuation", "`glLightf(…, GL_CONSTANT_ATTENUATION, …)`", "", "≥ 0",
                     attenuationOk, "GL_CONSTANT_ATTENUATION must be >= 0", none,
                     [](auto& s, int i) -> auto& { return lightOf(s, i).constant_attenuation; }));
  t.push_back(number(G::Light, "linear_attenuation", "`glLightf(…, GL_LINEAR_ATTENUATION, …)`", "", "≥ 0",
                     attenuationOk, "GL_LINEAR_ATTENUATION must be >= 0", none,
                     [](auto& s, int i) -> auto& { return lightOf(s, i).linear_attenuation; }));
  t.push_back(number(G::Light, "quadratic_attenuation", "`glLightf(…, GL_QUADRATIC_ATTENUATION, …)`", "",
                     "≥ 0; for a positional light not all three 0", attenuationOk,
                     "GL_QUADRATIC_ATTENUATION must be >= 0", none,
                     [](auto& s, int i) -> auto& { return lightOf(s, i).quadratic_attenuation; }));

  // ---- each face's material: glMaterialfv / glMaterialf ----
  t.push_back(row(G::Material, "ambient", T::Color, "`glMaterialfv(face, GL_AMBIENT, …)`", "", "a colour", unless, none,
                  [](auto& s, int i) -> auto& { return faceOf(s, i).ambient; }));
  t.push_back(row(G::Material, "diffuse", T::Color, "`glMaterialfv(face, GL_DIFFUSE, …)`", "",
                  "a colour; its alpha is the lit alpha", unless, none,
                  [](auto& s, int i) -> auto& { return faceOf(s, i).diffuse; }));
  t.push_back(row(G::Material, "specular", T::Color, "`glMaterialfv(face, GL_SPECULAR, …)`", "", "a colour", unless, none,
                  [](auto& s, int i) -> auto& { return faceOf(s, i).specular; }));
  t.push_back(row(G::Material, "emission", T::Color, "`glMaterialfv(face, GL_EMISSION, …)`", "", "a colour", unless, none,
                  [](auto& s, int i) -> auto& { return faceOf(s, i).emission; }));
  t.push_back(number(G::Material, "shininess", "`glMaterialf(face, GL_SHININESS, …)`", "", "[0, 128]", exponentOk,
                     "GL_SHININESS must be in [0,128]", none,
                     [](auto& s, int i) -> auto& { return faceOf(s, i).shininess; }));

  // ---- the light model: glLightModelfv / glLightModeli ----
  t.push_back(row(G::LightModel, "ambient", T::Color, "`glLightModelfv(GL_LIGHT_MODEL_AMBIENT, …)` (the scene ambient a_cs)",
                  "", "a colour", unless, none, [](auto& s, int) -> auto& { return s.state.model.ambient; }));
  t.push_back(row(G::LightModel, "two_side", T::Boolean, "`glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE)`", "",
                  "boolean", always, json::array({false}), [](auto& s, int) -> auto& { return s.state.model.two_side; }));
  t.push_back(row(G::LightModel, "local_viewer", T::Boolean, "`glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, GL_TRUE)`",
                  "`false` (viewer at infinity)", "boolean", always, json::array({false}),
                  [](auto& s, int) -> auto& { return s.state.model.local_viewer; }));
  t.push_back(row(G::LightModel, "separate_specular", T::Boolean,
                  "`glLightModeli(GL_LIGHT_MODEL_COLOR_CONTROL, GL_SEPARATE_SPECULAR_COLOR)`",
                  "`false` (`GL_SINGLE_COLOR`)", "boolean", always, json::array({false}),
                  [](auto& s, int) -> auto& { return s.state.model.separate_specular; }));

  // ---- colour material: glColorMaterial(face, mode) + glEnable(GL_COLOR_MATERIAL) ----
  t.push_back(row(G::ColorMaterial, "enabled", T::Boolean, "`glEnable(GL_COLOR_MATERIAL)`",
                  "`true` once the object is given", "boolean", always, json::array({false}),
                  [](auto& s, int) -> auto& { return s.state.color_material.enabled; }));
  t.push_back(choice(
      G::ColorMaterial, "face", "the `face` of `glColorMaterial`", "", "", always, {"front", "back", "front_and_back"}, none,
      [](const Scene& s, int) -> FieldValue { return std::string(kFaceNames[int(s.state.color_material.face)]); },
      [](Scene& s, int, const FieldValue& v) {
        s.state.color_material.face = name(v) == "front" ? Face::Front : name(v) == "back" ? Face::Back : Face::FrontAndBack;
      }));
  t.push_back(choice(
      G::ColorMaterial, "mode", "the `mode` of `glColorMaterial`", "", "", always,
      {"ambient", "diffuse", "specular", "emission", "ambient_and_diffuse"}, none,
      [](const Scene& s, int) -> FieldValue { return std::string(kModeNames[int(s.state.color_material.mode)]); },
      [](Scene& s, int, const FieldValue& v) {
        for (int m = 0; m < 5; ++m)
          if (kModeNames[m] == name(v)) s.state.color_material.mode = ColorMaterialMode(m);
      }));

  // ---- the scene object's switches ----
  t.push_back(row(G::TopLevel, "normalize", T::Boolean, "`glEnable(GL_NORMALIZE)`", "", "boolean", always, json::array({false}),
                  [](auto& s, int) -> auto& { return s.state.normalize; }));
  t.push_back(row(G::TopLevel, "rescale_normal", T::Boolean, "`glEnable(GL_RESCALE_NORMAL)`", "", "boolean", always,
                  json::array({false}), [](auto& s, int) -> auto& { return s.state.rescale_normal; }));
  t.push_back(row(G::TopLevel, "clamp_color", T::Boolean,
                  "`false`: `glClampColor(GL_CLAMP_VERTEX_COLOR / GL_CLAMP_FRAGMENT_COLOR / GL_CLAMP_READ_COLOR, "
                  "GL_FALSE)` (GL 3.0)",
                  "", "boolean", always, json::array({true}), [](auto& s, int) -> auto& { return s.state.clamp_color; }));
  t.push_back(choice(
      G::TopLevel, "specular_model", "none", "",
      "`blinn` (GL's n·ĥ) or `phong` (the article's R·V, which no fixed-function GL computes: those evaluators "
      "report `n/a`)",
      always, {"blinn", "phong"}, none,
      [](const Scene& s, int) -> FieldValue {
        return std::string(s.state.specular_model == SpecularModel::Phong ? "phong" : "blinn");
      },
      [](Scene& s, int, const FieldValue& v) {
        s.state.specular_model = name(v) == "phong" ? SpecularModel::Phong : SpecularModel::Blinn;
      }));
  t.push_back(choice(
      G::TopLevel, "front_face", "`glFrontFace`", "", "`ccw`, `cw` ([vertex-inputs.md](vertex-inputs.md))", unless,
      {"ccw", "cw"}, none,
      [](const Scene& s, int) -> FieldValue { return std::string(s.state.front_face_cw ? "cw" : "ccw"); },
      [](Scene& s, int, const FieldValue& v) { s.state.front_face_cw = name(v) == "cw"; }));
  t.push_back(choice(
      G::TopLevel, "normal_type", "the type of `glNormalPointer`", "",
      "`float`, `byte`, `short`, `int`, `fixed` ([vertex-inputs.md](vertex-inputs.md))", unless,
      {"float", "byte", "short", "int", "fixed"}, none,
      [](const Scene& s, int) -> FieldValue { return std::string(attribTypeName(s.state.normal_type)); },
      [](Scene& s, int, const FieldValue& v) { s.state.normal_type = attribNamed(name(v)); }));
  t.push_back(choice(
      G::TopLevel, "color_type", "the type of `glColorPointer`", "",
      "`float`, `byte`, `ubyte`, `short`, `int`, `fixed` ([vertex-inputs.md](vertex-inputs.md))", unless,
      {"float", "byte", "ubyte", "short", "int", "fixed"}, none,
      [](const Scene& s, int) -> FieldValue { return std::string(attribTypeName(s.state.color_type)); },
      [](Scene& s, int, const FieldValue& v) { s.state.color_type = attribNamed(name(v)); }));
  t.push_back(choice(
      G::TopLevel, "sample_at", "none: where each lighting sample lies in its pixel", "",
      "`offset` (+0.75 px), `center` ([vertex-inputs.md](vertex-inputs.md))", unless, {"offset", "center"}, none,
      [](const Scene& s, int) -> FieldValue { return std::string(s.sample_at_center ? "center" : "offset"); },
      [](Scene& s, int, const FieldValue& v) { s.sample_at_center = name(v) == "center"; }));
  return t;
}

std::string numberText(double x) { return scene_detail::formatFloat(x); }

std::string valueText(const FieldValue& v) {
  if (const bool* b = std::get_if<bool>(&v)) return *b ? "`true`" : "`false`";
  if (const double* d = std::get_if<double>(&v)) return numberText(*d);
  if (const glm::dvec3* a = std::get_if<glm::dvec3>(&v))
    return "(" + numberText(a->x) + ", " + numberText(a->y) + ", " + numberText(a->z) + ")";
  if (const glm::dvec4* a = std::get_if<glm::dvec4>(&v)) {
    // GL's 0.2 and 0.8 are kept in double: print them as the spec writes them.
    auto n = [](double x) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.6g", x);
      return std::string(buf);
    };
    return "(" + n(a->x) + ", " + n(a->y) + ", " + n(a->z) + ", " + n(a->w) + ")";
  }
  return "`" + name(v) + "`";
}

}  // namespace

const std::vector<SceneField>& sceneFields() {
  static const std::vector<SceneField> table = buildTable();
  return table;
}

std::vector<const SceneField*> fieldsOf(FieldGroup g) {
  std::vector<const SceneField*> out;
  for (const SceneField& f : sceneFields())
    if (f.group == g) out.push_back(&f);
  return out;
}

const SceneField* findField(FieldGroup g, std::string_view key) {
  for (const SceneField& f : sceneFields())
    if (f.group == g && f.key == key) return &f;
  return nullptr;
}

std::string fieldPointer(const SceneField& f) {
  const std::string key(f.key);
  switch (f.group) {
    case FieldGroup::TopLevel: return "/" + key;
    case FieldGroup::Light: return "/lights/*/" + key;
    case FieldGroup::Material: return "/material/" + key;
    case FieldGroup::LightModel: return "/light_model/" + key;
    case FieldGroup::ColorMaterial: return "/color_material/" + key;
  }
  return "/" + key;
}

json fieldJson(const SceneField&, const FieldValue& v) {
  if (const bool* b = std::get_if<bool>(&v)) return *b;
  if (const double* d = std::get_if<double>(&v)) return *d;
  if (const glm::dvec3* a = std::get_if<glm::dvec3>(&v)) return json::array({a->x, a->y, a->z});
  if (const glm::dvec4* a = std::get_if<glm::dvec4>(&v)) return json::array({a->x, a->y, a->z, a->w});
  return name(v);
}

bool sameFieldValue(const FieldValue& a, const FieldValue& b) {
  if (a.index() != b.index()) return false;
  auto bits = [](double x, double y) { return std::memcmp(&x, &y, sizeof x) == 0; };
  if (const bool* x = std::get_if<bool>(&a)) return *x == std::get<bool>(b);
  if (const double* x = std::get_if<double>(&a)) return bits(*x, std::get<double>(b));
  if (const glm::dvec3* x = std::get_if<glm::dvec3>(&a)) {
    const glm::dvec3& y = std::get<glm::dvec3>(b);
    return bits(x->x, y.x) && bits(x->y, y.y) && bits(x->z, y.z);
  }
  if (const glm::dvec4* x = std::get_if<glm::dvec4>(&a)) {
    const glm::dvec4& y = std::get<glm::dvec4>(b);
    return bits(x->x, y.x) && bits(x->y, y.y) && bits(x->z, y.z) && bits(x->w, y.w);
  }
  return name(a) == name(b);
}

const Scene& defaultFieldScene() {
  static const Scene s = [] {
    Scene d;
    d.state = defaultLightingState();
    return d;
  }();
  return s;
}

std::string fieldsMarkdown(FieldGroup g) {
  std::string out = "| field | GL call | default | valid values |\n|---|---|---|---|\n";
  for (const SceneField* f : fieldsOf(g)) {
    std::string dflt(f->default_text);
    if (dflt.empty()) dflt = valueText(f->get(defaultFieldScene(), 0));
    std::string valid(f->valid_text);
    if (valid.empty())
      for (std::string_view c : f->choices) valid += (valid.empty() ? "`" : ", `") + std::string(c) + "`";
    out += "| `" + std::string(f->key) + "` | " + std::string(f->gl_call) + " | " + dflt + " | " + valid + " |\n";
  }
  return out;
}

std::string_view groupName(FieldGroup g) {
  static constexpr std::string_view kGroups[] = {"top_level", "light", "material", "light_model", "color_material"};
  return kGroups[int(g)];
}

std::string withFieldTables(const std::string& doc) {
  static constexpr std::string_view kOpen = "<!-- fields:", kClose = "<!-- /fields -->";
  std::string out;
  size_t at = 0;
  for (;;) {
    const size_t open = doc.find(kOpen, at);
    if (open == std::string::npos) break;
    const size_t open_end = doc.find("-->", open);
    const size_t line_end = doc.find('\n', open);
    if (open_end == std::string::npos || line_end == std::string::npos || open_end > line_end)
      throw std::invalid_argument("a '<!-- fields:GROUP -->' marker must stand on a line of its own");
    std::string group = doc.substr(open + kOpen.size(), open_end - open - kOpen.size());
    while (!group.empty() && group.back() == ' ') group.pop_back();
    const FieldGroup* g = nullptr;
    static constexpr FieldGroup kAll[] = {FieldGroup::TopLevel, FieldGroup::Light, FieldGroup::Material,
                                          FieldGroup::LightModel, FieldGroup::ColorMaterial};
    for (const FieldGroup& k : kAll)
      if (groupName(k) == group) g = &k;
    if (g == nullptr) throw std::invalid_argument("unknown field group '" + group + "' in a fields marker");
    const size_t close = doc.find(kClose, line_end);
    if (close == std::string::npos) throw std::invalid_argument("the fields region '" + group + "' is never closed");
    out += doc.substr(at, line_end + 1 - at);
    out += fieldsMarkdown(*g);
    at = close;
  }
  return out + doc.substr(at);
}

json fieldsJson() {
  static constexpr const char* kTypes[] = {"boolean", "number", "color", "vec3", "vec4", "choice"};
  json all = json::array();
  for (const SceneField& f : sceneFields()) {
    json j = {{"pointer", fieldPointer(f)},
              {"group", std::string(groupName(f.group))},
              {"key", std::string(f.key)},
              {"type", kTypes[int(f.type)]},
              {"gl_call", std::string(f.gl_call)},
              {"default", fieldJson(f, f.get(defaultFieldScene(), 0))},
              {"valid", std::string(f.valid_text)}};
    if (!f.default_text.empty()) j["default_text"] = std::string(f.default_text);
    if (!f.rule.empty()) j["rule"] = std::string(f.rule);
    if (!f.choices.empty()) {
      j["choices"] = json::array();
      for (std::string_view c : f.choices) j["choices"].push_back(std::string(c));
    }
    if (!f.simplest.is_null()) j["simplest"] = f.simplest;
    all.push_back(std::move(j));
  }
  return all;
}

}  // namespace glp
