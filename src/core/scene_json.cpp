#include "scene_json.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace glp::scene_detail {

namespace {

/// 1-based line and column of the byte at 0-based `offset`.
std::string lineColumn(const std::string& text, size_t offset) {
  offset = std::min(offset, text.size());
  size_t line = 1, col = 1;
  for (size_t i = 0; i < offset; ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(col);
}

/// nlohmann's message without its "[json.exception...] parse error at ...: " prefix.
std::string stripPrefix(const std::string& what) {
  const size_t bracket = what.find("] ");
  std::string s = bracket == std::string::npos ? what : what.substr(bracket + 2);
  if (s.rfind("parse error", 0) == 0) {
    const size_t colon = s.find(": ");
    if (colon != std::string::npos) s = s.substr(colon + 2);
  }
  return s;
}

size_t editDistance(std::string_view a, std::string_view b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

}  // namespace

json parseJsonText(const std::string& text, const std::string& file) {
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    // e.byte is the 1-based index of the last character read.
    throw InputError(file, lineColumn(text, e.byte == 0 ? 0 : e.byte - 1), stripPrefix(e.what()));
  } catch (const json::exception& e) {
    // Number overflow (1e999) carries no position: locate the literal it quotes.
    std::string msg = stripPrefix(e.what()), where;
    const size_t q1 = msg.find('\''), q2 = msg.rfind('\'');
    if (q1 != std::string::npos && q2 > q1) {
      const size_t at = text.find(msg.substr(q1 + 1, q2 - q1 - 1));
      if (at != std::string::npos) where = lineColumn(text, at);
    }
    throw InputError(file, where, msg + " (GL takes finite floats)");
  }
}

std::string child(const std::string& ptr, std::string_view key) {
  std::string out = ptr + "/";
  for (char c : key) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
}

std::string child(const std::string& ptr, size_t index) { return ptr + "/" + std::to_string(index); }

std::string nearestName(std::string_view name, const std::vector<std::string_view>& known) {
  std::string best;
  size_t best_d = std::max<size_t>(2, name.size() / 3) + 1;  // only close names are offered
  for (std::string_view k : known) {
    const size_t d = editDistance(name, k);
    if (d < best_d) {
      best_d = d;
      best = std::string(k);
    }
  }
  return best;
}

std::string typeName(const json& v) {
  switch (v.type()) {
    case json::value_t::null: return "null";
    case json::value_t::object: return "an object";
    case json::value_t::array: return "an array";
    case json::value_t::string: return "a string";
    case json::value_t::boolean: return "a boolean";
    case json::value_t::number_integer:
    case json::value_t::number_unsigned:
    case json::value_t::number_float: return "a number";
    default: return "an unsupported value";
  }
}

glm::dmat4 toFloat(const glm::dmat4& m) {
  glm::dmat4 r;
  for (int c = 0; c < 4; ++c)
    for (int k = 0; k < 4; ++k) r[c][k] = toFloat(m[c][k]);
  return r;
}

void Reader::fail(const std::string& ptr, const std::string& reason) const {
  if (patch_ == nullptr) throw InputError(file_, ptr, reason);
  bool in_patch = false;
  try {
    in_patch = !ptr.empty() && patch_->contains(json::json_pointer(ptr));
  } catch (const json::exception&) {
    in_patch = false;
  }
  const std::string where = in_patch ? "/variants/" + std::to_string(variant_index_) + ptr
                                     : (ptr.empty() ? "/" : ptr);
  throw InputError(file_, where + " (variant '" + variant_name_ + "')", reason);
}

void Reader::checkKeys(const json& obj, const std::string& ptr,
                       const std::vector<std::string_view>& known) const {
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    const std::string& key = it.key();
    if (std::find(known.begin(), known.end(), key) != known.end()) continue;
    const std::string near = nearestName(key, known);
    std::string reason = "unknown field '" + key + "'";
    if (!near.empty()) {
      reason += " (did you mean '" + near + "'?)";
    } else {
      reason += " (known fields:";
      for (std::string_view k : known) reason += " " + std::string(k);
      reason += ")";
    }
    fail(child(ptr, key), reason);
  }
}

void Reader::expectObject(const json& v, const std::string& ptr) const {
  if (!v.is_object()) fail(ptr, "expected an object, got " + typeName(v));
}

