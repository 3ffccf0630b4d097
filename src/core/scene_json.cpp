#include "core/scene_json.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace glp::scene_detail {

namespace fs = std::filesystem;

namespace {

/// Length of the valid UTF-8 sequence at p[0..n), or 0 when it is not one
/// (overlong forms, surrogates and code points above U+10FFFF are invalid).
size_t utf8Length(const unsigned char* p, size_t n) {
  const unsigned c = p[0];
  if (c < 0x80) return 1;
  size_t len;
  unsigned cp;
  if (c >= 0xC2 && c <= 0xDF) len = 2, cp = c & 0x1F;
  else if (c >= 0xE0 && c <= 0xEF) len = 3, cp = c & 0x0F;
  else if (c >= 0xF0 && c <= 0xF4) len = 4, cp = c & 0x07;
  else return 0;
  if (n < len) return 0;
  for (size_t k = 1; k < len; ++k) {
    if ((p[k] & 0xC0) != 0x80) return 0;
    cp = (cp << 6) | (p[k] & 0x3F);
  }
  if ((len == 3 && (cp < 0x800 || (cp >= 0xD800 && cp <= 0xDFFF))) || (len == 4 && (cp < 0x10000 || cp > 0x10FFFF)))
    return 0;
  return len;
}

std::string hexByte(unsigned char c) {
  static const char* kHex = "0123456789ABCDEF";
  return std::string("\\x") + kHex[c >> 4] + kHex[c & 15];
}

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

}  // namespace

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

namespace {

/// Thrown by the parser callback; parseJsonText() turns them into InputError.
struct TooDeep {};
struct DuplicateKey {
  std::string key;
};

enum class Find { Depth, DuplicateKey };

/// Offset of the first container opened deeper than kMaxJsonDepth, or of the first
/// key repeated in one object; npos when there is none. Only used on text that nlohmann has parsed
/// without error up to the place looked for, so a simple scanner is exact there.
size_t locate(const std::string& text, Find what) {
  struct Frame {
    bool object = false, expect_key = false;
    std::set<std::string> keys;
  };
  std::vector<Frame> stack;
  size_t i = 0;
  while (i < text.size()) {
    const char c = text[i];
    if (c == '"') {
      size_t j = i + 1;
      while (j < text.size() && text[j] != '"') j += text[j] == '\\' ? 2 : 1;
      if (j >= text.size()) return std::string::npos;
      if (what == Find::DuplicateKey && !stack.empty() && stack.back().object && stack.back().expect_key) {
        std::string key = text.substr(i, j + 1 - i);
        try {
          key = json::parse(key).get<std::string>();
        } catch (const json::exception&) {
        }
        if (!stack.back().keys.insert(key).second) return i;
        stack.back().expect_key = false;
      }
      i = j + 1;
      continue;
    }
    if (c == '{' || c == '[') {
      if (what == Find::Depth && stack.size() >= size_t(kMaxJsonDepth)) return i;
      stack.push_back({c == '{', c == '{', {}});
    } else if (c == '}' || c == ']') {
      if (!stack.empty()) stack.pop_back();
    } else if (c == ',') {
      if (!stack.empty() && stack.back().object) stack.back().expect_key = true;
    }
    ++i;
  }
  return std::string::npos;
}

/// nlohmann SAX events -> a json tree, refusing deep nesting and duplicate keys.
struct JsonBuilder {
  json root;
  std::vector<json*> open;                 // containers being filled
  std::vector<std::set<std::string>> keys;  // keys of the open objects
  json* slot = nullptr;                    // where an object's next value goes
  size_t error_byte = 0;
  int error_id = 0;
  std::string error_what;

  json* put(json&& v) {
    if (open.empty()) {
      root = std::move(v);
      return &root;
    }
    json& top = *open.back();
    if (top.is_array()) {
      top.push_back(std::move(v));
      return &top.back();
    }
    *slot = std::move(v);
    return slot;
  }
  bool null() { return put(json(nullptr)), true; }
  bool boolean(bool v) { return put(json(v)), true; }
  bool number_integer(json::number_integer_t v) { return put(json(v)), true; }
  bool number_unsigned(json::number_unsigned_t v) { return put(json(v)), true; }
  bool number_float(json::number_float_t v, const std::string&) { return put(json(v)), true; }
  bool string(std::string& v) { return put(json(std::move(v))), true; }
  bool binary(json::binary_t& v) { return put(json(std::move(v))), true; }
  bool start_object(std::size_t) {
    if (open.size() >= size_t(kMaxJsonDepth)) throw TooDeep{};
    open.push_back(put(json::object()));
    keys.emplace_back();
    return true;
  }
  bool key(std::string& k) {
    if (!keys.back().insert(k).second) throw DuplicateKey{k};
    slot = &(*open.back())[k];
    return true;
  }
  bool end_object() {
    open.pop_back();
    keys.pop_back();
    return true;
  }
  bool start_array(std::size_t) {
    if (open.size() >= size_t(kMaxJsonDepth)) throw TooDeep{};
    open.push_back(put(json::array()));
    return true;
  }
  bool end_array() {
    open.pop_back();
    return true;
  }
  bool parse_error(std::size_t byte, const std::string&, const nlohmann::detail::exception& ex) {
    error_byte = byte;
    error_id = ex.id;
    error_what = ex.what();
    return false;
  }
};

}  // namespace

