#include "gl/user_gles2_contract.hpp"

#include <cctype>
#include <cmath>
#include <regex>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/errors.hpp"
#include "core/scene_json.hpp"
#include "gl/backend_user_glsl.hpp"
#include "gl/gl_calls.hpp"
#include "glsl/glsl_generator.hpp"
#include "reference/lighting.hpp"

namespace glp {
namespace {

using Role = Gles2Slot::Role;
using Type = Gles2Slot::Type;

std::vector<Gles2Slot> makeSlots() {
  std::vector<Gles2Slot> v;
  auto add = [&](std::string key, Role role, Type type, std::string meaning, std::string group = "",
                 std::string field = "") {
    Gles2Slot s;
    s.per_light = key.find("[i]") != std::string::npos;
    s.key = std::move(key);
    s.role = role;
    s.type = type;
    s.group = std::move(group);
    s.field = std::move(field);
    s.meaning = std::move(meaning);
    v.push_back(std::move(s));
  };
  add("glp_Vertex", Role::Attribute, Type::Vec4, "object-space position (gl_Vertex; w = 1)");
  add("glp_Normal", Role::Attribute, Type::Vec3, "object-space normal (gl_Normal)");
  add("glp_Color", Role::Attribute, Type::Vec4, "per-vertex colour (gl_Color)");
  add("glp_ModelViewMatrix", Role::Uniform, Type::Mat4, "the modelview at draw time (gl_ModelViewMatrix)");
  add("glp_ProjectionMatrix", Role::Uniform, Type::Mat4, "the projection (gl_ProjectionMatrix)");
  add("glp_ModelViewProjectionMatrix", Role::Uniform, Type::Mat4,
      "projection times modelview (gl_ModelViewProjectionMatrix)");
  add("glp_NormalMatrix", Role::Uniform, Type::Mat3,
      "the inverse transpose of the modelview's upper 3x3 (gl_NormalMatrix)");
  add("glp_NormalScale", Role::Uniform, Type::Float,
      "GL_RESCALE_NORMAL's factor 1/sqrt(m31² + m32² + m33²) of the inverse modelview (gl_NormalScale)");
  const char* L = "glp_LightSource";
  add("glp_LightSource[i].ambient", Role::Uniform, Type::Vec4, "GL_AMBIENT of light i", L, "ambient");
  add("glp_LightSource[i].diffuse", Role::Uniform, Type::Vec4, "GL_DIFFUSE of light i", L, "diffuse");
  add("glp_LightSource[i].specular", Role::Uniform, Type::Vec4, "GL_SPECULAR of light i", L, "specular");
  add("glp_LightSource[i].position", Role::Uniform, Type::Vec4,
      "GL_POSITION in eye space (times the modelview at glLight time)", L, "position");
  add("glp_LightSource[i].halfVector", Role::Uniform, Type::Vec4,
      "normalize(normalize(position.xyz) + (0, 0, 1)), w = 1: the half vector of a directional light and a "
      "viewer at infinity",
      L, "halfVector");
  add("glp_LightSource[i].spotDirection", Role::Uniform, Type::Vec3,
      "GL_SPOT_DIRECTION in eye space (times the upper 3x3 of the modelview at glLight time), not normalized", L,
      "spotDirection");
  add("glp_LightSource[i].spotExponent", Role::Uniform, Type::Float, "GL_SPOT_EXPONENT", L, "spotExponent");
  add("glp_LightSource[i].spotCutoff", Role::Uniform, Type::Float, "GL_SPOT_CUTOFF in degrees (180: no cone)", L,
      "spotCutoff");
  add("glp_LightSource[i].spotCosCutoff", Role::Uniform, Type::Float,
      "cos(GL_SPOT_CUTOFF) (exact at 0, 60, 90; -1 at 180)", L, "spotCosCutoff");
  add("glp_LightSource[i].constantAttenuation", Role::Uniform, Type::Float, "GL_CONSTANT_ATTENUATION", L,
      "constantAttenuation");
  add("glp_LightSource[i].linearAttenuation", Role::Uniform, Type::Float, "GL_LINEAR_ATTENUATION", L,
      "linearAttenuation");
  add("glp_LightSource[i].quadraticAttenuation", Role::Uniform, Type::Float, "GL_QUADRATIC_ATTENUATION", L,
      "quadraticAttenuation");
  for (const char* face : {"glp_FrontMaterial", "glp_BackMaterial"}) {
    const std::string f = face, which = f == "glp_FrontMaterial" ? "front" : "back";
    for (const char* m : {"emission", "ambient", "diffuse", "specular"}) {
      std::string upper = m;
      for (char& c : upper) c = char(std::toupper(static_cast<unsigned char>(c)));
      add(f + "." + m, Role::Uniform, Type::Vec4, "GL_" + upper + " of the " + which + " material", f, m);
    }
    add(f + ".shininess", Role::Uniform, Type::Float, "GL_SHININESS of the " + which + " material", f, "shininess");
  }
  add("glp_LightModel.ambient", Role::Uniform, Type::Vec4, "GL_LIGHT_MODEL_AMBIENT", "glp_LightModel", "ambient");
  add("glp_light_enabled[i]", Role::Uniform, Type::Flag, "1 when GL_LIGHTi is enabled", "glp_light_enabled");
  add("glp_local_viewer", Role::Uniform, Type::Flag, "GL_LIGHT_MODEL_LOCAL_VIEWER");
  add("glp_two_side", Role::Uniform, Type::Flag, "GL_LIGHT_MODEL_TWO_SIDE");
  add("glp_separate_specular", Role::Uniform, Type::Flag,
      "GL_LIGHT_MODEL_COLOR_CONTROL is GL_SEPARATE_SPECULAR_COLOR");
  add("glp_normalize", Role::Uniform, Type::Flag, "GL_NORMALIZE");
  add("glp_rescale_normal", Role::Uniform, Type::Flag, "GL_RESCALE_NORMAL");
  add("glp_color_material", Role::Uniform, Type::Flag, "GL_COLOR_MATERIAL");
  add("glp_color_material_face", Role::Uniform, Type::Enum,
      "glColorMaterial's face: GL_FRONT, GL_BACK or GL_FRONT_AND_BACK (the enum value)");
  add("glp_color_material_mode", Role::Uniform, Type::Enum,
      "glColorMaterial's mode: GL_EMISSION, GL_AMBIENT, GL_DIFFUSE, GL_SPECULAR or GL_AMBIENT_AND_DIFFUSE");
  add("glp_FrontColor", Role::Varying, Type::Vec4, "out: the front primary colour (gl_FrontColor), required");
  add("glp_BackColor", Role::Varying, Type::Vec4, "out: the back primary colour (gl_BackColor), under two-sided lighting");
  add("glp_FrontSecondaryColor", Role::Varying, Type::Vec4,
      "out: the front secondary colour (gl_FrontSecondaryColor), under separate specular");
  add("glp_BackSecondaryColor", Role::Varying, Type::Vec4,
      "out: the back secondary colour (gl_BackSecondaryColor), under both");
  return v;
}

/// The group keys and how a group's name becomes each member's.
bool isGroup(const std::string& key) {
  return key == "glp_LightSource" || key == "glp_FrontMaterial" || key == "glp_BackMaterial" ||
         key == "glp_LightModel" || key == "glp_light_enabled";
}

std::string memberPattern(const Gles2Slot& s, const std::string& group_name) {
  if (s.group == "glp_LightSource") return group_name + "[i]." + s.field;
  if (s.group == "glp_light_enabled") return group_name + "[i]";
  return group_name + "." + s.field;
}

const Gles2Slot* findSlot(const std::string& key) {
  for (const Gles2Slot& s : userGles2Slots())
    if (s.key == key) return &s;
  return nullptr;
}

std::string expand(const std::string& pattern, int light) {
  const size_t at = pattern.find("[i]");
  if (at == std::string::npos || light < 0) return pattern;
  return pattern.substr(0, at) + "[" + std::to_string(light) + "]" + pattern.substr(at + 3);
}

/// The identifiers of a mapped name ("lights[i].ambient" -> lights, ambient).
std::vector<std::string> nameParts(const std::string& pattern) {
  std::vector<std::string> parts;
  static const std::regex id(R"([A-Za-z_][A-Za-z0-9_]*)");
  std::string p = pattern;
  for (size_t at; (at = p.find("[i]")) != std::string::npos;) p.replace(at, 3, "[0]");
  for (std::sregex_iterator it(p.begin(), p.end(), id), end; it != end; ++it) parts.push_back(it->str());
  return parts;
}

}  // namespace

const std::vector<Gles2Slot>& userGles2Slots() {
  static const std::vector<Gles2Slot> slots = makeSlots();
  return slots;
}

std::string glslTypeName(Gles2Slot::Type t) {
  switch (t) {
    case Type::Vec4: return "vec4";
    case Type::Vec3: return "vec3";
    case Type::Float: return "float";
    case Type::Mat4: return "mat4";
    case Type::Mat3: return "mat3";
    case Type::Flag: return "bool";
    case Type::Enum: return "int";
  }
  return "?";
}

UserGles2Names::UserGles2Names() {
  for (const Gles2Slot& s : userGles2Slots()) pattern_[s.key] = s.key;
}

UserGles2Names UserGles2Names::fromMapping(const std::string& text, const std::string& map_path) {
  using nlohmann::json;
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    throw InputError(map_path, "", std::string("not a JSON mapping file: ") + e.what());
  }
  if (!j.is_object())
    throw InputError(map_path, "", "a mapping file is a JSON object of contract names to the shader's names, not " +
                                       scene_detail::typeName(j));
  std::vector<std::string> known_keys{"description", "glp_LightSource", "glp_FrontMaterial", "glp_BackMaterial",
                                      "glp_LightModel", "glp_light_enabled"};
  for (const Gles2Slot& s : userGles2Slots()) known_keys.push_back(s.key);
  const std::vector<std::string_view> known(known_keys.begin(), known_keys.end());
  static const std::regex plain(R"([A-Za-z_][A-Za-z0-9_]*)");
  static const std::regex member(R"([A-Za-z_][A-Za-z0-9_]*(\[([0-9]+|i)\])?(\.[A-Za-z_][A-Za-z0-9_]*(\[([0-9]+|i)\])?)*)");

