// OpenGL ES 1.1 fixed-function lighting (glLight*, glMaterial*, glLightModel*) on Mesa's
// llvmpipe or softpipe through an EGL surfaceless GLES 1.1 context (docs/gles1.md): the
// lighting API that ANGLE, gl4es and mobile drivers implement. GLES 1.1 has no float colour
// buffers, so every pass is drawn into an RGBA8 framebuffer object (GL_OES_framebuffer_object)
// and read back as GL_UNSIGNED_BYTE; colorBits() is 8 and the tolerance profiles judge it as
// such (docs/tolerance-profiles.md; use --tolerance conform). Each render runs in an isolated
// child process or a persistent worker, as the desktop evaluators' do.
//
// Two entry-point families: the float one (glLightfv, glMaterialfv, glLightModelfv,
// glLoadMatrixf, glVertexPointer/glNormalPointer/glColorPointer with GL_FLOAT), ids
// "ff-gles1-<driver>"; and the 16.16 fixed-point one (glLightxv, glMaterialxv,
// glLightModelxv, glLoadMatrixx, the arrays with GL_FIXED), ids "ff-gles1-fixed-<driver>",
// which converts every value by gles1_fixed.hpp's rule and has the reference light the
// converted values (convertInputs).
#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/backend.hpp"

namespace glp {
namespace gl {
struct Implementation;
struct IsolateOptions;
}  // namespace gl

class Gles1Backend : public Backend {
 public:
  /// `driver`: the Gallium driver, "llvmpipe" or "softpipe", or "" for whatever renderer the
  /// library gives (an implementation's, gl/implementations.hpp); `fixed`: the 16.16 entry points.
  Gles1Backend(std::string driver, bool fixed);

  /// "ff-gles1-llvmpipe", "ff-gles1-softpipe", "ff-gles1-fixed-llvmpipe", "ff-gles1-fixed-softpipe";
  /// without a driver "ff-gles1", "ff-gles1-fixed"; with an implementation "…@NAME".
  std::string id() const override;
  std::string description() const override;
  EvaluatorKind kind() const override { return EvaluatorKind::FixedFunction; }
  EvaluatorTraits traits() const override;
  int colorBits() const override { return 8; }
  /// What GLES 1.1 cannot express (gles1_calls.hpp gles1NotApplicable); for the fixed-point
  /// evaluators also a value outside the 16.16 range (gles1_fixed.hpp fixedRangeProblem,
  /// over the state, the matrices and the mesh's positions, normals and colours).
  std::optional<std::string> notApplicable(const Scene& scene) const override;
  /// The fixed-point evaluators: the scene and samples through the 16.16 rule.
  bool convertsInputs() const override { return fixed_; }
  void convertInputs(Scene& scene, SampleSet& samples) const override;
  /// Probes once, in an isolated child, that a GLES 1.1 context with an RGBA8 framebuffer
  /// object can be made on the requested driver; cached.
  std::optional<std::string> unavailableReason() override;
  /// Every pass in one isolated child. Throws BackendUnavailable or BackendError.
  RenderOutput render(const Scene& scene, const SampleSet& samples, const std::vector<Pass>& passes) override;
  /// No mesh mode (its target is a float framebuffer): BackendUnavailable.
  void setTimeout(double seconds) override { timeout_s_ = seconds; }
  /// Renders with another GL implementation (gl/implementations.hpp, KIND egl-gles1): its
  /// libEGL and libGLESv1_CM are opened in the rendering child; the id gets "@<name>".
  void setImplementation(std::shared_ptr<const gl::Implementation> impl) { impl_ = std::move(impl); }

 private:
  /// The child's options: driver environment, then the implementation's.
  gl::IsolateOptions isolation(double timeout_s) const;

  std::string driver_;
  bool fixed_ = false;
  std::shared_ptr<const gl::Implementation> impl_;  // null: the system's
  double timeout_s_ = 300;
  std::optional<std::optional<std::string>> unavailable_;
};

/// The four GLES1 evaluators of this build (none without EGL): float then fixed, llvmpipe
/// before softpipe. Not part of makeAllBackends(): selected by an id or a glob that names
/// "gles1" (gl/selection.hpp).
std::vector<std::unique_ptr<Backend>> makeGles1Backends();

}  // namespace glp
