// Mesh files: the npm `bunny` JSON layout and a strict Wavefront .obj subset.
#include "mesh_io.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <unordered_map>
#include "errors.hpp"
#include "scene_json.hpp"

namespace glp {

namespace {

using scene_detail::child;
using scene_detail::json;
using scene_detail::Reader;

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open mesh file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool endsWith(const std::string& s, std::string_view suffix) {
  if (s.size() < suffix.size()) return false;
  for (size_t i = 0; i < suffix.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(s[s.size() - suffix.size() + i])) != suffix[i])
      return false;
  return true;
}

glm::vec3 toVec3(const glm::dvec3& v) { return glm::vec3(v); }

// --- JSON ---------------------------------------------------------------------

Mesh loadJsonMesh(const std::string& path) {
  const json root = scene_detail::parseJsonText(readFile(path), path);
  const Reader rd(path);
  rd.expectObject(root, "");
  rd.checkKeys(root, "", {"positions", "cells", "normals", "colors"});
  if (!root.contains("positions")) rd.fail("", "missing field 'positions'");
  if (!root.contains("cells")) rd.fail("", "missing field 'cells'");
  const json& pos = root["positions"];
  const json& cells = root["cells"];
  rd.expectArray(pos, "/positions", 1, SIZE_MAX);
  rd.expectArray(cells, "/cells", 1, SIZE_MAX);
  Mesh m;
  const size_t n = pos.size();
  if (n > size_t(UINT32_MAX)) rd.fail("/positions", "too many positions");
  m.positions.reserve(n);
  for (size_t i = 0; i < n; ++i) m.positions.push_back(toVec3(rd.vec3(pos[i], child("/positions", i))));
  m.triangles.reserve(cells.size());
  for (size_t t = 0; t < cells.size(); ++t) {
    const std::string p = child("/cells", t);
    rd.expectArray(cells[t], p, 3, 3);  // the npm layout holds triangles only
    glm::uvec3 tri;
    for (size_t k = 0; k < 3; ++k) {
      const json& v = cells[t][k];
      const std::string pk = child(p, k);
      if (!v.is_number_integer()) rd.fail(pk, "expected an integer vertex index, got " + scene_detail::typeName(v));
      if (v.is_number_integer() && !v.is_number_unsigned() && v.get<long long>() < 0)
        rd.fail(pk, "vertex index " + v.dump() + " is negative");
      if (v.get<unsigned long long>() >= n)
        rd.fail(pk, "vertex index " + v.dump() + " out of range (the mesh has " + std::to_string(n) + " positions)");
      tri[int(k)] = v.get<unsigned>();
    }
    m.triangles.push_back(tri);
  }
  if (root.contains("normals")) {
    const json& nr = root["normals"];
    rd.expectArray(nr, "/normals", n, n);
    for (size_t i = 0; i < n; ++i) m.normals.push_back(toVec3(rd.vec3(nr[i], child("/normals", i))));
  } else {
    computeVertexNormals(m);
  }
  if (root.contains("colors")) {
    const json& cl = root["colors"];
    rd.expectArray(cl, "/colors", n, n);
    for (size_t i = 0; i < n; ++i) m.colors.emplace_back(rd.color(cl[i], child("/colors", i), false));
  } else {
    m.colors.assign(n, glm::vec4(1));
  }
  return m;
}

// --- OBJ ----------------------------------------------------------------------

class ObjParser {
 public:
  explicit ObjParser(std::string path) : path_(std::move(path)) {}
  Mesh parse(const std::string& text);

 private:
  [[noreturn]] void fail(const std::string& reason) const {
    throw InputError(path_, "line " + std::to_string(line_), reason);
  }
  double number(std::string_view tok) const;
  long index(std::string_view tok, size_t count, const char* what) const;
  void face(const std::vector<std::string_view>& toks);

  std::string path_;
  size_t line_ = 0;
  std::vector<glm::vec3> v_, vn_;
  std::vector<glm::vec4> vc_;  // "v x y z r g b" colours, all or none
  int faces_with_normals_ = -1;  // -1 unknown, else 0/1 for every face
  std::unordered_map<uint64_t, unsigned> corner_index_;
  Mesh mesh_;
};

double ObjParser::number(std::string_view tok) const {
  double x = 0;
  const auto [end, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), x);
  if (ec != std::errc() || end != tok.data() + tok.size()) fail("'" + std::string(tok) + "' is not a number");
  if (!std::isfinite(float(x))) fail("'" + std::string(tok) + "' is not a finite float");
  return double(float(x));
}

long ObjParser::index(std::string_view tok, size_t count, const char* what) const {
  long i = 0;
  const auto [end, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), i);
  if (ec != std::errc() || end != tok.data() + tok.size() || i == 0)
    fail(std::string("bad ") + what + " index '" + std::string(tok) + "'");
  const long resolved = i > 0 ? i - 1 : long(count) + i;  // negative: relative to the end
  if (resolved < 0 || resolved >= long(count))
    fail(std::string(what) + " index " + std::string(tok) + " refers to no " + what + " defined so far (" +
         std::to_string(count) + ")");
  return resolved;
}

