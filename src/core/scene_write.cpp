#include "core/scene_write.hpp"

#include <cstdio>
#include <cstring>
#include <filesystem>

#include "core/errors.hpp"
#include "core/scene_fields.hpp"
#include "core/scene_json.hpp"

namespace glp {
namespace {

using nlohmann::json;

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

/// The fields of group `g` for `index`, as the table writes them: those written always,
/// and the others where they differ from GL's initial value.
json groupJson(FieldGroup g, const Scene& scene, int index, json j = json::object()) {
  const Scene& defaults = defaultFieldScene();
  for (const SceneField* f : fieldsOf(g)) {
    const FieldValue v = f->get(scene, index);
    if (f->write == FieldWrite::Always || !sameFieldValue(v, f->get(defaults, index)))
      j[std::string(f->key)] = fieldJson(*f, v);
  }
  return j;
}

/// The first field of group `g` on which `a` and `b` differ for `index`, or nullptr.
const SceneField* differingField(FieldGroup g, const Scene& a, const Scene& b, int index) {
  for (const SceneField* f : fieldsOf(g))
    if (!sameFieldValue(f->get(a, index), f->get(b, index))) return f;
  return nullptr;
}

}  // namespace

json sceneToJson(const Scene& scene, const json& mesh, const std::string& description) {
  const LightingState& s = scene.state;
  const Scene& defaults = defaultFieldScene();
  json j = json::object();
  if (!description.empty()) j["description"] = description;
  j["mesh"] = mesh;
  j["image"] = {{"width", scene.width}, {"height", scene.height}};
  j["camera"] = {{"modelview", arr(scene.eyeFromObject)}, {"projection", arr(scene.clipFromEye)}};
  j["light_modelview"] = arr(s.eyeFromLight);
  json lights = json::array();
  for (int i = 0; i < kMaxLights; ++i)
    if (s.lights[size_t(i)].enabled || differingField(FieldGroup::Light, scene, defaults, i))
      lights.push_back(groupJson(FieldGroup::Light, scene, i, json{{"index", i}}));
  j["lights"] = lights;
  j["front_material"] = groupJson(FieldGroup::Material, scene, 0);
  j["back_material"] = groupJson(FieldGroup::Material, scene, 1);
  j["light_model"] = groupJson(FieldGroup::LightModel, scene, 0);
  j["color_material"] = groupJson(FieldGroup::ColorMaterial, scene, 0);
  j.update(groupJson(FieldGroup::TopLevel, scene, 0));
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
  for (int i = 0; i < kMaxLights; ++i)
    if (differingField(FieldGroup::Light, a, b, i)) return "light " + std::to_string(i);
  if (differingField(FieldGroup::Material, a, b, 0)) return "front material";
  if (differingField(FieldGroup::Material, a, b, 1)) return "back material";
  if (differingField(FieldGroup::LightModel, a, b, 0)) return "light model";
  if (differingField(FieldGroup::ColorMaterial, a, b, 0)) return "colour material";
  if (const SceneField* f = differingField(FieldGroup::TopLevel, a, b, 0)) return std::string(f->key);
  if (!same(a.state.eyeFromLight, b.state.eyeFromLight)) return "light modelview (eyeFromLight)";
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
