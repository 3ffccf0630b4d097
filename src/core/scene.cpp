// Scene files: top level, image size and variants (format: docs/scene-format.md).
#include "core/scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include "core/errors.hpp"
#include "core/scene_fields.hpp"
#include "core/scene_parts.hpp"

namespace glp {

namespace {

namespace fs = std::filesystem;
using scene_detail::child;
using scene_detail::field;
using scene_detail::json;
using scene_detail::kMaxImageSide;
using scene_detail::Reader;

/// The scene object's keys: its structured parts, then the table's top-level fields
/// (core/scene_fields.hpp).
const std::vector<std::string_view> kTopLevelKeys = [] {
  std::vector<std::string_view> keys = {"description", "mesh", "transform", "camera", "image", "lights",
                                        "light_space", "light_modelview", "material", "front_material",
                                        "back_material", "light_model", "color_material", "colors_8bit", "variants"};
  for (const SceneField* f : fieldsOf(FieldGroup::TopLevel)) keys.push_back(f->key);
  return keys;
}();

/// Image width or height: 1 to kMaxImageSide, a memory cap (every evaluator keeps
/// several RGBA float images, and the reference one sample per pixel).
int readImageSide(const Reader& rd, const json& img, const char* key, int dflt) {
  const json* v = field(img, key);
  if (v == nullptr) return dflt;
  const std::string p = child("/image", key);
  if (!v->is_number_integer())
    rd.fail(p, "expected an integer number of pixels, got " +
                   (v->is_number() ? std::string("a fractional number") : scene_detail::typeName(*v)));
  if (v->is_number_unsigned() ? v->get<unsigned long long>() > unsigned(kMaxImageSide)
                              : v->get<long long>() > kMaxImageSide)
    rd.fail(p, "image " + std::string(key) + " " + v->dump() + " is over the limit of " +
                   std::to_string(kMaxImageSide) + " pixels (memory cap: at most " + std::to_string(kMaxImageSide) +
                   " x " + std::to_string(kMaxImageSide) + ", each evaluator holds float images of this size)");
  if (v->get<long long>() < 1) rd.fail(p, "image " + std::string(key) + " must be at least 1 (got " + v->dump() + ")");
  return int(v->get<long long>());
}

bool allFinite(const glm::dmat4& m) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      if (!std::isfinite(m[c][r])) return false;
  return true;
}

/// The matrices GL gets must be finite floats, and invertible where GL inverts them:
/// normals go through the inverse of the modelview's upper 3x3 (§2.11.3) and the
/// samples are unprojected through the inverse of projection * modelview.
void checkMatrices(const Reader& rd, const json& root, const glm::dmat4& mv, const glm::dmat4& proj) {
  const json* cam = field(root, "camera");
  const bool given_mv = cam && cam->is_object() && field(*cam, "modelview");
  const bool given_proj = cam && cam->is_object() && field(*cam, "projection");
  const std::string mv_at = given_mv ? "/camera/modelview" : field(root, "transform") ? "/transform" : "/camera";
  const std::string proj_at = given_proj ? "/camera/projection" : "/camera";
  if (!allFinite(mv))
    rd.fail(mv_at, "the modelview (camera times transform) is out of float range (GL receives floats)");
  const glm::mat3 mv3f(mv);
  const double det3 = glm::determinant(glm::dmat3(mv3f));
  const glm::mat3 inv3f = glm::inverse(mv3f);
  bool inv_ok = det3 != 0 && std::isfinite(det3);
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) inv_ok = inv_ok && std::isfinite(inv3f[c][r]);
  if (!inv_ok) {
    char det[32];
    std::snprintf(det, sizeof det, "%.3g", det3);
    rd.fail(mv_at, "the modelview's upper 3x3 is singular in float (determinant " + std::string(det) +
                       "): GL transforms normals by its inverse (GL 2.1 §2.11.3)");
  }
  if (!allFinite(proj)) rd.fail(proj_at, "the projection is out of float range (GL receives floats)");
  const glm::dmat4 clip = proj * mv;
  const double det4 = glm::determinant(clip);
  if (!(det4 != 0 && std::isfinite(det4)) || !allFinite(glm::inverse(clip)))
    rd.fail(given_mv && !given_proj ? mv_at : proj_at,
            "projection * modelview is singular: window points cannot be mapped back to the mesh");
}

Scene buildScene(const Reader& rd, const json& root, const std::string& scene_dir,
                 scene_detail::MeshCache& cache) {
  rd.checkKeys(root, "", kTopLevelKeys);
  if (const json* v = field(root, "description")) rd.string(*v, "/description");
  const json* eb = field(root, "colors_8bit");
  const bool eight_bit = eb != nullptr && rd.boolean(*eb, "/colors_8bit");

  Scene s;
  if (const json* img = field(root, "image")) {
    rd.expectObject(*img, "/image");
    rd.checkKeys(*img, "/image", {"width", "height"});
    s.width = readImageSide(rd, *img, "width", s.width);
    s.height = readImageSide(rd, *img, "height", s.height);
  }
  s.mesh = scene_detail::readMesh(rd, root, scene_dir, eight_bit, cache);
  const glm::dmat4 worldFromObject = scene_detail::readTransform(rd, root);
  const scene_detail::Camera cam = scene_detail::readCamera(rd, root, s.mesh, worldFromObject, s.width, s.height);
  // GL receives the modelview as floats (glLoadMatrixf): round the product once.
  s.eyeFromObject = scene_detail::toFloat(cam.eyeFromWorld * worldFromObject);
  s.clipFromEye = cam.clipFromEye;
  checkMatrices(rd, root, s.eyeFromObject, s.clipFromEye);
  scene_detail::readLighting(rd, root, eight_bit, scene_detail::toFloat(cam.eyeFromWorld), worldFromObject, s);
  return s;
}