void ObjParser::face(const std::vector<std::string_view>& toks) {
  if (toks.size() < 4) fail("a face needs at least 3 vertices");
  std::vector<unsigned> corners;
  for (size_t k = 1; k < toks.size(); ++k) {
    const std::string_view ref = toks[k];
    const size_t s1 = ref.find('/');
    const long vi = index(ref.substr(0, s1), v_.size(), "vertex");
    long ni = -1;
    if (s1 != std::string_view::npos) {
      const size_t s2 = ref.find('/', s1 + 1);
      if (s2 != std::string_view::npos) {
        const std::string_view nt = ref.substr(s2 + 1);
        if (nt.empty()) fail("bad face vertex '" + std::string(ref) + "'");
        ni = index(nt, vn_.size(), "normal");
      }
    }
    const int has = ni >= 0 ? 1 : 0;
    if (faces_with_normals_ == -1) faces_with_normals_ = has;
    if (faces_with_normals_ != has) fail("either every face vertex names a normal (v//n) or none does");
    // One output vertex per distinct (position, normal) pair.
    const uint64_t key = (uint64_t(vi) << 32) | uint64_t(uint32_t(ni));
    auto [it, inserted] = corner_index_.try_emplace(key, unsigned(mesh_.positions.size()));
    if (inserted) {
      mesh_.positions.push_back(v_[size_t(vi)]);
      if (ni >= 0) mesh_.normals.push_back(vn_[size_t(ni)]);
      mesh_.colors.push_back(vc_.empty() ? glm::vec4(1) : vc_[size_t(vi)]);
    }
    corners.push_back(it->second);
  }
  // Fan triangulation is right only for convex polygons: every fan triangle must
  // turn the same way as the polygon's Newell normal.
  glm::dvec3 newell(0);
  for (size_t i = 0; i < corners.size(); ++i) {
    const glm::dvec3 a(mesh_.positions[corners[i]]), b(mesh_.positions[corners[(i + 1) % corners.size()]]);
    newell += glm::dvec3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
  }
  for (size_t i = 1; i + 1 < corners.size(); ++i) {
    if (corners.size() > 3) {
      const glm::dvec3 a(mesh_.positions[corners[0]]), b(mesh_.positions[corners[i]]),
          c(mesh_.positions[corners[i + 1]]);
      if (glm::dot(glm::cross(b - a, c - a), newell) < 0)
        fail("polygon is not convex (only convex polygons are triangulated)");
    }
    mesh_.triangles.emplace_back(corners[0], corners[i], corners[i + 1]);
  }
}

Mesh ObjParser::parse(const std::string& text) {
  std::istringstream in(text);
  std::string raw;
  while (std::getline(in, raw)) {
    ++line_;
    std::string_view s(raw);
    if (const size_t hash = s.find('#'); hash != std::string_view::npos) s = s.substr(0, hash);
    std::vector<std::string_view> toks;
    size_t i = 0;
    while (i < s.size()) {
      while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
      size_t j = i;
      while (j < s.size() && !std::isspace(static_cast<unsigned char>(s[j]))) ++j;
      if (j > i) toks.push_back(s.substr(i, j - i));
      i = j;
    }
    if (toks.empty()) continue;
    const std::string_view kw = toks[0];
    if (toks.back() == "\\") fail("line continuation is not supported");
    if (kw == "v") {
      if (toks.size() != 4 && toks.size() != 5 && toks.size() != 7)
        fail("'v' takes x y z, x y z w or x y z r g b");
      v_.emplace_back(number(toks[1]), number(toks[2]), number(toks[3]));
      if (toks.size() == 5 && number(toks[4]) != 1) fail("homogeneous vertex with w != 1 is not supported");
      if (toks.size() == 7) {
        if (vc_.size() + 1 != v_.size()) fail("vertex colours are given for some vertices only");
        vc_.emplace_back(number(toks[4]), number(toks[5]), number(toks[6]), 1.0);
      } else if (!vc_.empty()) {
        fail("vertex colours are given for some vertices only");
      }
    } else if (kw == "vn") {
      if (toks.size() != 4) fail("'vn' takes 3 numbers");
      vn_.emplace_back(number(toks[1]), number(toks[2]), number(toks[3]));
    } else if (kw == "f") {
      face(toks);
    } else if (kw == "vt" || kw == "o" || kw == "g" || kw == "s" || kw == "usemtl" || kw == "mtllib") {
      // texture coordinates, names, smoothing groups and materials do not affect lighting
    } else {
      fail("unsupported statement '" + std::string(kw) + "'");
    }
  }
  if (v_.empty()) throw InputError(path_, "", "no vertices ('v')");
  if (mesh_.triangles.empty()) throw InputError(path_, "", "no faces ('f')");
  if (faces_with_normals_ != 1) computeVertexNormals(mesh_);
  return std::move(mesh_);
}

}  // namespace

Mesh loadMeshFile(const std::string& path) {
  if (endsWith(path, ".json")) return loadJsonMesh(path);
  if (endsWith(path, ".obj")) return ObjParser(path).parse(readFile(path));
  throw InputError(path, "", "unknown mesh file type (expected .json or .obj)");
}

}  // namespace glp
