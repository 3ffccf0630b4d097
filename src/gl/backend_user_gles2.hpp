// A user's GLSL ES 1.00 lighting shader, as a GLES2-based fixed-function emulator (gl4es,
// ANGLE's GLES1 translator, a mobile GLES1 layer) writes it, checked as it is (evaluator
// "user-gles2:<name>"; docs/user-gles2.md). The contract (user_gles2_contract.hpp): the
// vertex shader reads glp_Vertex, glp_Normal, glp_Color and the uniforms glp_ModelViewMatrix,
// glp_LightSource[i], glp_FrontMaterial, ... (the GL built-ins' twins, renamed by an optional
// mapping file to the emulator's own names) and writes gl_Position and the varyings
// glp_FrontColor, glp_BackColor, glp_FrontSecondaryColor, glp_BackSecondaryColor; glparity
// supplies the fragment shader (the face's colour by gl_FrontFacing under two-sided lighting,
// plus the secondary colour under separate specular).
//
// It renders on an EGL surfaceless OpenGL ES 2.0 context on Mesa llvmpipe into an RGBA8
// renderbuffer, read back as GL_UNSIGNED_BYTE: colorBits() is 8, judged as the ff-gles1-*
// evaluators are (docs/tolerance-profiles.md; use --tolerance conform). Every sample is the
// tiny triangle the other evaluators draw (gl/common_draw.hpp), but GLES 2.0 has no flat
// shading, so each of its three vertices carries the sample itself (position, normal,
// colour: lit alike, so the interpolated colour is the sample's) and glparity's main() moves
// the two corners to their window offsets after the user's main() (userGles2VertexSource).
// Each render runs in an isolated child process or a persistent worker.
#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/backend.hpp"
#include "gl/user_gles2_contract.hpp"

namespace glp {

class UserGles2Backend : public Backend {
 public:
  /// `name` makes the id "user-gles2:<name>"; `path` and `map_path` (may be "") are for
  /// messages and the replay command; `source` the shader's text, `names` from its mapping.
  UserGles2Backend(std::string name, std::string path, std::string source, std::string map_path,
                   UserGles2Names names);

  std::string id() const override;
  std::string description() const override;
  EvaluatorKind kind() const override { return EvaluatorKind::UserGlsl; }
  /// GLES 2.0 on llvmpipe.
  EvaluatorTraits traits() const override {
    return EvaluatorTraits{kind(), GalliumDriver::Llvmpipe, ClientApi::Gles2};
  }
  int colorBits() const override { return 8; }
  /// The Phong R·V model (with a specular term); an unclamped scene under separate specular
  /// with a specular term (GLES 2.0 has no glClampColor, and the contract's colours are the
  /// clamped ones: an 8-bit buffer hides the difference for one colour, not for a sum).
  std::optional<std::string> notApplicable(const Scene& scene) const override;
  /// Probes once, in an isolated child, that a GLES 2.0 context with an RGBA8 framebuffer
  /// object can be made on llvmpipe; cached.
  std::optional<std::string> unavailableReason() override;
  RenderOutput render(const Scene& scene, const SampleSet& samples, const std::vector<Pass>& passes) override;
  void setTimeout(double seconds) override { timeout_s_ = seconds; }
  void checkUsable(double timeout_s) override { checkCompiles(timeout_s); }
  /// "glparity sweep --scene FILE --user-gles2 NAME=PATH[,map=MAP] --reduce none".
  std::string replayCommand(const std::string& scene_file) const override;

  /// Compiles and links the shader once (in a child, drawing a one-light scene, within
  /// `timeout_s`). Throws InputError naming the file with the compiler's log when it does
  /// not compile or link, or naming the uniform or attribute whose type is not the
  /// contract's; BackendUnavailable when no context can be made.
  void checkCompiles(double timeout_s);

 private:
  std::string name_, path_, source_, map_path_;
  UserGles2Names names_;
  double timeout_s_ = 300;
  std::optional<std::optional<std::string>> unavailable_;
};

/// The evaluator of one --user-gles2 argument, "[NAME=]FILE[,map=MAP]" (the name defaults to
/// the file's stem). Reads both files and checks the shader's text against the contract and
/// the mapping (checkUserGles2Source). Throws InputError naming the file.
std::unique_ptr<UserGles2Backend> makeUserGles2Backend(const std::string& argument);

}  // namespace glp