  UserGles2Names names;
  // Groups first, then single slots (a slot key wins over its group's).
  std::vector<std::pair<std::string, std::string>> groups, singles;
  for (const auto& [key, value] : j.items()) {
    if (key == "description") {
      if (!value.is_string()) throw InputError(map_path, key, "a description is a string");
      continue;
    }
    const Gles2Slot* slot = findSlot(key);
    if (!slot && !isGroup(key)) {
      const std::string near = scene_detail::nearestName(key, known);
      throw InputError(map_path, key,
                       "not a name of the contract" + (near.empty() ? std::string() : " (did you mean '" + near + "'?)") +
                           "; the names are listed in docs/user-gles2.md");
    }
    if (!value.is_string())
      throw InputError(map_path, key, "the shader's name is a string, not " + scene_detail::typeName(value));
    const std::string v = value.get<std::string>();
    const size_t holes = [&] {
      size_t n = 0;
      for (size_t at = v.find("[i]"); at != std::string::npos; at = v.find("[i]", at + 3)) ++n;
      return n;
    }();
    if (isGroup(key)) {
      if (!std::regex_match(v, plain))
        throw InputError(map_path, key, "'" + scene_detail::printable(v, 64) +
                                            "' is not a GLSL identifier (a group maps to the name of one uniform " +
                                            (key == "glp_LightSource" || key == "glp_light_enabled" ? "array" : "struct") +
                                            ")");
      groups.emplace_back(key, v);
    } else {
      if (!std::regex_match(v, member))
        throw InputError(map_path, key, "'" + scene_detail::printable(v, 64) +
                                            "' is not a GLSL name (an identifier, with [index] and .field parts)");
      if (slot->role != Role::Uniform && !std::regex_match(v, plain))
        throw InputError(map_path, key, "'" + scene_detail::printable(v, 64) + "' is not a GLSL identifier (an " +
                                            (slot->role == Role::Attribute ? "attribute" : "varying") +
                                            " has a plain name)");
      if (slot->per_light && holes != 1)
        throw InputError(map_path, key, "'" + v + "' needs \"[i]\" once, where the light's index goes (as in \"u_lights[i].ambient\")");
      if (!slot->per_light && holes != 0)
        throw InputError(map_path, key, "'" + v + "' holds \"[i]\", but " + key + " is not one per light");
      singles.emplace_back(key, v);
    }
    names.given_[key] = v;
  }
  for (const auto& [key, v] : groups)
    for (const Gles2Slot& s : userGles2Slots())
      if (s.group == key) names.pattern_[s.key] = memberPattern(s, v);
  for (const auto& [key, v] : singles) names.pattern_[key] = v;

