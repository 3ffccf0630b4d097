// The types a vertex array may give normals and colours in, and how GL turns each
// component into the float it lights with (docs/vertex-inputs.md).
//
// GL 2.1 Table 2.9 (the same table as GLES 1.1's and GL 3.3's) converts a normalized
// integer component c of b bits as
//   unsigned: c / (2^b - 1)            signed: (2c + 1) / (2^b - 1)
// so a signed 0 is not 0 and the signed range [-1, 1] is reached at both ends. GL 4.2
// replaced the signed rule with max(c / (2^(b-1) - 1), -1) (0 is 0; the most negative
// value and the one above it both give -1). GL_FIXED (GLES 1.1) is c / 65536.
#pragma once
#include <cstdint>
#include <string_view>

namespace glp {

struct SampleSet;

enum class AttribType { Float, Byte, UnsignedByte, Short, Int, Fixed };

/// Which signed-normalized rule converts: GL 2.1's Table 2.9, or GL 4.2's.
enum class SignedRule { Gl21, Gl42 };

/// "float", "byte", "ubyte", "short", "int", "fixed" (the scene file's names).
std::string_view attribTypeName(AttribType t);
/// The GL enum name: "GL_FLOAT", "GL_BYTE", ...
std::string_view attribTypeGlName(AttribType t);
/// GL_FLOAT, GL_BYTE, ... as their numeric enum values.
unsigned attribTypeGlEnum(AttribType t);

inline bool isSignedInteger(AttribType t) {
  return t == AttribType::Byte || t == AttribType::Short || t == AttribType::Int;
}

/// The smallest and largest integer of the type (fixed: the int32 range).
int64_t attribMin(AttribType t);
int64_t attribMax(AttribType t);

/// The value GL lights with for component c of type t (not Float), in double.
double convertComponent(AttribType t, int64_t c, SignedRule rule = SignedRule::Gl21);

/// The integer of type t whose GL 2.1 conversion lies nearest to f, the range's end when
/// f lies beyond it (the value a program storing f in that type would write).
int64_t quantizeComponent(AttribType t, double f);

/// Stores each sample's normal (when `normal_type` is an integer type) and colour (when
/// `color_type` is) as the integers GL receives (SampleSet::nrm_int / color_int, by
/// quantizeComponent) and replaces the floats by their conversion under `rule`, rounded
/// to float. Samples that already hold integers are converted again from them, so
/// calling it twice, or with the other rule, changes only what `rule` changes.
void applyAttribTypes(AttribType normal_type, AttribType color_type, SampleSet& samples,
                      SignedRule rule = SignedRule::Gl21);

}  // namespace glp
