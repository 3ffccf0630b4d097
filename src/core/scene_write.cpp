#include "core/scene_write.hpp"

#include <cstdio>
#include <cstring>
#include <filesystem>

#include "core/errors.hpp"
#include "core/scene_json.hpp"

namespace glp {
namespace {

using nlohmann::json;

json arr(const glm::dvec4& v) { return json::array({v.x, v.y, v.z, v.w}); }
json arr(const glm::dvec3& v) { return json::array({v.x, v.y, v.z}); }
json arr(const glm::dmat4& m) {
  json a = json::array();
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) a.push_back(m[c][r]);
  return a;
}

bool same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
template <int N, class T> bool same(const glm::vec<N, T>& a, const glm::vec<N, T>& b) {
  for (int k = 0; k < N; ++k)
    if (!same(double(a[k]), double(b[k]))) return false;
  return true;
}
bool same(const glm::dmat4& a, const glm::dmat4& b) {
  for (int c = 0; c < 4; ++c)
    if (!same(a[c], b[c])) return false;
  return true;
}

/// j[key] = value unless it is the default. GL's defaults are kept in double (0.2,
/// 0.8), while every number read from a file is rounded to float: a default written
/// out would not read back as itself, so it is left to the reader's default.
template <class V> void putUnlessDefault(json& j, const char* key, const V& v, const V& dflt) {
  if (!same(v, dflt)) j[key] = arr(v);
}
void putUnlessDefault(json& j, const char* key, double v, double dflt) {
  if (!same(v, dflt)) j[key] = v;
}

json lightJson(const Light& l, const Light& d, int index) {
  json j = {{"index", index}, {"enabled", l.enabled}};
  putUnlessDefault(j, "ambient", l.ambient, d.ambient);
  putUnlessDefault(j, "diffuse", l.diffuse, d.diffuse);
  putUnlessDefault(j, "specular", l.specular, d.specular);
  putUnlessDefault(j, "position", l.position, d.position);
  putUnlessDefault(j, "spot_direction", l.spot_direction, d.spot_direction);
  putUnlessDefault(j, "spot_exponent", l.spot_exponent, d.spot_exponent);
  putUnlessDefault(j, "spot_cutoff", l.spot_cutoff, d.spot_cutoff);
  putUnlessDefault(j, "constant_attenuation", l.constant_attenuation, d.constant_attenuation);
  putUnlessDefault(j, "linear_attenuation", l.linear_attenuation, d.linear_attenuation);
  putUnlessDefault(j, "quadratic_attenuation", l.quadratic_attenuation, d.quadratic_attenuation);
  return j;
}

json materialJson(const Material& m, const Material& d) {
  json j = json::object();
  putUnlessDefault(j, "ambient", m.ambient, d.ambient);
  putUnlessDefault(j, "diffuse", m.diffuse, d.diffuse);
  putUnlessDefault(j, "specular", m.specular, d.specular);
  putUnlessDefault(j, "emission", m.emission, d.emission);
  putUnlessDefault(j, "shininess", m.shininess, d.shininess);
  return j;
}

const char* faceName(Face f) {
  return f == Face::Front ? "front" : f == Face::Back ? "back" : "front_and_back";
}

const char* modeName(ColorMaterialMode m) {
  switch (m) {
    case ColorMaterialMode::Emission: return "emission";
    case ColorMaterialMode::Ambient: return "ambient";
    case ColorMaterialMode::Diffuse: return "diffuse";
    case ColorMaterialMode::Specular: return "specular";
    case ColorMaterialMode::AmbientAndDiffuse: return "ambient_and_diffuse";
  }
  return "ambient_and_diffuse";
}

bool sameLight(const Light& a, const Light& b) {
  return a.enabled == b.enabled && same(a.ambient, b.ambient) && same(a.diffuse, b.diffuse) &&
         same(a.specular, b.specular) && same(a.position, b.position) && same(a.spot_direction, b.spot_direction) &&
         same(a.spot_exponent, b.spot_exponent) && same(a.spot_cutoff, b.spot_cutoff) &&
         same(a.constant_attenuation, b.constant_attenuation) && same(a.linear_attenuation, b.linear_attenuation) &&
         same(a.quadratic_attenuation, b.quadratic_attenuation);
}

bool sameMaterial(const Material& a, const Material& b) {
  return same(a.ambient, b.ambient) && same(a.diffuse, b.diffuse) && same(a.specular, b.specular) &&
         same(a.emission, b.emission) && same(a.shininess, b.shininess);
}

}  // namespace

json sceneToJson(const Scene& scene, const json& mesh, const std::string& description) {
  const LightingState& s = scene.state;
  const LightingState defaults = defaultLightingState();
  json j = json::object();
  if (!description.empty()) j["description"] = description;
  j["mesh"] = mesh;
  j["image"] = {{"width", scene.width}, {"height", scene.height}};
  j["camera"] = {{"modelview", arr(scene.eyeFromObject)}, {"projection", arr(scene.clipFromEye)}};
  j["light_modelview"] = arr(s.eyeFromLight);
  json lights = json::array();
  for (int i = 0; i < kMaxLights; ++i)
    if (s.lights[size_t(i)].enabled || !sameLight(s.lights[size_t(i)], defaults.lights[size_t(i)]))
      lights.push_back(lightJson(s.lights[size_t(i)], defaults.lights[size_t(i)], i));
  j["lights"] = lights;
  j["front_material"] = materialJson(s.front, defaults.front);
  j["back_material"] = materialJson(s.back, defaults.back);
  j["light_model"] = {{"local_viewer", s.model.local_viewer},
                      {"two_side", s.model.two_side},
                      {"separate_specular", s.model.separate_specular}};
  putUnlessDefault(j["light_model"], "ambient", s.model.ambient, defaults.model.ambient);
  j["color_material"] = {{"enabled", s.color_material.enabled},
                         {"face", faceName(s.color_material.face)},
                         {"mode", modeName(s.color_material.mode)}};
  j["normalize"] = s.normalize;
  j["rescale_normal"] = s.rescale_normal;
  j["clamp_color"] = s.clamp_color;
  j["specular_model"] = s.specular_model == SpecularModel::Phong ? "phong" : "blinn";
  if (s.front_face_cw) j["front_face"] = "cw";
  if (s.normal_type != AttribType::Float) j["normal_type"] = std::string(attribTypeName(s.normal_type));
  if (s.color_type != AttribType::Float) j["color_type"] = std::string(attribTypeName(s.color_type));
  if (scene.sample_at_center) j["sample_at"] = "center";
  return j;
}