  // Every slot's names (eight for a per-light one) must differ.
  std::map<std::string, std::string> owner;  // name -> slot key
  auto givenKeyOf = [&](const Gles2Slot& s) {
    if (names.given_.count(s.key)) return s.key;
    if (!s.group.empty() && names.given_.count(s.group)) return s.group;
    return s.key;
  };
  for (const Gles2Slot& s : userGles2Slots())
    for (int l = s.per_light ? 0 : -1; l < (s.per_light ? kMaxLights : 0); ++l) {
      const std::string n = names.name(s.key, l);
      auto [it, fresh] = owner.emplace(n, s.key);
      if (fresh || it->second == s.key) continue;
      // Name the key of the file that made the clash: this slot's, or else the other one's.
      const Gles2Slot* other = findSlot(it->second);
      const bool mine = names.given_.count(givenKeyOf(s)) > 0;
      const std::string key = mine ? givenKeyOf(s) : givenKeyOf(*other);
      const std::string with = mine ? other->key : s.key;
      throw InputError(map_path, key,
                       "maps to \"" + n + "\", which " + with + " has too: each contract name needs a name of its own");
    }
  return names;
}

std::string UserGles2Names::name(const std::string& key, int light) const {
  const auto it = pattern_.find(key);
  if (it == pattern_.end()) throw std::logic_error("UserGles2Names::name: no slot " + key);
  return expand(it->second, light);
}

