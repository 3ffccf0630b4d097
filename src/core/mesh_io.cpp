// Mesh files: the npm `bunny` JSON layout and a strict Wavefront .obj subset.
#include "core/mesh_io.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <unordered_map>
#include "core/errors.hpp"
#include "core/scene_json.hpp"

namespace glp {

namespace {

using scene_detail::child;
using scene_detail::json;
using scene_detail::kMaxMeshTriangles;
using scene_detail::kMaxMeshVertices;
using scene_detail::inQuotes;
using scene_detail::Reader;

bool endsWith(const std::string& s, std::string_view suffix) {
  if (s.size() < suffix.size()) return false;
  for (size_t i = 0; i < suffix.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(s[s.size() - suffix.size() + i])) != suffix[i])
      return false;
  return true;
}

glm::vec3 toVec3(const glm::dvec3& v) { return glm::vec3(v); }

/// Twice the area of triangle t, in double.
double area2(const Mesh& m, const glm::uvec3& t) {
  const glm::dvec3 a(m.positions[t.x]), b(m.positions[t.y]), c(m.positions[t.z]);
  return glm::length(glm::cross(b - a, c - a));
}

bool anyTriangleHasArea(const Mesh& m) {
  for (const glm::uvec3& t : m.triangles) {
    const double a = area2(m, t);
    if (a > 0 && std::isfinite(a)) return true;
  }
  return false;
}

// --- JSON ---------------------------------------------------------------------

Mesh loadJsonMesh(const std::string& text, const std::string& path) {
  const json root = scene_detail::parseJsonText(text, path);
  const Reader rd(path);
  rd.expectObject(root, "");
  rd.checkKeys(root, "", {"positions", "cells", "normals", "colors"});
  if (!root.contains("positions")) rd.fail("", "missing field 'positions'");
  if (!root.contains("cells")) rd.fail("", "missing field 'cells'");
  const json& pos = root["positions"];
  const json& cells = root["cells"];
  if (!pos.is_array()) rd.fail("/positions", "expected an array of [x, y, z] positions, got " + scene_detail::typeName(pos));
  if (!cells.is_array()) rd.fail("/cells", "expected an array of [i, j, k] triangles, got " + scene_detail::typeName(cells));
  if (pos.size() < 3) rd.fail("/positions", "a mesh needs at least 3 positions (got " + std::to_string(pos.size()) + ")");
  if (cells.empty()) rd.fail("/cells", "the mesh has no triangles");
  const size_t n = pos.size();
  if (n > kMaxMeshVertices)
    rd.fail("/positions", std::to_string(n) + " positions, over the limit of " + std::to_string(kMaxMeshVertices) +
                              " (memory cap)");
  if (cells.size() > kMaxMeshTriangles)
    rd.fail("/cells", std::to_string(cells.size()) + " triangles, over the limit of " +
                          std::to_string(kMaxMeshTriangles) + " (memory cap)");
  Mesh m;
  m.positions.reserve(n);
  for (size_t i = 0; i < n; ++i) m.positions.push_back(toVec3(rd.vec3(pos[i], child("/positions", i))));
  m.triangles.reserve(cells.size());
  for (size_t t = 0; t < cells.size(); ++t) {
    const std::string p = child("/cells", t);
    const json& c = cells[t];
    if (!c.is_array() || c.size() != 3)
      rd.fail(p, "expected a triangle [i, j, k] (the layout holds triangles only), got " +
                     (c.is_array() ? "an array of " + std::to_string(c.size()) + " elements" : scene_detail::typeName(c)));
    glm::uvec3 tri;
    for (size_t k = 0; k < 3; ++k) {
      const json& v = c[k];
      const std::string pk = child(p, k);
      if (!v.is_number_integer())
        rd.fail(pk, "expected an integer vertex index, got " +
                        (v.is_number() ? std::string("a fractional number") : scene_detail::typeName(v)));
      if (!v.is_number_unsigned() && v.get<long long>() < 0) rd.fail(pk, "vertex index " + v.dump() + " is negative");
      if (v.get<unsigned long long>() >= n)
        rd.fail(pk, "vertex index " + v.dump() + " out of range (the mesh has " + std::to_string(n) +
                        " positions, 0 to " + std::to_string(n - 1) + ")");
      tri[int(k)] = v.get<unsigned>();
    }
    if (tri.x == tri.y || tri.y == tri.z || tri.x == tri.z)
      rd.fail(p, "degenerate triangle: it names vertex " +
                     std::to_string(tri.x == tri.y || tri.x == tri.z ? tri.x : tri.y) + " twice");
    m.triangles.push_back(tri);
  }
  if (!anyTriangleHasArea(m)) rd.fail("/cells", "degenerate mesh: every triangle has zero area (nothing to draw)");
  if (root.contains("normals")) {
    const json& nr = root["normals"];
    if (!nr.is_array() || nr.size() != n)
      rd.fail("/normals", "expected one normal per position (" + std::to_string(n) + "), got " +
                              (nr.is_array() ? std::to_string(nr.size()) : scene_detail::typeName(nr)));
    for (size_t i = 0; i < n; ++i) {
      m.normals.push_back(toVec3(rd.vec3(nr[i], child("/normals", i))));
      if (m.normals.back() == glm::vec3(0))
        rd.fail(child("/normals", i), "the normal is zero: the lighting equation needs a direction");
    }
  } else {
    computeVertexNormals(m);
  }
  if (root.contains("colors")) {
    const json& cl = root["colors"];
    if (!cl.is_array() || cl.size() != n)
      rd.fail("/colors", "expected one colour per position (" + std::to_string(n) + "), got " +
                             (cl.is_array() ? std::to_string(cl.size()) : scene_detail::typeName(cl)));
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
  /// At the current line; at the column of `tok` when it is a token of that line.
  [[noreturn]] void fail(const std::string& reason, std::string_view tok = {}) const {
    size_t col = 1;
    if (tok.data() != nullptr && tok.data() >= line_text_.data() &&
        tok.data() <= line_text_.data() + line_text_.size())
      col = size_t(tok.data() - line_text_.data()) + 1;
    throw InputError(path_, "line " + std::to_string(line_) + ", column " + std::to_string(col),
                     scene_detail::printable(reason, 2000));
  }
  [[noreturn]] void failAtEnd(const std::string& reason) const {
    throw InputError(path_, "end of file (line " + std::to_string(std::max<size_t>(line_, 1)) + ")", reason);
  }
  double number(std::string_view tok) const;
  long index(std::string_view tok, size_t count, const char* what) const;
  void face(const std::vector<std::string_view>& toks);

  std::string path_;
  size_t line_ = 0;
  std::string_view line_text_;
  std::vector<glm::vec3> v_, vn_;
  std::vector<glm::vec4> vc_;  // "v x y z r g b" colours, all or none
  int faces_with_normals_ = -1;  // -1 unknown, else 0/1 for every face
  std::unordered_map<uint64_t, unsigned> corner_index_;
  std::vector<long> face_v_;  // position indices of the face being read
  Mesh mesh_;
};

double ObjParser::number(std::string_view tok) const {
  std::string_view t = tok;
  if (!t.empty() && t[0] == '+') t.remove_prefix(1);
  double x = 0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), x);
  if (ec == std::errc::result_out_of_range && end == t.data() + t.size())
    fail(inQuotes(tok) + " is out of float range", tok);
  if (ec != std::errc() || end != t.data() + t.size() || t.empty()) fail(inQuotes(tok) + " is not a number", tok);
  if (!std::isfinite(x)) fail(inQuotes(tok) + " is not a finite number", tok);
  const double f = scene_detail::toFloat(x);
  if (!std::isfinite(f)) fail(inQuotes(tok) + " is out of float range (GL receives floats)", tok);
  return f;
}