void Reader::expectArray(const json& v, const std::string& ptr, size_t min_size,
                         size_t max_size) const {
  auto count = [](size_t lo, size_t hi) {
    return lo == hi ? std::to_string(lo) : std::to_string(lo) + " to " + std::to_string(hi);
  };
  if (!v.is_array()) fail(ptr, "expected an array of " + count(min_size, max_size) + " elements, got " + typeName(v));
  if (v.size() < min_size || v.size() > max_size)
    fail(ptr, "expected " + count(min_size, max_size) + " elements, got " + std::to_string(v.size()));
}

double Reader::number(const json& v, const std::string& ptr) const {
  if (!v.is_number()) fail(ptr, "expected a number, got " + typeName(v));
  const double x = v.get<double>();
  if (!std::isfinite(x)) fail(ptr, "must be finite");
  const double f = toFloat(x);
  if (!std::isfinite(f)) fail(ptr, "out of float range (GL receives floats)");
  return f;
}

double Reader::numberIn(const json& v, const std::string& ptr, double lo, double hi,
                        const std::string& rule) const {
  const double x = number(v, ptr);
  if (x < lo || x > hi) {
    std::ostringstream os;
    os << rule << " (got " << x << ")";
    fail(ptr, os.str());
  }
  return x;
}

long long Reader::integer(const json& v, const std::string& ptr, long long lo, long long hi) const {
  if (!v.is_number_integer())
    fail(ptr, "expected an integer, got " + (v.is_number() ? std::string("a fractional number") : typeName(v)));
  const std::string range = "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "] (got " + v.dump() + ")";
  if (v.is_number_unsigned() && v.get<unsigned long long>() > static_cast<unsigned long long>(hi)) fail(ptr, range);
  const long long x = v.get<long long>();
  if (x < lo || x > hi) fail(ptr, range);
  return x;
}

bool Reader::boolean(const json& v, const std::string& ptr) const {
  if (!v.is_boolean()) fail(ptr, "expected true or false, got " + typeName(v));
  return v.get<bool>();
}

std::string Reader::string(const json& v, const std::string& ptr) const {
  if (!v.is_string()) fail(ptr, "expected a string, got " + typeName(v));
  return v.get<std::string>();
}

std::string Reader::choice(const json& v, const std::string& ptr,
                           const std::vector<std::string_view>& choices) const {
  const std::string s = string(v, ptr);
  if (std::find(choices.begin(), choices.end(), s) != choices.end()) return s;
  std::string reason = "'" + s + "' is not one of:";
  for (std::string_view c : choices) reason += " '" + std::string(c) + "'";
  const std::string near = nearestName(s, choices);
  if (!near.empty()) reason += " (did you mean '" + near + "'?)";
  fail(ptr, reason);
}

glm::dvec3 Reader::vec3(const json& v, const std::string& ptr) const {
  expectArray(v, ptr, 3, 3);
  return {number(v[0], child(ptr, 0)), number(v[1], child(ptr, 1)), number(v[2], child(ptr, 2))};
}

glm::dvec4 Reader::vec4(const json& v, const std::string& ptr) const {
  expectArray(v, ptr, 4, 4);
  glm::dvec4 r;
  for (int i = 0; i < 4; ++i) r[i] = number(v[i], child(ptr, size_t(i)));
  return r;
}

glm::dvec4 Reader::color(const json& v, const std::string& ptr, bool eight_bit) const {
  expectArray(v, ptr, 3, 4);
  glm::dvec4 r(0, 0, 0, eight_bit ? 255 : 1);
  for (size_t i = 0; i < v.size(); ++i) {
    const std::string p = child(ptr, i);
    if (!v[i].is_number()) fail(p, "expected a number, got " + typeName(v[i]));
    r[int(i)] = v[i].get<double>();
    if (!std::isfinite(r[int(i)])) fail(p, "must be finite");
  }
  // Divide in double, then round once: GL receives float(v / 255).
  if (eight_bit) r /= 255.0;
  for (int i = 0; i < 4; ++i) {
    r[i] = toFloat(r[i]);
    if (!std::isfinite(r[i])) fail(child(ptr, size_t(i)), "out of float range (GL receives floats)");
  }
  return r;
}

glm::dmat4 Reader::mat4(const json& v, const std::string& ptr) const {
  expectArray(v, ptr, 16, 16);
  glm::dmat4 m;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) m[c][r] = number(v[size_t(c * 4 + r)], child(ptr, size_t(c * 4 + r)));
  return m;
}

}  // namespace glp::scene_detail