std::vector<std::pair<std::string, int>> glslIdentifiers(const std::string& src) {
  std::vector<std::pair<std::string, int>> out;
  int line = 1;
  for (size_t i = 0; i < src.size();) {
    const char c = src[i];
    if (c == '\n') {
      ++line;
      ++i;
    } else if (c == '/' && i + 1 < src.size() && src[i + 1] == '/') {
      while (i < src.size() && src[i] != '\n') ++i;
    } else if (c == '/' && i + 1 < src.size() && src[i + 1] == '*') {
      i += 2;
      while (i < src.size() && !(src[i] == '*' && i + 1 < src.size() && src[i + 1] == '/')) {
        if (src[i] == '\n') ++line;
        ++i;
      }
      i = std::min(src.size(), i + 2);
    } else if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      const size_t a = i;
      while (i < src.size() && (std::isalnum(static_cast<unsigned char>(src[i])) || src[i] == '_')) ++i;
      out.emplace_back(src.substr(a, i - a), line);
    } else if (std::isdigit(static_cast<unsigned char>(c))) {
      while (i < src.size() && (std::isalnum(static_cast<unsigned char>(src[i])) || src[i] == '.' || src[i] == '_')) ++i;
    } else {
      ++i;
    }
  }
  return out;
}

void checkUserGles2Source(const std::string& source, const std::string& shader_path, const UserGles2Names& names,
                          const std::string& map_path) {
  const auto ids = glslIdentifiers(source);
  std::set<std::string> declared;
  for (const auto& [id, line] : ids) {
    if (id == "mediump" || id == "lowp")
      throw InputError(shader_path, "line " + std::to_string(line),
                       "'" + id + "': the contract requires highp (llvmpipe computes in 32-bit float whatever the "
                       "qualifier, so a lower precision would go unseen here)");
    if (id == "glp_user_main" || id == kGles2SampleCorner)
      throw InputError(shader_path, "line " + std::to_string(line), "'" + id + "' is a name glparity reserves");
    declared.insert(id);
  }
  if (!declared.count("main")) throw InputError(shader_path, "", "the vertex shader has no main()");
  for (const auto& [key, value] : names.given())
    for (const std::string& part : nameParts(value)) {
      if (declared.count(part)) continue;
      std::vector<std::string_view> known(declared.begin(), declared.end());
      const std::string near = scene_detail::nearestName(part, known);
      throw InputError(map_path, key,
                       "'" + part + "' is not declared in " + shader_path +
                           (near.empty() ? std::string() : " (did you mean '" + near + "'?)"));
    }
  const std::string front = names.name("glp_FrontColor");
  if (!declared.count(nameParts(front).front()))
    throw InputError(shader_path, "",
                     "the shader declares no front colour varying '" + front +
                         "' (the contract's glp_FrontColor; docs/user-gles2.md)");
}

