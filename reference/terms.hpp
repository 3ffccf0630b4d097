// The terms of GL 2.1 §2.14.1 that a scene actually has, and the per-term
// passes that isolate them in a GL evaluator.
//
// The lighting equation is linear in the colour inputs (light colours, scene
// ambient, emission). A pass renders the scene with every colour input zeroed
// except those of one term; the geometry (positions, spot, attenuation, normals)
// is untouched, so the framebuffer then holds exactly that term. When colour
// material makes the per-vertex colour track emission, e_cm is zeroed by zeroing
// the vertex colour (nothing else tracks it then).
#pragma once
#include <string>
#include <vector>
#include "reference/gl_state.hpp"

namespace glp {

enum class TermKind { Emission, SceneAmbient, Ambient, Diffuse, Specular, Sum };

struct TermId {
  TermKind kind = TermKind::Sum;
  int light = -1;  // light index for Ambient/Diffuse/Specular, else -1
  /// "emission", "scene_ambient", "ambient", "diffuse", "specular", "sum".
  std::string kindName() const;
  /// Unique label, e.g. "light0.specular", "emission", "sum".
  std::string label() const;
  bool operator==(const TermId& o) const { return kind == o.kind && light == o.light; }
};

/// One render of the scene for one term.
struct Pass {
  TermId term;
  LightingState state;             // colours zeroed except the term's
  bool zero_vertex_color = false;  // draw with glColor(0,0,0,0) instead of the mesh colours
  bool clamp = false;              // GL_CLAMP_VERTEX_COLOR (only the Sum pass clamps, as the scene says)
};

/// The terms the scene has: emission and scene ambient when non-zero (or tracked by
/// colour material), and per enabled light its ambient, diffuse and specular when
/// the light's and the material's colours are not both zero. Disabled lights and
/// zero terms are left out. Always ends with Sum.
std::vector<TermId> activeTerms(const LightingState& s);

/// One pass per active term (the Sum pass keeps the whole state, clamped as the scene says).
std::vector<Pass> makePasses(const LightingState& s);

/// Whether material `property` (Emission, Ambient, Diffuse or Specular) of the front
/// (or back) material is taken from the per-vertex colour under the colour-material state.
bool tracksColor(const LightingState& s, bool front, ColorMaterialMode property);

}  // namespace glp
