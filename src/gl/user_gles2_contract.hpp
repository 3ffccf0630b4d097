// The contract of a user's GLSL ES 1.00 lighting shader (evaluator "user-gles2:<name>",
// backend_user_gles2.hpp; docs/user-gles2.md): the names it reads and writes, the mapping
// file that renames them to an emulator's own, the checks of its text, the sources glparity
// compiles, and the value of every uniform. No GL here: everything is testable without a
// context.
//
// A GLES2-based fixed-function emulator (gl4es, ANGLE's GLES1 translator, a mobile GLES1
// layer) has no built-ins: its vertex shader reads attributes and uniforms of its own. The
// contract names mirror the GL 2.1 built-ins with the prefix glp_ instead of gl_
// (glp_Vertex for gl_Vertex, glp_LightSource[i].spotCosCutoff for
// gl_LightSource[i].spotCosCutoff, ...), the enable flags are the desktop contract's uniforms
// (backend_user_glsl.hpp: glp_light_enabled[8], glp_two_side, ...), and the colours go out
// through varyings named like the desktop outputs (glp_FrontColor for gl_FrontColor, ...).
#pragma once
#include <map>
#include <string>
#include <vector>

#include "reference/gl_state.hpp"

namespace glp {

/// One name of the contract.
struct Gles2Slot {
  enum class Role { Attribute, Uniform, Varying };
  /// Flag: a bool (int and float are taken too: 0 or 1). Enum: a GL enum value (int or float).
  enum class Type { Vec4, Vec3, Float, Mat4, Mat3, Flag, Enum };
  std::string key;    // the mapping file's key: "glp_Vertex", "glp_LightSource[i].ambient"
  Role role = Role::Uniform;
  Type type = Type::Float;
  bool per_light = false;  // one per light, the key holding "[i]"
  std::string group;       // "glp_LightSource", "glp_FrontMaterial", ... ("" for none)
  std::string field;       // the member within the group ("ambient"), or ""
  std::string meaning;     // what it holds (docs/user-gles2.md's table says the same)
};

/// Every slot of the contract, in the order of docs/user-gles2.md's table.
const std::vector<Gles2Slot>& userGles2Slots();
/// "vec4", "vec3", "float", "mat4", "mat3", "bool", "int".
std::string glslTypeName(Gles2Slot::Type type);

/// The names one shader uses for the contract's slots: the contract's own, or those of a
/// mapping file.
class UserGles2Names {
 public:
  /// The contract's own names.
  UserGles2Names();
  /// From a mapping file's text: a JSON object whose keys are slot keys
  /// ("glp_LightSource[i].spotCosCutoff": "u_spot_cos[i]") or group keys ("glp_LightSource":
  /// "lights", the fields keeping the contract's names; "glp_FrontMaterial": "front";
  /// "glp_light_enabled": "light_on") and whose values are the shader's names; a per-light
  /// slot's value holds "[i]" once, where the light's index goes. A key "description" (a
  /// string) is ignored. A slot key wins over its group's key. Throws InputError(map_path, key,
  /// reason) for a file that is not such an object, an unknown key (naming the nearest),
  /// a value that is not a name, and two slots that would share a name.
  static UserGles2Names fromMapping(const std::string& json_text, const std::string& map_path);

  /// The shader's name of slot `key`; for a per-light slot, of light `light` (0..7).
  std::string name(const std::string& key, int light = -1) const;
  /// The keys the mapping file gave, with their values (empty for the contract's names).
  const std::map<std::string, std::string>& given() const { return given_; }

 private:
  std::map<std::string, std::string> pattern_;  // slot key -> the name, "[i]" for the light
  std::map<std::string, std::string> given_;
};

/// Checks `source` (the file `shader_path`) against the contract before anything is
/// compiled. Throws InputError naming the file and the place for: a precision qualifier
/// other than highp (the contract requires highp: `shader_path`, "line N"); a name glparity
/// reserves (glp_user_main, glp_SampleCorner); no main; no front colour varying; and, for a
/// mapping file (`map_path`, the key), a mapped name the shader does not declare, naming the
/// nearest identifier it does. Names and keywords in comments do not count.
void checkUserGles2Source(const std::string& source, const std::string& shader_path, const UserGles2Names& names,
                          const std::string& map_path = "");

/// The window-space corner offsets' attribute glparity adds (a reserved name).
inline constexpr const char* kGles2SampleCorner = "glp_SampleCorner";

/// The vertex shader glparity compiles: `source` with the desktop contract's GLP_* defines
/// (userGlslDefines) and "#define main glp_user_main" inserted after its #version line (a
/// #line keeps the file's line numbers), followed by glparity's own main(): it calls the
/// user's, then moves gl_Position by the attribute glp_SampleCorner (a vec2 in normalized
/// device coordinates, times gl_Position.w): every vertex of a sample's tiny triangle is the
/// sample itself, lit alike, and only its window position moves to the triangle's corner
/// (GLES 2.0 has no flat shading; backend_user_gles2.hpp).
std::string userGles2VertexSource(const std::string& source, const LightingState& state);

/// glparity's fragment shader (GLSL ES 1.00, highp) for `vertex_source`: the front colour, or
/// under two-sided lighting the back one on back faces (gl_FrontFacing), plus the rgb of the
/// matching secondary colour under separate specular (GL 2.1 §3.9, the alpha the primary's).
/// It declares only the colour varyings the vertex source declares; one it lacks reads as
/// (0, 0, 0, 0).
std::string userGles2FragmentSource(const std::string& vertex_source, const UserGles2Names& names,
                                    const LightingState& state);

/// One uniform's value for a pass: the slot, its light (-1 for none) and the floats
/// (column-major for matrices; Flag 0 or 1, Enum the GL enum value).
struct Gles2UniformValue {
  const Gles2Slot* slot = nullptr;
  int light = -1;
  std::vector<float> value;
};
/// Every uniform slot's value for `state` (a pass's state) under the scene's matrices, as GL
/// would hold them in its built-ins: the eye-space light position and spot direction
/// (the modelview at glLight time, in float, the direction not normalized), the spot
/// cosine, the normal matrix and GL_RESCALE_NORMAL's factor (in double, then float), ...
std::vector<Gles2UniformValue> userGles2Uniforms(const LightingState& state, const dmat4& eyeFromObject,
                                                 const dmat4& clipFromEye);

/// Identifiers of `source` outside comments, with the line of each (1-based).
std::vector<std::pair<std::string, int>> glslIdentifiers(const std::string& source);

}  // namespace glp