long ObjParser::index(std::string_view tok, size_t count, const char* what) const {
  long i = 0;
  const auto [end, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), i);
  if (ec != std::errc() || end != tok.data() + tok.size() || i == 0 || tok.empty())
    fail(std::string("bad ") + what + " index " + inQuotes(tok) + " (OBJ indices start at 1; negative ones count back)",
         tok);
  // negative: relative to the end (i >= LONG_MIN + 1 here, as -i would overflow otherwise)
  if (i < -long(count) || i > long(count))
    fail(std::string(what) + " index " + std::string(tok) + " refers to no " + what + " defined so far (" +
             std::to_string(count) + ")",
         tok);
  return i > 0 ? i - 1 : long(count) + i;
}

void ObjParser::face(const std::vector<std::string_view>& toks) {
  if (toks.size() < 4) fail("a face needs at least 3 vertices (got " + std::to_string(toks.size() - 1) + ")");
  std::vector<unsigned> corners;
  face_v_.clear();
  for (size_t k = 1; k < toks.size(); ++k) {
    const std::string_view ref = toks[k];
    const size_t s1 = ref.find('/');
    const long vi = index(ref.substr(0, s1), v_.size(), "vertex");
    long ni = -1;
    if (s1 != std::string_view::npos) {
      const size_t s2 = ref.find('/', s1 + 1);
      if (s2 != std::string_view::npos) {
        const std::string_view nt = ref.substr(s2 + 1);
        if (nt.empty()) fail("bad face vertex " + inQuotes(ref) + " (expected v, v/t, v/t/n or v//n)", ref);
        ni = index(nt, vn_.size(), "normal");
      }
    }
    const int has = ni >= 0 ? 1 : 0;
    if (faces_with_normals_ == -1) faces_with_normals_ = has;
    if (faces_with_normals_ != has) fail("either every face vertex names a normal (v//n) or none does", ref);
    // One output vertex per distinct (position, normal) pair.
    const uint64_t key = (uint64_t(vi) << 32) | uint64_t(uint32_t(ni));
    auto [it, inserted] = corner_index_.try_emplace(key, unsigned(mesh_.positions.size()));
    if (inserted) {
      if (mesh_.positions.size() >= kMaxMeshVertices)
        fail("more than " + std::to_string(kMaxMeshVertices) + " distinct face vertices (memory cap)", ref);
      mesh_.positions.push_back(v_[size_t(vi)]);
      if (ni >= 0) mesh_.normals.push_back(vn_[size_t(ni)]);
      mesh_.colors.push_back(vc_.empty() ? glm::vec4(1) : vc_[size_t(vi)]);
    }
    if (toks.size() <= 17) {  // small faces (all but odd files): name the repeated corner
      for (long w : face_v_)
        if (w == vi) fail("degenerate face: vertex " + inQuotes(ref) + " repeats an earlier corner's vertex", ref);
    }
    face_v_.push_back(vi);
    corners.push_back(it->second);
  }
  if (toks.size() > 17) {
    std::sort(face_v_.begin(), face_v_.end());
    if (std::adjacent_find(face_v_.begin(), face_v_.end()) != face_v_.end())
      fail("degenerate face: a vertex is named twice");
  }
  if (mesh_.triangles.size() + corners.size() - 2 > kMaxMeshTriangles)
    fail("more than " + std::to_string(kMaxMeshTriangles) + " triangles (memory cap)");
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
  size_t pos = 0;
  std::vector<std::string_view> toks;
  while (pos < text.size()) {
    size_t eol = text.find('\n', pos);
    if (eol == std::string::npos) eol = text.size();
    ++line_;
    line_text_ = std::string_view(text).substr(pos, eol - pos);
    pos = eol + 1;
    std::string_view s = line_text_;
    if (const size_t hash = s.find('#'); hash != std::string_view::npos) s = s.substr(0, hash);
    toks.clear();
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
    if (toks.back() == "\\") fail("line continuation is not supported", toks.back());
    if (kw == "v") {
      if (toks.size() != 4 && toks.size() != 5 && toks.size() != 7)
        fail("'v' takes x y z, x y z w or x y z r g b (got " + std::to_string(toks.size() - 1) + " numbers)");
      if (v_.size() >= kMaxMeshVertices)
        fail("more than " + std::to_string(kMaxMeshVertices) + " vertices (memory cap)", kw);
      v_.emplace_back(number(toks[1]), number(toks[2]), number(toks[3]));
      if (toks.size() == 5 && number(toks[4]) != 1) fail("homogeneous vertex with w != 1 is not supported", toks[4]);
      if (toks.size() == 7) {
        if (vc_.size() + 1 != v_.size()) fail("vertex colours are given for some vertices only");
        vc_.emplace_back(number(toks[4]), number(toks[5]), number(toks[6]), 1.0);
      } else if (!vc_.empty()) {
        fail("vertex colours are given for some vertices only");
      }
    } else if (kw == "vn") {
      if (toks.size() != 4) fail("'vn' takes 3 numbers (got " + std::to_string(toks.size() - 1) + ")");
      if (vn_.size() >= kMaxMeshVertices)
        fail("more than " + std::to_string(kMaxMeshVertices) + " normals (memory cap)", kw);
      vn_.emplace_back(number(toks[1]), number(toks[2]), number(toks[3]));
      if (vn_.back() == glm::vec3(0)) fail("the normal is zero: the lighting equation needs a direction", toks[1]);
    } else if (kw == "f") {
      face(toks);
    } else if (kw == "vt" || kw == "o" || kw == "g" || kw == "s" || kw == "usemtl" || kw == "mtllib") {
      // texture coordinates, names, smoothing groups and materials do not affect lighting
    } else if (kw == "l" || kw == "p" || kw == "vp" || kw == "curv" || kw == "surf") {
      fail("unsupported statement " + inQuotes(kw) + ": only triangles and convex polygons ('f') are drawn", kw);
    } else {
      fail("unsupported statement " + inQuotes(kw) + " (expected v, vn, vt, f, o, g, s, usemtl or mtllib)", kw);
    }
  }
  if (v_.empty()) failAtEnd("no vertices ('v'): the mesh is empty");
  if (mesh_.triangles.empty()) failAtEnd("no faces ('f'): the mesh is empty");
  if (!anyTriangleHasArea(mesh_)) failAtEnd("degenerate mesh: every face has zero area (nothing to draw)");
  if (faces_with_normals_ != 1) computeVertexNormals(mesh_);
  return std::move(mesh_);
}

}  // namespace

