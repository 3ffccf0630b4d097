// The one list of legacy GL calls that sets a scene's lighting state. The fixed-function
// evaluators make these calls (makeCalls) and `glparity state` and the sweep's `.min.c`
// print them (stateCode, stateProgramText): the calls printed are the calls made. Also
// the small OSMesa program the tests compile around the printed calls.
#pragma once
#include <string>
#include <vector>
#include "reference/samples.hpp"
#include "core/scene.hpp"

namespace glp::gl {

struct Api;

/// One legacy GL call with its arguments exactly as GL receives them (enums as numbers,
/// floats already rounded to float).
struct GlCall {
  enum class Fn {
    Lightf, Materialf, LightModeli, ColorMaterial,  // also the GL error probes (run --gl-errors)
    Enable, Disable, MatrixMode, LoadIdentity, LoadMatrixf, Lightfv, Materialfv, LightModelfv, ClampColor,
    FrontFace,
  };
  Fn fn = Fn::Lightf;
  unsigned a = 0, b = 0;  // Lightf(v): light, pname; Materialf(v): face, pname; LightModeli, LightModelfv:
                          // pname; ColorMaterial: face, mode; Enable, Disable: the capability;
                          // MatrixMode: the mode; ClampColor: target, GL_TRUE or GL_FALSE;
                          // FrontFace: GL_CW or GL_CCW
  double value = 0;       // Lightf, Materialf: the value; LightModeli: the parameter (an int)
  std::vector<float> values;  // Lightfv, Materialfv, LightModelfv: the vector; LoadMatrixf: 16, column-major
  std::string name;           // the name of `values` in the printed C ("light0_ambient")

  /// A call without `values`.
  static GlCall scalar(Fn fn, unsigned a, unsigned b, double value) {
    GlCall c;
    c.fn = fn;
    c.a = a;
    c.b = b;
    c.value = value;
    return c;
  }
};

/// One GL initial value the list relies on instead of setting it.
struct ReliedDefault {
  std::string what;   // "GL_LIGHT0 GL_DIFFUSE"
  std::string value;  // "(1, 1, 1, 1)"
  std::string note;   // "GL_LIGHT0's default; GL_LIGHT1..7 start black"
};

/// An entry of the list, in order.
///  - Call: made by the evaluator and printed.
///  - Restore: a call that puts back an initial value the printed code relies on. The printed
///    code starts from a context in its initial state and leaves it out; an evaluator's
///    context has drawn other states before, so it makes it. Its value is GL's initial one.
///  - Comment: printed where it stands. Section: printed before the next Call, if one follows.
struct GlCallItem {
  enum class Kind { Call, Restore, Comment, Section };
  Kind kind = Kind::Call;
  GlCall call;       // Call, Restore
  std::string text;  // Comment, Section
};

struct GlCallList {
  std::vector<GlCallItem> items;
  std::vector<ReliedDefault> defaults;  // what the printed code leaves at GL's initial values
  std::vector<std::string> warnings;    // e.g. the Phong model has no GL counterpart
  bool needs_gl3 = false;               // glClampColor (GL 3.0) is printed
};

/// The calls for a lighting state, for a compatibility context in its initial state: the
/// projection, the modelview current at glLight(GL_POSITION) time (`state.eyeFromLight`),
/// the lights, materials, colour material, light model, normal rules and colour clamps,
/// and last the draw-time modelview (`eyeFromObject`), which stays loaded.
GlCallList lightingCalls(const LightingState& state, const dmat4& clipFromEye, const dmat4& eyeFromObject);
GlCallList lightingCalls(const Scene& scene);

/// The GL enums of a face (GL_FRONT, GL_BACK, GL_FRONT_AND_BACK) and of a colour-material
/// mode (GL_EMISSION, ..., GL_AMBIENT_AND_DIFFUSE), as the list passes them.
unsigned glFaceEnum(Face face);
unsigned glColorMaterialModeEnum(ColorMaterialMode mode);

/// Makes every Call and Restore of `list` in order, through `g`.
void makeCalls(const Api& g, const GlCallList& list);
void makeCall(const Api& g, const GlCall& call);

/// The C text of one call as the printed code writes it ("glEnable(GL_LIGHT0)"); for a
/// call with `values`, the call that passes the array by its name.
std::string callText(const GlCall& call);

struct StateCode {
  std::string function_name;           // "glparity_set_state"
  std::string body;                    // the C function, #includes not included
  std::vector<ReliedDefault> defaults; // what the scene leaves at GL's initial values
  std::vector<std::string> warnings;   // e.g. the Phong model has no GL counterpart
  bool needs_gl3 = false;              // glClampColor (GL 3.0) is called
};

/// The calls of lightingCalls(scene) as a C function `function_name` that expects a current
/// compatibility context in its initial state. Every float is written so that it reads
/// back as exactly the float glparity gives GL (-0 is written as 0: the same lighting).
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
