#include "reference/vertex_input.hpp"

#include <cmath>

#include "reference/samples.hpp"

namespace glp {

namespace {
int bitsOf(AttribType t) {
  switch (t) {
    case AttribType::Byte:
    case AttribType::UnsignedByte: return 8;
    case AttribType::Short: return 16;
    case AttribType::Int:
    case AttribType::Fixed:
    case AttribType::Float: return 32;
  }
  return 32;
}
}  // namespace

std::string_view attribTypeName(AttribType t) {
  switch (t) {
    case AttribType::Float: return "float";
    case AttribType::Byte: return "byte";
    case AttribType::UnsignedByte: return "ubyte";
    case AttribType::Short: return "short";
    case AttribType::Int: return "int";
    case AttribType::Fixed: return "fixed";
  }
  return "float";
}

std::string_view attribTypeGlName(AttribType t) {
  switch (t) {
    case AttribType::Float: return "GL_FLOAT";
    case AttribType::Byte: return "GL_BYTE";
    case AttribType::UnsignedByte: return "GL_UNSIGNED_BYTE";
    case AttribType::Short: return "GL_SHORT";
    case AttribType::Int: return "GL_INT";
    case AttribType::Fixed: return "GL_FIXED";
  }
  return "GL_FLOAT";
}

unsigned attribTypeGlEnum(AttribType t) {
  switch (t) {
    case AttribType::Float: return 0x1406;
    case AttribType::Byte: return 0x1400;
    case AttribType::UnsignedByte: return 0x1401;
    case AttribType::Short: return 0x1402;
    case AttribType::Int: return 0x1404;
    case AttribType::Fixed: return 0x140C;
  }
  return 0x1406;
}

int64_t attribMin(AttribType t) {
  if (t == AttribType::UnsignedByte) return 0;
  return -(int64_t(1) << (bitsOf(t) - 1));
}
int64_t attribMax(AttribType t) {
  if (t == AttribType::UnsignedByte) return 255;
  return (int64_t(1) << (bitsOf(t) - 1)) - 1;
}

double convertComponent(AttribType t, int64_t c, SignedRule rule) {
  const int b = bitsOf(t);
  switch (t) {
    case AttribType::Float: return double(c);
    case AttribType::Fixed: return double(c) / 65536.0;
    case AttribType::UnsignedByte: return double(c) / 255.0;
    case AttribType::Byte:
    case AttribType::Short:
    case AttribType::Int:
      if (rule == SignedRule::Gl42) return std::fmax(double(c) / (std::ldexp(1.0, b - 1) - 1.0), -1.0);
      return (2.0 * double(c) + 1.0) / (std::ldexp(1.0, b) - 1.0);
  }
  return double(c);
}

int64_t quantizeComponent(AttribType t, double f) {
  const double lo = double(attribMin(t)), hi = double(attribMax(t));
  double c = 0;
  switch (t) {
    case AttribType::Float: return 0;
    case AttribType::Fixed: c = std::nearbyint(f * 65536.0); break;
    case AttribType::UnsignedByte: c = std::nearbyint(f * 255.0); break;
    case AttribType::Byte:
    case AttribType::Short:
    case AttribType::Int: c = std::nearbyint(((std::ldexp(1.0, bitsOf(t)) - 1.0) * f - 1.0) / 2.0); break;
  }
  if (!(c >= lo)) c = lo;  // NaN too
  if (c > hi) c = hi;
  return int64_t(c);
}

namespace {
template <size_t N>
void applyOne(AttribType t, std::array<std::vector<float>, N>& values, std::array<std::vector<int32_t>, N>& ints,
              size_t n, SignedRule rule) {
  if (t == AttribType::Float) {
    for (auto& v : ints) v.clear();
    return;
  }
  for (size_t k = 0; k < N; ++k) {
    const bool have = ints[k].size() == n;
    if (!have) ints[k].resize(n);
    for (size_t i = 0; i < n; ++i) {
      if (!have) ints[k][i] = int32_t(quantizeComponent(t, double(values[k][i])));
      values[k][i] = float(convertComponent(t, ints[k][i], rule));
    }
  }
}
}  // namespace

void applyAttribTypes(AttribType normal_type, AttribType color_type, SampleSet& s, SignedRule rule) {
  applyOne(normal_type, s.nrm_obj, s.nrm_int, s.size(), rule);
  applyOne(color_type, s.color, s.color_int, s.size(), rule);
  s.normal_type = normal_type;
  s.color_type = color_type;
}

}  // namespace glp
