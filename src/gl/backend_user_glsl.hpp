// A user's own GLSL lighting code, checked as it is (evaluator "user-glsl:<name>").
//
// The contract (docs/user-glsl.md): the file is a GLSL vertex shader for a
// compatibility context (#version 110 / 120, or any "compatibility" version the
// driver offers) that lights from the legacy built-ins: it reads gl_Vertex, gl_Normal,
// gl_Color, gl_ModelViewMatrix, gl_ProjectionMatrix / gl_ModelViewProjectionMatrix,
// gl_NormalMatrix, gl_NormalScale, gl_LightSource[], gl_FrontMaterial /
// gl_BackMaterial, gl_LightModel and the precomputed products, and writes gl_Position
// (the fixed-function transform), gl_FrontColor, gl_BackColor (used with two-sided
// lighting), gl_FrontSecondaryColor / gl_BackSecondaryColor (used with separate
// specular). What the built-ins do not carry arrives as #defines inserted after the
// #version line, and also as uniforms when the shader declares them:
//
//   GLP_LIGHT0 .. GLP_LIGHT7         1 when GL_LIGHTi is enabled   uniform bool glp_light_enabled[8]
//   GLP_LOCAL_VIEWER                 GL_LIGHT_MODEL_LOCAL_VIEWER   uniform bool glp_local_viewer
//   GLP_TWO_SIDE                     GL_LIGHT_MODEL_TWO_SIDE       uniform bool glp_two_side
//   GLP_SEPARATE_SPECULAR            GL_SEPARATE_SPECULAR_COLOR    uniform bool glp_separate_specular
//   GLP_NORMALIZE                    GL_NORMALIZE                  uniform bool glp_normalize
//   GLP_RESCALE_NORMAL               GL_RESCALE_NORMAL             uniform bool glp_rescale_normal
//   GLP_COLOR_MATERIAL               GL_COLOR_MATERIAL enabled     uniform bool glp_color_material
//   GLP_COLOR_MATERIAL_FACE          GL_FRONT / GL_BACK / GL_FRONT_AND_BACK (the enum values)
//                                                                  uniform int glp_color_material_face
//   GLP_COLOR_MATERIAL_MODE          GL_EMISSION / GL_AMBIENT / GL_DIFFUSE / GL_SPECULAR /
//                                    GL_AMBIENT_AND_DIFFUSE        uniform int glp_color_material_mode
//   GLP_MAX_LIGHTS                   8
//
// The tool draws exactly what the fixed-function evaluator draws (the same per-sample
// triangles, the same glLight* / glMaterial* / glLightModel* / glColorMaterial calls,
// flat shading, glClampColor as the pass needs) under an EGL compatibility context, with
// only the vertex stage replaced: the fragment stage stays fixed function (with
// GL_COLOR_SUM enabled under separate specular, and GL_VERTEX_PROGRAM_TWO_SIDE under
// two-sided lighting: with a vertex shader active, GL 2.1 applies the colour sum only
// when GL_COLOR_SUM is on and picks the back colours only under that enable).
#pragma once
#include <string>
#include "gl/backend_fixed.hpp"

namespace glp {

class UserGlslBackend : public FixedFunctionBackend {
 public:
  /// `name` makes the id "user-glsl:<name>"; `path` is for messages; `source` the
  /// shader text. `driver` is the Gallium driver of the EGL compatibility context.
  UserGlslBackend(std::string name, std::string path, std::string source, std::string driver = "llvmpipe");

  std::string id() const override;
  std::string description() const override;
  EvaluatorKind kind() const override { return EvaluatorKind::UserGlsl; }
  void checkUsable(double timeout_s) override { checkCompiles(timeout_s); }
  /// A user's shader is given to `sweep` by path, so the replay is a sweep of the scene.
  std::string replayCommand(const std::string& scene_file) const override;
  /// The name (id "user-glsl:<name>") and the file, as --user-glsl NAME=FILE gives them.
  const std::string& name() const { return name_; }
  const std::string& path() const { return path_; }

  /// Compiles and links the shader once (in a child, drawing a one-light scene, within
  /// `timeout_s`). Throws InputError naming the file with the compiler's log when it
  /// does not compile or link, BackendUnavailable when no context can be made. Any other
  /// failure (the draw crashed or hung) is left to the cases to report.
  void checkCompiles(double timeout_s);

 protected:
  void beforeDraw(const gl::Api& g, const Scene& scene, const Pass& pass) const override;
  gl::SampleShape sampleShape(const Scene&, const SampleSet&) const override { return gl::SampleShape::Triangles; }

 public:
  /// As fixed function's, and a points mesh: the contract draws the samples' tiny triangles.
  std::optional<std::string> notApplicable(const Scene& scene) const override {
    if (scene.mesh.point_size > 0) return std::string("the user-GLSL contract draws the samples' tiny triangles, not a points mesh");
    return FixedFunctionBackend::notApplicable(scene);
  }

 private:
  std::string name_, path_, source_;
};

/// The #define block of the contract for `state` (one line each, ending in '\n').
std::string userGlslDefines(const LightingState& state);

/// `source` with userGlslDefines(state) inserted after its #version line (or at the
/// top when it has none), followed by a #line directive so that the compiler's line
/// numbers stay those of the file.
std::string userGlslSource(const std::string& source, const LightingState& state);

/// `source` with `block` (whole lines) inserted after its #version line, or at the top when
/// it has none, followed by a #line directive that keeps the file's line numbers.
std::string insertAfterVersionLine(const std::string& source, const std::string& block);

}  // namespace glp
