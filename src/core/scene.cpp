// Scene files: top level, image size and variants (format: docs/scene-format.md).
#include "scene.hpp"

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include "errors.hpp"
#include "scene_parts.hpp"

namespace glp {

namespace {

namespace fs = std::filesystem;
using scene_detail::child;
using scene_detail::field;
using scene_detail::json;
using scene_detail::Reader;

constexpr int kMaxImageSide = 4096;

const std::vector<std::string_view> kTopLevelKeys = {
    "description", "mesh", "transform", "camera", "image", "lights", "light_space", "light_modelview",
    "material", "front_material", "back_material", "light_model", "color_material", "normalize",
    "rescale_normal", "specular_model", "clamp_color", "colors_8bit", "variants"};

Scene buildScene(const Reader& rd, const json& root, const std::string& scene_dir,
                 scene_detail::MeshCache& cache) {
  rd.checkKeys(root, "", kTopLevelKeys);
  if (const json* v = field(root, "description")) rd.string(*v, "/description");
  const bool eight_bit = field(root, "colors_8bit") ? rd.boolean(root["colors_8bit"], "/colors_8bit") : false;

  Scene s;
  if (const json* img = field(root, "image")) {
    rd.expectObject(*img, "/image");
    rd.checkKeys(*img, "/image", {"width", "height"});
    if (const json* v = field(*img, "width")) s.width = int(rd.integer(*v, "/image/width", 1, kMaxImageSide));
    if (const json* v = field(*img, "height")) s.height = int(rd.integer(*v, "/image/height", 1, kMaxImageSide));
  }
  s.mesh = scene_detail::readMesh(rd, root, scene_dir, eight_bit, cache);
  const glm::dmat4 worldFromObject = scene_detail::readTransform(rd, root);
  const scene_detail::Camera cam = scene_detail::readCamera(rd, root, s.mesh, worldFromObject, s.width, s.height);
  // GL receives the modelview as floats (glLoadMatrixf): round the product once.
  s.eyeFromObject = scene_detail::toFloat(cam.eyeFromWorld * worldFromObject);
  s.clipFromEye = cam.clipFromEye;
  s.state = scene_detail::readLighting(rd, root, eight_bit, scene_detail::toFloat(cam.eyeFromWorld), worldFromObject);
  return s;
}

std::string stemOf(const std::string& path) {
  const std::string stem = fs::path(path).stem().string();
  return stem.empty() ? "scene" : stem;
}

}  // namespace

std::vector<Scene> parseScene(const std::string& json_text, const std::string& path) {
  json root = scene_detail::parseJsonText(json_text, path);
  const Reader base_rd(path);
  base_rd.expectObject(root, "");
  const std::string scene_dir = fs::path(path).parent_path().string().empty()
                                    ? std::string(".")
                                    : fs::path(path).parent_path().string();
  scene_detail::MeshCache cache;
  std::vector<Scene> out;
  const json* variants = field(root, "variants");
  if (variants == nullptr) {
    out.push_back(buildScene(base_rd, root, scene_dir, cache));
    out.back().name = stemOf(path);
  } else {
    if (!variants->is_array() || variants->empty())
      base_rd.fail("/variants", "expected a non-empty array of variant objects");
    json base = root;
    base.erase("variants");
    base_rd.checkKeys(base, "", kTopLevelKeys);  // report base mistakes once, at their own path
    std::set<std::string> names;
    for (size_t k = 0; k < variants->size(); ++k) {
      const std::string p = child("/variants", k);
      json patch = (*variants)[k];
      base_rd.expectObject(patch, p);
      const json* nv = field(patch, "name");
      if (nv == nullptr) base_rd.fail(p, "missing field 'name'");
      const std::string name = base_rd.string(*nv, child(p, "name"));
      if (name.empty() || name.find_first_of("/\\ \t\n") != std::string::npos)
        base_rd.fail(child(p, "name"), "a variant name must be non-empty, without '/', '\\' or spaces");
      if (!names.insert(name).second) base_rd.fail(child(p, "name"), "variant name '" + name + "' is used twice");
      if (field(patch, "variants")) base_rd.fail(child(p, "variants"), "variants cannot be nested");
      patch.erase("name");
      json merged = base;
      merged.merge_patch(patch);  // RFC 7396: objects merge, null deletes, arrays replace
      const Reader rd(path, &patch, k, name);
      out.push_back(buildScene(rd, merged, scene_dir, cache));
      out.back().name = stemOf(path) + "/" + name;
    }
  }
  for (Scene& s : out) s.source_path = path;
  return out;
}

std::vector<Scene> loadSceneFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open scene file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parseScene(ss.str(), path);
}

}  // namespace glp