std::string userGles2VertexSource(const std::string& source, const LightingState& state) {
  std::string out = insertAfterVersionLine(source, userGlslDefines(state) + "#define main glp_user_main\n");
  if (!out.empty() && out.back() != '\n') out += '\n';
  out += "#undef main\n"
         "// glparity: every vertex of a sample's tiny triangle is the sample; only its window position\n"
         "// moves to the triangle's corner (GLES 2.0 has no flat shading).\n"
         "attribute vec2 " + std::string(kGles2SampleCorner) + ";\n"
         "void main() {\n"
         "  glp_user_main();\n"
         "  gl_Position.xy += " + kGles2SampleCorner + " * gl_Position.w;\n"
         "}\n";
  return out;
}

std::string userGles2FragmentSource(const std::string& vertex_source, const UserGles2Names& names,
                                    const LightingState& s) {
  std::set<std::string> declared;
  for (const auto& [id, line] : glslIdentifiers(vertex_source)) declared.insert(id);
  std::ostringstream f;
  f << "#version 100\nprecision highp float;\n";
  auto colour = [&](const char* key, const char* local) {
    const std::string n = names.name(key);
    if (declared.count(n)) {
      f << "varying vec4 " << n << ";\n";
      return std::string(local) + " = " + n + ";\n";
    }
    return std::string(local) + " = vec4(0.0);\n";
  };
  const std::string front = colour("glp_FrontColor", "  c"), back = colour("glp_BackColor", "    c");
  const std::string front2 = colour("glp_FrontSecondaryColor", "  s"), back2 = colour("glp_BackSecondaryColor", "    s");
  f << "void main() {\n  vec4 c, s;\n" << front << front2;
  if (s.model.two_side) f << "  if (!gl_FrontFacing) {\n" << back << back2 << "  }\n";
  if (s.model.separate_specular) f << "  gl_FragColor = vec4(c.rgb + s.rgb, c.a);\n";
  else f << "  gl_FragColor = c;\n";
  f << "}\n";
  return f.str();
}

