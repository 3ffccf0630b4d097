// Strict, typed reading of JSON values for scene and mesh files (internal to
// glparity_core). Every accessor validates type and finiteness, rounds numbers to
// float (GL receives floats) and throws InputError naming the file and the JSON
// pointer of the offending value.
#pragma once
#include <cmath>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>
#include <glm/glm.hpp>
#include <nlohmann/json.hpp>
#include "core/errors.hpp"
#include "reference/mesh.hpp"

namespace glp::scene_detail {

using nlohmann::json;

// ---- limits (memory caps; every one is refused with InputError saying so) -----
inline constexpr size_t kMaxSceneFileBytes = size_t(16) << 20;   // 16 MiB of JSON
inline constexpr size_t kMaxMeshFileBytes = size_t(128) << 20;   // 128 MiB (.json or .obj)
inline constexpr int kMaxJsonDepth = 32;                         // scene files need 6
inline constexpr int kMaxImageSide = 4096;                       // so width*height <= 4096^2
inline constexpr size_t kMaxMeshVertices = size_t(1) << 22;      // 4M (sphere level 512: 2.1M)
inline constexpr size_t kMaxMeshTriangles = size_t(1) << 23;     // 8M (sphere level 512: 4.2M)
inline constexpr size_t kMaxVariants = 1024;
inline constexpr size_t kMaxSceneMeshBytes = size_t(512) << 20;  // all variants' meshes together

/// `s` fit for a message: control characters and bytes that are not UTF-8 become
/// \xNN, and text past `max_bytes` is cut off with "...".
std::string printable(std::string_view s, size_t max_bytes = 200);
/// The shortest text that reads back as float(x) (x within float range).
std::string formatFloat(double x);
/// "'" + printable(s, 64) + "'".
std::string inQuotes(std::string_view s);

/// The whole file, refusing directories, special files and files over `max_bytes`
/// (`what` is "scene" or "mesh"). Throws InputError.
std::string readFileCapped(const std::string& path, size_t max_bytes, const char* what);

/// Parses JSON text; syntax errors become InputError(file, "line L, column C", why).
/// Also refuses binary data (NUL bytes, bytes that are not UTF-8), nesting deeper than
/// kMaxJsonDepth and duplicate keys in one object, each at its line and column.
json parseJsonText(const std::string& text, const std::string& file);

/// A mesh file's text, parsed by the loader its extension names (.json or .obj);
/// `path` is used for messages. loadMeshFile() = readFileCapped + this.
Mesh parseMeshText(const std::string& text, const std::string& path);

/// Approximate bytes a mesh occupies (for the memory caps).
inline size_t meshBytes(const Mesh& m) {
  return m.positions.size() * (sizeof(glm::vec3) * 2 + sizeof(glm::vec4)) +
         m.triangles.size() * sizeof(glm::uvec3);
}

/// `ptr` + "/" + key, with JSON-pointer escaping of '~' and '/'.
std::string child(const std::string& ptr, std::string_view key);
std::string child(const std::string& ptr, size_t index);

/// The Levenshtein distance of `a` and `b`: the fewest one-character insertions, deletions
/// and substitutions that turn one into the other.
size_t editDistance(std::string_view a, std::string_view b);

/// The known name nearest to `name` (edit distance), or "" when none is close.
std::string nearestName(std::string_view name, const std::vector<std::string_view>& known);

/// Names a JSON type for messages ("a string", "an array", ...).
std::string typeName(const json& v);

/// Where errors are reported. For a scene variant the merged object is read but a
/// value that came from the variant's patch is reported at /variants/<k>/...
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}
  Reader(std::string file, const json* patch, size_t variant_index, std::string variant_name)
      : file_(std::move(file)), patch_(patch), variant_index_(variant_index),
        variant_name_(std::move(variant_name)) {}

  const std::string& file() const { return file_; }
  [[noreturn]] void fail(const std::string& ptr, const std::string& reason) const;

  /// Refuses keys of `obj` that are not in `known`, suggesting the nearest name.
  void checkKeys(const json& obj, const std::string& ptr,
                 const std::vector<std::string_view>& known) const;
  void expectObject(const json& v, const std::string& ptr) const;
  void expectArray(const json& v, const std::string& ptr, size_t min_size, size_t max_size) const;

  /// A finite number, rounded to float: double(float(x)).
  double number(const json& v, const std::string& ptr) const;
  double numberIn(const json& v, const std::string& ptr, double lo, double hi,
                  const std::string& rule) const;
  long long integer(const json& v, const std::string& ptr, long long lo, long long hi) const;
  bool boolean(const json& v, const std::string& ptr) const;
  std::string string(const json& v, const std::string& ptr) const;
  /// One of `choices`; the message lists them.
  std::string choice(const json& v, const std::string& ptr,
                     const std::vector<std::string_view>& choices) const;
  glm::dvec3 vec3(const json& v, const std::string& ptr) const;
  glm::dvec4 vec4(const json& v, const std::string& ptr) const;
  /// 3 or 4 numbers; alpha defaults to 1. With `eight_bit` every component is
  /// divided by 255 (in double, then rounded to float).
  glm::dvec4 color(const json& v, const std::string& ptr, bool eight_bit) const;
  /// 16 numbers, column-major (the layout glLoadMatrixf takes).
  glm::dmat4 mat4(const json& v, const std::string& ptr) const;

 private:
  std::string file_;
  const json* patch_ = nullptr;
  size_t variant_index_ = 0;
  std::string variant_name_;
};

/// Rounds to float and back: the value GL receives. Values beyond float's range
/// become +-infinity (without the undefined double-to-float conversion).
inline double toFloat(double x) {
  if (x >= 0x1.ffffffp+127) return HUGE_VAL;  // the midpoint above FLT_MAX rounds to inf
  if (x <= -0x1.ffffffp+127) return -HUGE_VAL;
  return double(float(x));                    // NaN stays NaN
}
glm::dmat4 toFloat(const glm::dmat4& m);

}  // namespace glp::scene_detail
