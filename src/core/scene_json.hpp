// Strict, typed reading of JSON values for scene and mesh files (internal to
// glparity_core). Every accessor validates type and finiteness, rounds numbers to
// float (GL receives floats) and throws InputError naming the file and the JSON
// pointer of the offending value.
#pragma once
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>
#include <glm/glm.hpp>
#include <nlohmann/json.hpp>
#include "errors.hpp"

namespace glp::scene_detail {

using nlohmann::json;

/// Parses JSON text; syntax errors become InputError(file, "line L, column C", why).
json parseJsonText(const std::string& text, const std::string& file);

/// `ptr` + "/" + key, with JSON-pointer escaping of '~' and '/'.
std::string child(const std::string& ptr, std::string_view key);
std::string child(const std::string& ptr, size_t index);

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

/// Rounds to float and back: the value GL receives.
inline double toFloat(double x) { return double(float(x)); }
glm::dmat4 toFloat(const glm::dmat4& m);

}  // namespace glp::scene_detail