std::vector<Gles2UniformValue> userGles2Uniforms(const LightingState& s, const dmat4& eyeFromObject,
                                                 const dmat4& clipFromEye) {
  auto v4 = [](const glm::vec4& c) { return std::vector<float>{c.x, c.y, c.z, c.w}; };
  auto d4 = [&](const dvec4& c) { return v4(glm::vec4(c)); };
  auto m4 = [](const glm::mat4& m) {
    std::vector<float> v;
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) v.push_back(m[c][r]);
    return v;
  };
  auto m3 = [](const glm::mat3& m) {
    std::vector<float> v;
    for (int c = 0; c < 3; ++c)
      for (int r = 0; r < 3; ++r) v.push_back(m[c][r]);
    return v;
  };
  auto flag = [](bool b) { return std::vector<float>{b ? 1.0f : 0.0f}; };
  const dmat3 inv = glm::inverse(dmat3(eyeFromObject));
  const double rescale = 1.0 / std::sqrt(inv[0][2] * inv[0][2] + inv[1][2] * inv[1][2] + inv[2][2] * inv[2][2]);
  std::vector<Gles2UniformValue> out;
  for (const Gles2Slot& slot : userGles2Slots()) {
    if (slot.role != Role::Uniform) continue;
    for (int l = slot.per_light ? 0 : -1; l < (slot.per_light ? kMaxLights : 0); ++l) {
      std::vector<float> v;
      const std::string& k = slot.key;
      if (k == "glp_ModelViewMatrix") v = m4(glm::mat4(eyeFromObject));
      else if (k == "glp_ProjectionMatrix") v = m4(glm::mat4(clipFromEye));
      else if (k == "glp_ModelViewProjectionMatrix") v = m4(glm::mat4(clipFromEye * eyeFromObject));
      else if (k == "glp_NormalMatrix") v = m3(glm::mat3(glm::transpose(inv)));
      else if (k == "glp_NormalScale") v = {float(rescale)};
      else if (slot.group == "glp_LightSource") {
        const Light& L = s.lights[size_t(l)];
        const std::string& f = slot.field;
        const glm::vec4 P = lightPositionEye(L, s.eyeFromLight);
        if (f == "ambient") v = d4(L.ambient);
        else if (f == "diffuse") v = d4(L.diffuse);
        else if (f == "specular") v = d4(L.specular);
        else if (f == "position") v = v4(P);
        else if (f == "halfVector") {
          const glm::vec3 p(P);
          const float len = std::sqrt(glm::dot(p, p));
          glm::vec3 h = len > 0 ? p / len + glm::vec3(0, 0, 1) : glm::vec3(0, 0, 1);
          const float hl = std::sqrt(glm::dot(h, h));
          if (hl > 0) h /= hl;
          v = {h.x, h.y, h.z, 1.0f};
        } else if (f == "spotDirection") {
          const glm::vec3 d = glm::mat3(glm::mat4(s.eyeFromLight)) * glm::vec3(L.spot_direction);
          v = {d.x, d.y, d.z};
        } else if (f == "spotExponent") v = {float(L.spot_exponent)};
        else if (f == "spotCutoff") v = {float(L.spot_cutoff)};
        else if (f == "spotCosCutoff") v = {float(ref::cosDegrees<double>(double(float(L.spot_cutoff))))};
        else if (f == "constantAttenuation") v = {float(L.constant_attenuation)};
        else if (f == "linearAttenuation") v = {float(L.linear_attenuation)};
        else if (f == "quadraticAttenuation") v = {float(L.quadratic_attenuation)};
      } else if (slot.group == "glp_FrontMaterial" || slot.group == "glp_BackMaterial") {
        const Material& m = slot.group == "glp_FrontMaterial" ? s.front : s.back;
        const std::string& f = slot.field;
        if (f == "emission") v = d4(m.emission);
        else if (f == "ambient") v = d4(m.ambient);
        else if (f == "diffuse") v = d4(m.diffuse);
        else if (f == "specular") v = d4(m.specular);
        else if (f == "shininess") v = {float(m.shininess)};
      } else if (k == "glp_LightModel.ambient") v = d4(s.model.ambient);
      else if (k == "glp_light_enabled[i]") v = flag(s.lights[size_t(l)].enabled);
      else if (k == "glp_local_viewer") v = flag(s.model.local_viewer);
      else if (k == "glp_two_side") v = flag(s.model.two_side);
      else if (k == "glp_separate_specular") v = flag(s.model.separate_specular);
      else if (k == "glp_normalize") v = flag(s.normalize);
      else if (k == "glp_rescale_normal") v = flag(s.rescale_normal);
      else if (k == "glp_color_material") v = flag(s.color_material.enabled);
      else if (k == "glp_color_material_face") v = {float(gl::glFaceEnum(s.color_material.face))};
      else if (k == "glp_color_material_mode") v = {float(gl::glColorMaterialModeEnum(s.color_material.mode))};
      if (v.empty()) throw std::logic_error("userGles2Uniforms: no value for " + k);
      out.push_back({&slot, l, std::move(v)});
    }
  }
  return out;
}

}  // namespace glp