std::string printable(std::string_view s, size_t max_bytes) {
  std::string out;
  const auto* p = reinterpret_cast<const unsigned char*>(s.data());
  size_t i = 0;
  while (i < s.size()) {
    if (out.size() >= max_bytes) return out + "...";
    const size_t len = utf8Length(p + i, s.size() - i);
    if (len == 0 || (len == 1 && (p[i] < 0x20 || p[i] == 0x7F))) {
      out += hexByte(p[i]);
      ++i;
    } else {
      out.append(s.data() + i, len);
      i += len;
    }
  }
  return out;
}

std::string formatFloat(double x) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, float(toFloat(x)));
  return std::string(buf, r.ptr);
}

std::string inQuotes(std::string_view s) { return "'" + printable(s, 64) + "'"; }

std::string readFileCapped(const std::string& path, size_t max_bytes, const char* what) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) throw InputError(path, "", std::string("cannot open ") + what + " file: no such file");
  if (fs::is_directory(st)) throw InputError(path, "", std::string("is a directory, not a ") + what + " file");
  if (!fs::is_regular_file(st))
    throw InputError(path, "", std::string("is not a regular file (a device, pipe or socket), not a ") + what + " file");
  auto tooLarge = [&] {
    return InputError(path, "", std::string(what) + " file is larger than " + std::to_string(max_bytes >> 20) +
                                    " MiB (memory cap)");
  };
  const auto size = fs::file_size(path, ec);
  if (!ec && size > max_bytes) throw tooLarge();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", std::string("cannot open ") + what + " file (permission denied?)");
  // Read at most max_bytes + 1: the size on disk may be wrong (/proc) or change.
  std::string text;
  char buf[65536];
  while (in) {
    in.read(buf, sizeof buf);
    text.append(buf, size_t(in.gcount()));
    if (text.size() > max_bytes) throw tooLarge();
  }
  if (in.bad()) throw InputError(path, "", std::string("cannot read ") + what + " file (I/O error)");
  return text;
}

json parseJsonText(const std::string& text, const std::string& file) {
  // Binary data first: nlohmann would call a NUL or a stray byte an "invalid literal".
  const auto* p = reinterpret_cast<const unsigned char*>(text.data());
  for (size_t i = 0; i < text.size();) {
    const size_t len = p[i] == 0 ? 0 : utf8Length(p + i, text.size() - i);
    if (len == 0) {
      const bool bom16 = i == 0 && text.size() >= 2 && ((p[0] == 0xFF && p[1] == 0xFE) || (p[0] == 0xFE && p[1] == 0xFF));
      throw InputError(file, lineColumn(text, i),
                       "binary data, not JSON text: " +
                           (p[i] == 0 ? std::string("a NUL byte") : "byte 0x" + hexByte(p[i]).substr(2) + " is not UTF-8") +
                           (bom16 ? " (UTF-16? scene files are UTF-8)" : ""));
    }
    i += len;
  }
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
    throw InputError(file, "line 1, column 1", "empty file (expected a JSON object)");

  // Depth and duplicate keys are checked while parsing, so a 16 MiB "[[[[..." stops
  // at level 33. (A SAX handler, not nlohmann's parser callback: that one rescans
  // the parent array at every closing brace, quadratic in [{}, {}, ...].)
  JsonBuilder b;
  bool ok = false;
  try {
    ok = json::sax_parse(text, &b);
  } catch (const TooDeep&) {
    throw InputError(file, lineColumn(text, locate(text, Find::Depth)),
                     "nested deeper than " + std::to_string(kMaxJsonDepth) + " levels (scene files need 6)");
  } catch (const DuplicateKey& d) {
    throw InputError(file, lineColumn(text, locate(text, Find::DuplicateKey)),
                     "duplicate key " + inQuotes(d.key) + " in one object (JSON leaves its meaning open)");
  }
  if (!ok) {
    // b.error_byte is the 1-based index of the last character read.
    const std::string raw = stripPrefix(b.error_what);
    size_t at = b.error_byte == 0 ? 0 : b.error_byte - 1;
    std::string msg = printable(raw, 300);
    if (b.error_id == 406) {
      // Number overflow (1e999): point at the literal's start, not past its end.
      msg += " (GL takes finite floats)";
      const size_t q1 = raw.find('\''), q2 = raw.rfind('\'');
      if (q1 != std::string::npos && q2 > q1 + 1) {
        const size_t start = text.rfind(raw.substr(q1 + 1, q2 - q1 - 1), at);
        if (start != std::string::npos) at = start;
      }
    }
    throw InputError(file, lineColumn(text, at), msg);
  }
  return std::move(b.root);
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
  if (name.size() > 64) return best;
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
  const std::string why = printable(reason, 2000);
  if (patch_ == nullptr) throw InputError(file_, ptr.empty() ? "/" : printable(ptr), why);
  bool in_patch = false;
  try {
    in_patch = !ptr.empty() && patch_->contains(json::json_pointer(ptr));
  } catch (const json::exception&) {
    in_patch = false;
  }
  const std::string where = in_patch ? "/variants/" + std::to_string(variant_index_) + ptr
                                     : (ptr.empty() ? "/" : ptr);
  throw InputError(file_, printable(where) + " (variant " + inQuotes(variant_name_) + ")", why);
}

void Reader::checkKeys(const json& obj, const std::string& ptr,
                       const std::vector<std::string_view>& known) const {
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    const std::string& key = it.key();
    if (std::find(known.begin(), known.end(), key) != known.end()) continue;
    const std::string near = nearestName(key, known);
    std::string reason = "unknown field " + inQuotes(key);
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
    if (hi == SIZE_MAX) return "at least " + std::to_string(lo);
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
  if (x < lo || x > hi) fail(ptr, rule + " (got " + formatFloat(x) + ")");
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
  std::string reason = inQuotes(s) + " is not one of:";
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
