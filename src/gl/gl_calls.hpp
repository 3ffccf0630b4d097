// `glparity state`: the exact legacy GL calls (C) that set a scene's lighting state,
// and the GL defaults (GL 2.1 table 6.x / §2.14.2) the scene relies on instead of
// setting. Also the small OSMesa program the tests compile around those calls.
#pragma once
#include <string>
#include <vector>
#include "reference/samples.hpp"
#include "core/scene.hpp"

namespace glp::gl {

/// One GL default the generated calls rely on (not set because the scene's value is it).
struct ReliedDefault {
  std::string what;   // "GL_LIGHT0 GL_DIFFUSE"
  std::string value;  // "(1, 1, 1, 1)"
  std::string note;   // "GL_LIGHT0's default; GL_LIGHT1..7 start black"
};

struct StateCode {
  std::string function_name;           // "glparity_set_state"
  std::string body;                    // the C function, #includes not included
  std::vector<ReliedDefault> defaults; // what the scene leaves at GL's initial values
  std::vector<std::string> warnings;   // e.g. the Phong model has no GL counterpart
  bool needs_gl3 = false;              // glClampColor (GL 3.0) is called
};

/// The calls for `scene`, as a C function `function_name` that expects a current
/// compatibility context in its initial state. It loads the projection and the
/// modelview that was current at glLight(GL_POSITION) time, sets the lighting state,
/// and leaves the draw-time modelview (eyeFromObject) loaded. Every float is written
/// so that it reads back as exactly the float glparity gives GL.
StateCode stateCode(const Scene& scene, const std::string& function_name = "glparity_set_state");

/// A whole C translation unit for the scenes (one function per scene; the name is
/// glparity_set_state, or glparity_set_state_<variant> when there are several), with
/// the #includes, a header comment and the relied-on defaults as comments.
std::string stateProgramText(const std::vector<Scene>& scenes);

/// The function name stateProgramText() gives scene `k` of `scenes`.
std::string stateFunctionName(const std::vector<Scene>& scenes, size_t k);

/// C source of an OSMesa harness (C99): `prog TRIANGLES OUT`. TRIANGLES holds int32
/// width, height, vertex count, then per vertex 10 floats (position, normal, RGBA),
/// the tiny per-sample triangles of src/gl/common_draw.hpp; the program makes a
/// width x height GL_FLOAT OSMesa context, calls `function_name()`, draws them flat
/// shaded and writes the RGBA float readback (row 0 = bottom) to OUT.
std::string osmesaHarnessText(const std::string& function_name);

/// Writes the TRIANGLES file osmesaHarnessText() reads. Throws InputError.
void writeHarnessTriangles(const std::string& path, const SampleSet& samples);

}  // namespace glp::gl
