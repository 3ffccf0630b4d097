#include "core/format.hpp"

#include <cctype>

#include <charconv>
#include <cmath>
#include <cstdio>

namespace glp::fmt {

std::string floatText(float v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  auto [p, ec] = std::to_chars(buf, buf + sizeof buf, v);
  (void)ec;
  return std::string(buf, p);
}

std::string num(double v, int digits) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

std::string vecText(const double* v, int n, int digits) {
  std::string s = "(";
  for (int i = 0; i < n; ++i) s += (i ? ", " : "") + num(v[i], digits);
  return s + ")";
}

std::string formatted(double v, const char* printf_format) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char b[64];
  std::snprintf(b, sizeof b, printf_format, v);
  return b;
}

std::string nameComponent(const std::string& s) {
  std::string out;
  for (char c : s) {
    const char l = char(std::tolower(static_cast<unsigned char>(c)));
    out += (std::isalnum(static_cast<unsigned char>(l)) || l == '_' || l == '-') ? l : '_';
  }
  return out.empty() ? "_" : out;
}

}  // namespace glp::fmt