Mesh scene_detail::parseMeshText(const std::string& text, const std::string& path) {
  if (endsWith(path, ".json")) return loadJsonMesh(text, path);
  if (endsWith(path, ".obj")) {
    // Binary data (a NUL, or bytes that are not UTF-8) would only give odd statements.
    for (size_t i = 0; i < text.size(); ++i) {
      if (text[i] == '\0') {
        const size_t line = size_t(std::count(text.begin(), text.begin() + long(i), '\n')) + 1;
        const size_t bol = text.rfind('\n', i);
        const size_t col = bol == std::string::npos ? i + 1 : i - bol;
        throw InputError(path, "line " + std::to_string(line) + ", column " + std::to_string(col),
                         "binary data, not OBJ text: a NUL byte");
      }
    }
    return ObjParser(path).parse(text);
  }
  throw InputError(path, "", "unknown mesh file type (expected .json or .obj)");
}

Mesh loadMeshFile(const std::string& path) {
  if (!endsWith(path, ".json") && !endsWith(path, ".obj"))
    throw InputError(path, "", "unknown mesh file type (expected .json or .obj)");
  return scene_detail::parseMeshText(scene_detail::readFileCapped(path, scene_detail::kMaxMeshFileBytes, "mesh"), path);
}

}  // namespace glp
