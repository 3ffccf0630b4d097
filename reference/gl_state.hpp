// The complete GL 2.1 fixed-function lighting state (GL 2.1 §2.14, table 6.x),
// plus the article's Phong R·V variant. Values are stored in double but every
// loader rounds them to float first, because that is what glLight*/glMaterial*
// receive: all evaluators then see bit-identical inputs.
#pragma once
#include <array>
#include <glm/glm.hpp>
#include "reference/vertex_input.hpp"

namespace glp {

using dvec3 = glm::dvec3;
using dvec4 = glm::dvec4;
using dmat3 = glm::dmat3;
using dmat4 = glm::dmat4;

inline constexpr int kMaxLights = 8;  // GL_MAX_LIGHTS guaranteed minimum

enum class Face { Front, Back, FrontAndBack };
enum class ColorMaterialMode { Emission, Ambient, Diffuse, Specular, AmbientAndDiffuse };
/// Blinn (N·Ĥ, what GL computes) or the article's Phong (R·V, no GL counterpart).
enum class SpecularModel { Blinn, Phong };

/// One light source, as given to glLightfv (GL 2.1 table 2.10).
struct Light {
  bool enabled = false;
  dvec4 ambient{0, 0, 0, 1};
  dvec4 diffuse{0, 0, 0, 1};   // GL_LIGHT0 default (1,1,1,1): see defaultLightingState()
  dvec4 specular{0, 0, 0, 1};  // GL_LIGHT0 default (1,1,1,1)
  /// In the coordinates of `LightingState::eyeFromLight` (the modelview in force
  /// when glLight(GL_POSITION) was called). Any w: w == 0 is directional.
  dvec4 position{0, 0, 1, 0};
  dvec3 spot_direction{0, 0, -1};  // same space, transformed by the upper 3x3
  double spot_exponent = 0;        // [0,128]
  double spot_cutoff = 180;        // [0,90] or 180
  double constant_attenuation = 1; // k0 >= 0
  double linear_attenuation = 0;   // k1 >= 0
  double quadratic_attenuation = 0;// k2 >= 0
};

/// glMaterialfv state of one face.
struct Material {
  dvec4 ambient{0.2, 0.2, 0.2, 1};
  dvec4 diffuse{0.8, 0.8, 0.8, 1};
  dvec4 specular{0, 0, 0, 1};
  dvec4 emission{0, 0, 0, 1};
  double shininess = 0;  // [0,128]
};

/// glLightModel state.
struct LightModel {
  dvec4 ambient{0.2, 0.2, 0.2, 1};  // a_cs
  bool local_viewer = false;
  bool two_side = false;
  bool separate_specular = false;   // GL_SEPARATE_SPECULAR_COLOR
};

/// glColorMaterial(face, mode) + glEnable(GL_COLOR_MATERIAL).
struct ColorMaterial {
  bool enabled = false;
  Face face = Face::FrontAndBack;
  ColorMaterialMode mode = ColorMaterialMode::AmbientAndDiffuse;
};

struct LightingState {
  std::array<Light, kMaxLights> lights{};
  Material front, back;
  LightModel model;
  ColorMaterial color_material;
  bool normalize = false;       // GL_NORMALIZE
  bool rescale_normal = false;  // GL_RESCALE_NORMAL
  SpecularModel specular_model = SpecularModel::Blinn;
  /// The modelview in force when light positions / spot directions were specified.
  dmat4 eyeFromLight{1.0};
  bool clamp_color = true;      // GL_CLAMP_VERTEX_COLOR (its initial value is TRUE)
  /// glFrontFace(GL_CW): a polygon wound clockwise in window space faces front, which
  /// picks the material and the normal's sign under two-sided lighting.
  bool front_face_cw = false;
  /// The vertex arrays' types (glNormalPointer / glColorPointer): GL lights the
  /// converted values (reference/vertex_input.hpp).
  AttribType normal_type = AttribType::Float;
  AttribType color_type = AttribType::Float;
};

/// GL's initial lighting state, with GL_LIGHT0's white diffuse and specular.
/// (Lights start disabled, as in GL.)
LightingState defaultLightingState();

/// True when `face` selects the front (resp. back) material.
inline bool faceHasFront(Face f) { return f != Face::Back; }
inline bool faceHasBack(Face f) { return f != Face::Front; }

}  // namespace glp
