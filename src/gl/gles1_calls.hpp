// The scene's lighting calls (gl_calls.hpp) as OpenGL ES 1.1 makes them, and what of a scene
// GLES 1.1 cannot express (docs/gles1.md). Sections are those of the OpenGL ES 1.1 full
// specification (version 1.1.12); the Khronos ES 1.1 reference pages (glLightModel,
// glMaterial, glEnable) say the same.
#pragma once
#include <optional>
#include <string>

#include "core/scene.hpp"
#include "gl/gl_calls.hpp"

namespace glp::gl {

struct Gles1Api;

/// Why GLES 1.1 cannot light `state` as GL 2.1 does, naming the missing feature and the
/// ES 1.1 section by its title, or nullopt. In order: the Phong R·V model (no fixed-function
/// counterpart); a local viewer or GL_SEPARATE_SPECULAR_COLOR with a specular term ("Lighting
/// Parameter Specification": glLightModel takes GL_LIGHT_MODEL_AMBIENT and
/// GL_LIGHT_MODEL_TWO_SIDE only); colour material on other than both faces' ambient and
/// diffuse ("ColorMaterial": no glColorMaterial); two-sided lighting with front and back
/// materials that differ ("Lighting Parameter Specification": one material for both faces,
/// glMaterial takes GL_FRONT_AND_BACK only). Without a specular term the first two change
/// nothing (GL 2.1 §2.14.1: v_bs enters only h_i, c_sec holds only the specular sum), and
/// without two-sided lighting the back material is unused, so those scenes run.
std::optional<std::string> gles1NotApplicable(const LightingState& state);

/// `list` as GLES 1.1 takes it: material calls for GL_FRONT go to GL_FRONT_AND_BACK and those
/// for GL_BACK are left out (only where gles1NotApplicable allows it: the back material is
/// unused); glColorMaterial (only its initial face and mode remain), glClampColor (GLES 1.1
/// always clamps the lit colour, and an 8-bit buffer clamps anyway) and
/// glLightModeli of GL_LIGHT_MODEL_LOCAL_VIEWER and GL_LIGHT_MODEL_COLOR_CONTROL (their
/// GL 2.1 initial values are GLES 1.1's only behaviour) are left out; glLightModeli becomes
/// glLightModelf.
GlCallList gles1Calls(const GlCallList& list);

/// Makes every Call and Restore of a gles1Calls() list through the float entry points
/// (glLightfv, glMaterialfv, glLightModelfv, glLoadMatrixf, ...) or, with `fixed`, the 16.16
/// ones (glLightxv, glMaterialxv, glLightModelxv, glLoadMatrixx, ...; gles1_fixed.hpp's toFixed).
void makeGles1Calls(const Gles1Api& es, const GlCallList& list, bool fixed);

}  // namespace glp::gl
