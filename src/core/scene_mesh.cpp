// Scene file: mesh, object transform and camera.
#include <cmath>
#include <filesystem>
#include <glm/gtc/matrix_transform.hpp>
#include "core/data_dir.hpp"
#include "core/mesh_io.hpp"
#include "core/scene_parts.hpp"

namespace glp::scene_detail {

namespace fs = std::filesystem;

namespace {

/// "bunny": the shipped scenes/bunny.json, next to the scene, in a sibling
/// scenes/ folder, or in the data directory (core/data_dir.hpp).
std::string findBunny(const std::string& scene_dir) {
  const fs::path candidates[] = {fs::path(scene_dir) / "bunny.json",
                                 fs::path(scene_dir) / ".." / "scenes" / "bunny.json",
                                 fs::path(scene_dir) / ".." / ".." / "scenes" / "bunny.json",
                                 fs::path(dataDir()) / "scenes" / "bunny.json"};
  for (const fs::path& p : candidates) {
    std::error_code ec;
    if (fs::is_regular_file(p, ec)) return p.lexically_normal().string();
  }
  return "";
}

const Mesh& loadCached(const std::string& path, MeshCache& cache) {
  auto it = cache.find(path);
  if (it == cache.end()) it = cache.emplace(path, loadMeshFile(path)).first;
  return it->second;
}

/// A number (every component) or 3/4 numbers (alpha `alpha_default` when 3).
glm::dvec4 readScaleOrColor(const Reader& rd, const json& v, const std::string& ptr, bool eight_bit,
                            double alpha_default) {
  if (v.is_number()) return glm::dvec4(rd.number(v, ptr));
  glm::dvec4 c = rd.color(v, ptr, eight_bit);
  if (v.size() == 3) c.a = alpha_default;
  return c;
}

void applyColors(const Reader& rd, const json& j, bool eight_bit, Mesh& m) {
  if (const json* v = field(j, "colors")) {
    const std::string p = "/mesh/colors";
    if (v->is_array()) {
      m.colors.assign(m.positions.size(), glm::vec4(rd.color(*v, p, eight_bit)));
    } else {
      const std::string mode = rd.choice(*v, p, {"white", "normal", "position"});
      glm::dvec3 lo(HUGE_VAL), hi(-HUGE_VAL);
      for (const glm::vec3& q : m.positions) {
        lo = glm::min(lo, glm::dvec3(q));
        hi = glm::max(hi, glm::dvec3(q));
      }
      m.colors.resize(m.positions.size());
      for (size_t i = 0; i < m.positions.size(); ++i) {
        glm::dvec3 c(1.0);
        if (mode == "normal") {
          const glm::dvec3 n(m.normals[i]);
          const double len = glm::length(n);
          c = len > 0 && std::isfinite(len) ? 0.5 + 0.5 * (n / len) : glm::dvec3(0.5);
        }
        if (mode == "position") {
          const glm::dvec3 ext = hi - lo;
          for (int k = 0; k < 3; ++k) c[k] = ext[k] > 0 ? (m.positions[i][k] - lo[k]) / ext[k] : 0.5;
        }
        m.colors[i] = glm::vec4(glm::vec3(c), 1.0f);
      }
    }
  }
  // c' = c * color_scale + color_offset: makes colours > 1 and < 0 (legal in GL).
  glm::dvec4 scale(1.0), offset(0.0);
  if (const json* v = field(j, "color_scale")) scale = readScaleOrColor(rd, *v, "/mesh/color_scale", false, 1.0);
  if (const json* v = field(j, "color_offset"))
    offset = readScaleOrColor(rd, *v, "/mesh/color_offset", eight_bit, 0.0);
  if (scale == glm::dvec4(1.0) && offset == glm::dvec4(0.0)) return;
  for (glm::vec4& c : m.colors) {
    const glm::dvec4 r = glm::dvec4(c) * scale + offset;
    for (int k = 0; k < 4; ++k) {
      c[k] = float(toFloat(r[k]));
      if (!std::isfinite(c[k]))
        rd.fail(field(j, "color_scale") ? "/mesh/color_scale" : "/mesh/color_offset",
                "a vertex colour times color_scale plus color_offset is out of float range");
    }
  }
}

}  // namespace

Mesh readMesh(const Reader& rd, const json& root, const std::string& scene_dir, bool eight_bit,
              MeshCache& cache) {
  const json* jp = field(root, "mesh");
  if (jp == nullptr) rd.fail("", "missing field 'mesh'");
  const json& j = *jp;
  rd.expectObject(j, "/mesh");
  rd.checkKeys(j, "/mesh", {"type", "level", "path", "normal_length", "colors", "color_scale",
                            "color_offset", "cut_above_z", "size", "from"});
  const json* type_v = field(j, "type");
  if (type_v == nullptr) rd.fail("/mesh", "missing field 'type' (bunny, sphere, plane, file or points)");
  std::string type = rd.choice(*type_v, "/mesh/type", {"bunny", "sphere", "plane", "file", "points"});
  // "points": the vertices of the mesh "from" names (with its other fields), drawn as
  // GL_POINTS of "size" pixels.
  int point_size = 0;
  if (type == "points") {
    const json* sv = field(j, "size");
    if (sv == nullptr) rd.fail("/mesh", "missing field 'size' (the point size in pixels, type 'points')");
    point_size = int(rd.integer(*sv, "/mesh/size", 1, 64));
    type = "sphere";
    if (const json* fv = field(j, "from")) type = rd.choice(*fv, "/mesh/from", {"bunny", "sphere", "plane", "file"});
    if (field(j, "cut_above_z")) rd.fail("/mesh/cut_above_z", "'cut_above_z' cuts triangles; a points mesh has none");
  } else {
    if (field(j, "size")) rd.fail("/mesh/size", "'size' applies to type 'points' only");
    if (field(j, "from")) rd.fail("/mesh/from", "'from' applies to type 'points' only");
  }
  const bool builtin = type == "sphere" || type == "plane";
  if (!builtin && field(j, "level")) rd.fail("/mesh/level", "'level' applies to the sphere and plane only");
  if (type != "file" && field(j, "path")) rd.fail("/mesh/path", "'path' applies to type 'file' only");

  Mesh m;
  if (builtin) {
    int level = type == "sphere" ? 16 : 8;
    if (const json* v = field(j, "level")) {
      if (!v->is_number_integer())
        rd.fail("/mesh/level", "expected an integer level, got " + (v->is_number() ? std::string("a fractional number") : typeName(*v)));
      const bool too_big = v->is_number_unsigned() && v->get<unsigned long long>() > 512;
      if (too_big || v->get<long long>() < 1)
        rd.fail("/mesh/level", "level must be in [1, 512] (got " + v->dump() +
                                   (too_big ? "; memory cap: a level-512 sphere has 2.1M vertices and 4.2M triangles)"
                                            : ")"));
      level = int(v->get<long long>());
    }
    m = type == "sphere" ? makeSphere(level) : makePlane(level);
  } else if (type == "bunny") {
    const std::string path = findBunny(scene_dir);
    if (path.empty()) rd.fail("/mesh/type", "the shipped scenes/bunny.json was not found");
    m = loadCached(path, cache);
  } else {
    const json* pv = field(j, "path");
    if (pv == nullptr) rd.fail("/mesh", "missing field 'path' (type 'file')");
    const std::string given = rd.string(*pv, "/mesh/path");
    if (given.empty()) rd.fail("/mesh/path", "the mesh path is empty");
    if (given.find('\0') != std::string::npos) rd.fail("/mesh/path", "the mesh path contains a NUL character");
    fs::path path = given;
    if (path.is_relative()) path = fs::path(scene_dir) / path;
    const std::string shown = inQuotes(given) + (fs::path(given).is_relative()
                                                     ? " (in " + inQuotes(fs::path(scene_dir).lexically_normal().string()) + ")"
                                                     : std::string());
    std::error_code ec;
    const fs::file_status st = fs::status(path, ec);
    if (ec || !fs::exists(st)) rd.fail("/mesh/path", "mesh file " + shown + " not found");
    if (fs::is_directory(st)) rd.fail("/mesh/path", "mesh file " + shown + " is a directory");
    if (!fs::is_regular_file(st)) rd.fail("/mesh/path", "mesh file " + shown + " is not a regular file");
    std::string ext = path.extension().string();
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (ext != ".json" && ext != ".obj")
      rd.fail("/mesh/path", "mesh file " + shown + ": unknown mesh file type " +
                                (ext.empty() ? std::string("(no extension)") : inQuotes(ext)) + " (expected .json or .obj)");
    m = loadCached(path.lexically_normal().string(), cache);
  }

  if (const json* v = field(j, "cut_above_z")) {
    // Drops triangles whose centroid lies above z: opens the mesh so back faces show.
    const double z = rd.number(*v, "/mesh/cut_above_z");
    std::vector<glm::uvec3> kept;
    for (const glm::uvec3& t : m.triangles)
      if ((double(m.positions[t.x].z) + m.positions[t.y].z + m.positions[t.z].z) / 3 <= z) kept.push_back(t);
    if (kept.empty()) rd.fail("/mesh/cut_above_z", "no triangle is left");
    m.triangles = std::move(kept);
  }
  applyColors(rd, j, eight_bit, m);
  if (const json* v = field(j, "normal_length")) {
    // Deliberately non-unit normals: GL_NORMALIZE and GL_RESCALE_NORMAL then differ.
    const double len = rd.number(*v, "/mesh/normal_length");
    if (!(len > 0)) rd.fail("/mesh/normal_length", "must be > 0 (got " + formatFloat(len) + ")");
    for (glm::vec3& n : m.normals) {
      for (int k = 0; k < 3; ++k) n[k] = float(toFloat(double(n[k]) * len));
      if (!std::isfinite(n.x) || !std::isfinite(n.y) || !std::isfinite(n.z))
        rd.fail("/mesh/normal_length", "a normal times " + formatFloat(len) + " is out of float range");
      if (n == glm::vec3(0)) rd.fail("/mesh/normal_length", "a normal times " + formatFloat(len) + " underflows to zero");
    }
  }
  m.point_size = point_size;
  if (m.positions.size() > kMaxMeshVertices || m.triangles.size() > kMaxMeshTriangles)
    rd.fail("/mesh", "the mesh has " + std::to_string(m.positions.size()) + " vertices and " +
                         std::to_string(m.triangles.size()) + " triangles, over the limit of " +
                         std::to_string(kMaxMeshVertices) + " and " + std::to_string(kMaxMeshTriangles) + " (memory cap)");
  return m;
}

glm::dmat4 readTransform(const Reader& rd, const json& root) {
  const json* jp = field(root, "transform");
  if (jp == nullptr) return glm::dmat4(1.0);
  const json& j = *jp;
  rd.expectObject(j, "/transform");
  rd.checkKeys(j, "/transform", {"scale", "rotate_deg", "translate"});
  glm::dmat4 s(1.0), r(1.0), t(1.0);
  if (const json* v = field(j, "scale"))
    s = glm::scale(glm::dmat4(1.0), v->is_number() ? glm::dvec3(rd.number(*v, "/transform/scale"))
                                                   : rd.vec3(*v, "/transform/scale"));
  if (const json* v = field(j, "rotate_deg")) {
    const glm::dvec4 a = rd.vec4(*v, "/transform/rotate_deg");  // axis x, y, z, angle
    if (glm::length(glm::dvec3(a)) == 0) rd.fail("/transform/rotate_deg", "the rotation axis is zero");
    r = glm::rotate(glm::dmat4(1.0), glm::radians(a.w), glm::dvec3(a));
  }
  if (const json* v = field(j, "translate")) t = glm::translate(glm::dmat4(1.0), rd.vec3(*v, "/transform/translate"));
  return t * r * s;
}

Camera readCamera(const Reader& rd, const json& root, const Mesh& mesh, const glm::dmat4& worldFromObject,
                  int width, int height) {
  static const json kEmpty = json::object();
  const json* jp = field(root, "camera");
  const json& j = jp ? *jp : kEmpty;
  rd.expectObject(j, "/camera");
  rd.checkKeys(j, "/camera", {"eye", "target", "up", "fovy_deg", "near", "far", "modelview", "projection"});
  const bool has_mv = field(j, "modelview") != nullptr, has_proj = field(j, "projection") != nullptr;
  for (const char* k : {"eye", "target", "up"})
    if (has_mv && field(j, k)) rd.fail(child("/camera", k), "give either 'modelview' or eye/target/up, not both");
  for (const char* k : {"fovy_deg", "near", "far"})
    if (has_proj && field(j, k)) rd.fail(child("/camera", k), "give either 'projection' or fovy_deg/near/far, not both");

  glm::dvec3 lo(HUGE_VAL), hi(-HUGE_VAL);
  for (const glm::vec3& p : mesh.positions) {
    const glm::dvec3 w = glm::dvec3(worldFromObject * glm::dvec4(glm::dvec3(p), 1.0));
    lo = glm::min(lo, w);
    hi = glm::max(hi, w);
  }
  const glm::dvec3 centre = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
  const double aspect = double(width) / height;
  double fovy = 30;
  if (const json* v = field(j, "fovy_deg")) {
    fovy = rd.number(*v, "/camera/fovy_deg");
    if (!(fovy > 0 && fovy < 180)) rd.fail("/camera/fovy_deg", "must be in (0,180)");
  }

  Camera cam;
  if (has_mv) {
    cam.eyeFromWorld = rd.mat4(*field(j, "modelview"), "/camera/modelview");
  } else {
    const glm::dvec3 target = field(j, "target") ? rd.vec3(*field(j, "target"), "/camera/target") : centre;
    // Default eye on +z: the bounding box's front face fills 80% of the smaller
    // image dimension: tan(fovy/2) * (d - half.z) * 0.8 = max(half.y, half.x / aspect).
    const double t = std::tan(glm::radians(fovy) / 2);
    double extent = std::max(half.y, half.x / aspect);
    if (extent <= 0) extent = 1;
    const double dist = half.z + extent / (0.8 * t);
    const glm::dvec3 eye = field(j, "eye") ? rd.vec3(*field(j, "eye"), "/camera/eye") : target + glm::dvec3(0, 0, dist);
    const glm::dvec3 up = field(j, "up") ? rd.vec3(*field(j, "up"), "/camera/up") : glm::dvec3(0, 1, 0);
    if (glm::length(target - eye) == 0) rd.fail("/camera", "eye and target coincide");
    if (glm::length(glm::cross(target - eye, up)) == 0) rd.fail("/camera/up", "up is zero or parallel to the view direction");
    cam.eyeFromWorld = glm::lookAt(eye, target, up);
  }

  if (has_proj) {
    cam.clipFromEye = rd.mat4(*field(j, "projection"), "/camera/projection");
  } else {
    // Default near/far bracket the bounding box's depth range in eye space.
    double zmin = HUGE_VAL, zmax = -HUGE_VAL;
    for (int c = 0; c < 8; ++c) {
      const glm::dvec3 corner(c & 1 ? hi.x : lo.x, c & 2 ? hi.y : lo.y, c & 4 ? hi.z : lo.z);
      const double depth = -(cam.eyeFromWorld * glm::dvec4(corner, 1.0)).z;
      zmin = std::min(zmin, depth);
      zmax = std::max(zmax, depth);
    }
    double zfar = zmax > 0 ? 2 * zmax : 100;
    double znear = zmin > 0 ? 0.5 * zmin : 1e-3 * zfar;
    if (const json* v = field(j, "near")) znear = rd.number(*v, "/camera/near");
    if (const json* v = field(j, "far")) zfar = rd.number(*v, "/camera/far");
    if (!(znear > 0)) rd.fail("/camera/near", "must be > 0");
    if (!(zfar > znear)) rd.fail("/camera/far", "must be greater than near");
    cam.clipFromEye = glm::perspective(glm::radians(fovy), aspect, znear, zfar);
  }
  cam.clipFromEye = toFloat(cam.clipFromEye);
  return cam;
}

}  // namespace glp::scene_detail