std::string stemOf(const std::string& path) {
  const std::string stem = fs::path(path).stem().string();
  return stem.empty() ? "scene" : stem;
}

}  // namespace

std::vector<Scene> parseScene(const std::string& json_text, const std::string& path) {
  if (json_text.size() > scene_detail::kMaxSceneFileBytes)
    throw InputError(path, "", "scene file is larger than " + std::to_string(scene_detail::kMaxSceneFileBytes >> 20) +
                                   " MiB (memory cap)");
  json root = scene_detail::parseJsonText(json_text, path);
  const Reader base_rd(path);
  base_rd.expectObject(root, "");
  const std::string scene_dir = sceneDirectory(path);
  scene_detail::MeshCache cache;
  std::vector<Scene> out;
  const json* variants = field(root, "variants");
  if (variants == nullptr) {
    out.push_back(buildScene(base_rd, root, scene_dir, cache));
    out.back().name = stemOf(path);
  } else {
    if (!variants->is_array() || variants->empty())
      base_rd.fail("/variants", "expected a non-empty array of variant objects, got " +
                                    (variants->is_array() ? std::string("an empty array") : scene_detail::typeName(*variants)));
    if (variants->size() > scene_detail::kMaxVariants)
      base_rd.fail("/variants", "at most " + std::to_string(scene_detail::kMaxVariants) + " variants (got " +
                                    std::to_string(variants->size()) + ")");
    json base = root;
    base.erase("variants");
    base_rd.checkKeys(base, "", kTopLevelKeys);  // report base mistakes once, at their own path
    std::set<std::string> names;
    size_t mesh_bytes = 0;
    for (size_t k = 0; k < variants->size(); ++k) {
      const std::string p = child("/variants", k);
      json patch = (*variants)[k];
      base_rd.expectObject(patch, p);
      const json* nv = field(patch, "name");
      if (nv == nullptr) base_rd.fail(p, "missing field 'name'");
      const std::string name = base_rd.string(*nv, child(p, "name"));
      // The name becomes part of file paths (images go to DIR/<stem>/<name>/).
      const bool bad_char = std::any_of(name.begin(), name.end(), [](char c) {
        const auto u = static_cast<unsigned char>(c);
        return u <= 0x20 || u == 0x7F || c == '/' || c == '\\';
      });
      if (name.empty() || name.size() > 100 || bad_char || name == "." || name == "..")
        base_rd.fail(child(p, "name"), "a variant name must be 1 to 100 characters, without '/', '\\', spaces or "
                                       "control characters, and not '.' or '..' (got " + scene_detail::inQuotes(name) + ")");
      if (!names.insert(name).second)
        base_rd.fail(child(p, "name"), "variant name " + scene_detail::inQuotes(name) + " is used twice");
      if (field(patch, "variants")) base_rd.fail(child(p, "variants"), "variants cannot be nested");
      patch.erase("name");
      json merged = base;
      merged.merge_patch(patch);  // RFC 7396: objects merge, null deletes, arrays replace
      const Reader rd(path, &patch, k, name);
      out.push_back(buildScene(rd, merged, scene_dir, cache));
      out.back().name = stemOf(path) + "/" + name;
      mesh_bytes += scene_detail::meshBytes(out.back().mesh);
      if (mesh_bytes > scene_detail::kMaxSceneMeshBytes)
        base_rd.fail(p, "the meshes of variants 0 to " + std::to_string(k) + " need " + std::to_string(mesh_bytes >> 20) +
                            " MiB together, over the limit of " + std::to_string(scene_detail::kMaxSceneMeshBytes >> 20) +
                            " MiB (memory cap: use fewer variants or a smaller mesh)");
    }
  }
  for (Scene& s : out) s.source_path = path;
  return out;
}

std::string sceneDirectory(const std::string& path) {
  fs::path file(path);
  std::error_code ec;
  if (fs::is_symlink(file, ec)) {
    const fs::path target = fs::canonical(file, ec);
    if (!ec) file = target;  // a dangling link fails later, when the file is read
  }
  const fs::path dir = file.parent_path();
  return dir.empty() ? std::string(".") : dir.string();
}

std::vector<Scene> loadSceneFile(const std::string& path) {
  return parseScene(scene_detail::readFileCapped(path, scene_detail::kMaxSceneFileBytes, "scene"), path);
}

std::string variantName(const Scene& scene) {
  const size_t slash = scene.name.rfind('/');
  return slash == std::string::npos ? std::string() : scene.name.substr(slash + 1);
}

}  // namespace glp

namespace glp {

SampleSet sceneSamples(const Scene& scene) {
  const double offset = scene.sample_at_center ? kPixelCentre : kSampleOffset;
  SampleSet s = scene.mesh.point_size > 0
                    ? rasterizePoints(scene.mesh, scene.eyeFromObject, scene.clipFromEye, scene.width, scene.height,
                                      scene.mesh.point_size)
                    : rasterizeSamplesAt(scene.mesh, scene.eyeFromObject, scene.clipFromEye, scene.width,
                                         scene.height, offset, offset, scene.state.front_face_cw);
  applyAttribTypes(scene.state.normal_type, scene.state.color_type, s);
  return s;
}

}  // namespace glp