std::vector<json> sceneMeshObjects(const std::string& json_text, const std::string& path) {
  namespace fs = std::filesystem;
  const json root = scene_detail::parseJsonText(json_text, path);
  if (!root.is_object()) throw InputError(path, "/", "a scene file holds a JSON object");
  auto absolute = [&](json mesh) {
    if (!mesh.is_object()) return mesh;
    auto p = mesh.find("path");
    if (p == mesh.end() || !p->is_string()) return mesh;
    const fs::path given = p->get<std::string>();
    if (given.empty() || !given.is_relative()) return mesh;  // an empty path is refused, with its place, by parseScene
    std::error_code ec;
    const fs::path dir = fs::absolute(sceneDirectory(path), ec);
    if (ec) throw InputError(path, "/mesh/path", "cannot resolve the mesh path against the current directory: " + ec.message());
    *p = (dir / given).lexically_normal().string();
    return mesh;
  };
  auto meshOf = [](const json& scene) { return scene.contains("mesh") ? scene["mesh"] : json(); };
  std::vector<json> out;
  auto variants = root.find("variants");
  if (variants == root.end() || !variants->is_array()) {
    out.push_back(absolute(meshOf(root)));
    return out;
  }
  json base = root;
  base.erase("variants");
  for (const json& v : *variants) {
    json merged = base;
    if (v.is_object()) {
      json patch = v;
      patch.erase("name");
      merged.merge_patch(patch);  // as parseScene merges a variant (RFC 7396)
    }
    out.push_back(absolute(meshOf(merged)));
  }
  return out;
}

json meshToJson(const Mesh& m) {
  json pos = json::array(), nrm = json::array(), col = json::array(), cells = json::array();
  for (const glm::vec3& p : m.positions) pos.push_back({double(p.x), double(p.y), double(p.z)});
  for (const glm::vec3& n : m.normals) nrm.push_back({double(n.x), double(n.y), double(n.z)});
  for (const glm::vec4& c : m.colors) col.push_back({double(c.x), double(c.y), double(c.z), double(c.w)});
  for (const glm::uvec3& t : m.triangles) cells.push_back({t.x, t.y, t.z});
  json j = {{"positions", pos}, {"cells", cells}};
  if (!m.normals.empty()) j["normals"] = nrm;
  if (!m.colors.empty()) j["colors"] = col;
  return j;
}

std::string sceneDifference(const Scene& a, const Scene& b) {
  if (a.width != b.width || a.height != b.height) return "image size";
  if (!same(a.eyeFromObject, b.eyeFromObject)) return "modelview (eyeFromObject)";
  if (!same(a.clipFromEye, b.clipFromEye)) return "projection (clipFromEye)";
  const LightingState &s = a.state, &t = b.state;
  for (int i = 0; i < kMaxLights; ++i)
    if (!sameLight(s.lights[size_t(i)], t.lights[size_t(i)])) return "light " + std::to_string(i);
  if (!sameMaterial(s.front, t.front)) return "front material";
  if (!sameMaterial(s.back, t.back)) return "back material";
  if (!same(s.model.ambient, t.model.ambient) || s.model.local_viewer != t.model.local_viewer ||
      s.model.two_side != t.model.two_side || s.model.separate_specular != t.model.separate_specular)
    return "light model";
  if (s.color_material.enabled != t.color_material.enabled || s.color_material.face != t.color_material.face ||
      s.color_material.mode != t.color_material.mode)
    return "colour material";
  if (s.normalize != t.normalize || s.rescale_normal != t.rescale_normal) return "normalize / rescale_normal";
  if (s.specular_model != t.specular_model) return "specular model";
  if (!same(s.eyeFromLight, t.eyeFromLight)) return "light modelview (eyeFromLight)";
  if (s.clamp_color != t.clamp_color) return "clamp_color";
  const Mesh &m = a.mesh, &n = b.mesh;
  if (m.positions.size() != n.positions.size() || m.normals.size() != n.normals.size() ||
      m.colors.size() != n.colors.size() || m.triangles.size() != n.triangles.size())
    return "mesh sizes";
  for (size_t i = 0; i < m.positions.size(); ++i)
    if (!same(m.positions[i], n.positions[i])) return "mesh position " + std::to_string(i);
  for (size_t i = 0; i < m.normals.size(); ++i)
    if (!same(m.normals[i], n.normals[i])) return "mesh normal " + std::to_string(i);
  for (size_t i = 0; i < m.colors.size(); ++i)
    if (!same(m.colors[i], n.colors[i])) return "mesh colour " + std::to_string(i);
  for (size_t i = 0; i < m.triangles.size(); ++i)
    if (m.triangles[i] != n.triangles[i]) return "mesh triangle " + std::to_string(i);
  return "";
}

}  // namespace glp
