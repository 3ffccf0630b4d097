// The project's GLSL reimplementation of fixed-function lighting (glsl/), rendered
// through EGL surfaceless, core profile 3.3, into an RGBA32F framebuffer object, on
// Mesa llvmpipe or softpipe. Each render runs in an isolated child process
// (common_isolate.hpp) that picks the driver through GALLIUM_DRIVER.
//
// One program is generated per distinct lighting structure (for makePasses() that is
// one program per scene); the passes change only uniform values.
#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>
#include "core/backend.hpp"
#include "glsl/glsl_generator.hpp"

namespace glp {
namespace gl {
struct ChildOutput;
struct Implementation;
struct IsolateOptions;
}

class GlslBackend : public Backend {
 public:
  /// `driver` is the Gallium driver name: "llvmpipe" or "softpipe". `bug` plants one
  /// of the bug classes of GlslBug (for tests of the checker).
  GlslBackend(GlslOptions::Stage stage, std::string driver, GlslBug bug = GlslBug::None);
  /// Any options, e.g. the robust variant (GlslOptions::robust).
  GlslBackend(const GlslOptions& options, std::string driver);

  /// "glsl-vertex-llvmpipe", "glsl-fragment-softpipe", ...; with a planted bug the id
  /// is suffixed "+bug-<name>", e.g. "glsl-vertex-llvmpipe+bug-attenuation-off-ambient";
  /// the robust variant is "glsl-vertex-robust-llvmpipe", ...
  std::string id() const override;
  std::string description() const override;
  EvaluatorKind kind() const override { return EvaluatorKind::Glsl; }
  EvaluatorTraits traits() const override;
  std::string timingGroup() const override { return options_.uber ? "glsl-uber" : "glsl"; }
  /// Probes once, in an isolated child, whether a core 3.3 EGL context can be made
  /// with the requested driver; the answer is cached.
  std::optional<std::string> unavailableReason() override;
  /// GL_FIXED normals or colours (a core 3.3 context has none).
  std::optional<std::string> notApplicable(const Scene& scene) const override;
  /// Renders every pass in one isolated child (context of scene.width x height).
  /// Throws BackendUnavailable (no context, wrong driver) or BackendError (shader
  /// compile or link failure with the info log, a GL error, a crash, the timeout).
  RenderOutput render(const Scene& scene, const SampleSet& samples,
                      const std::vector<Pass>& passes) override;

  /// Mesh mode: the scene's triangles with glDrawElements, smooth varyings
  /// (GlslOptions::Interpolation::Smooth: per vertex = Gouraud, per fragment = lit per
  /// fragment), depth-tested, into an RGBA32F + DEPTH32F framebuffer object, one pass
  /// each, in one isolated child. Throws as render() does.
  MeshRenderOutput renderMesh(const Scene& scene, const std::vector<Pass>& passes) override;

  /// Wall-clock limit for one render's child process (default 300 s).
  void setTimeout(double seconds) override { timeout_s_ = seconds; }

  /// Renders with another GL implementation, given by path (gl/implementations.hpp):
  /// its library is opened in the rendering child; the id gets "@<name>".
  void setImplementation(std::shared_ptr<const gl::Implementation> impl) { impl_ = std::move(impl); }

 private:
  /// The child's options: driver environment, then the implementation's.
  gl::IsolateOptions isolation(double timeout_s) const;

  /// The one render path of both modes, run in the rendering process: the context,
  /// each pass's program (looked up by its GlslStateKey, generated and linked only on
  /// a miss), uniforms, draw and readback, and the timing frames. `samples` given:
  /// samples mode (the samples' tiny triangles, flat varyings, read back per sample);
  /// nullptr: mesh mode (the scene's triangles, smooth varyings, depth tested, whole
  /// images and the coverage read back).
  void drawPasses(gl::ChildOutput& out, const Scene& scene, const SampleSet* samples,
                  const std::vector<Pass>& passes) const;

  GlslOptions options_;
  std::string driver_;
  std::shared_ptr<const gl::Implementation> impl_;  // null: the system's
  double timeout_s_ = 300;
  std::optional<std::optional<std::string>> unavailable_;  // cached probe
};

/// The GLSL backends of this build (empty without EGL): vertex and fragment stage on
/// llvmpipe, then on softpipe.
std::vector<std::unique_ptr<Backend>> makeGlslBackends();

/// The robust GLSL variant (GlslOptions::robust, glsl/lighting_robust.glsl) in the
/// same four configurations (empty without EGL). Not part of makeAllBackends():
/// `glparity stability` adds them to show what robustness repairs and costs; `run` and
/// `sweep` take them by exact id (selectBackends).
std::vector<std::unique_ptr<Backend>> makeRobustGlslBackends();

/// The uber-shader variant (GlslOptions::uber) per vertex and per fragment on llvmpipe:
/// "glsl-vertex-uber-llvmpipe", "glsl-fragment-uber-llvmpipe" (empty without EGL). Not
/// part of makeAllBackends(): `glparity timing` measures them against the specialized
/// programs; `run` and `sweep` take them by exact id (selectBackends), e.g. for a sweep
/// that compiles one GLSL program per worker instead of one per state.
std::vector<std::unique_ptr<Backend>> makeUberGlslBackends();

/// The state a pass's program is generated from: `pass_state` with every colour input
/// that is non-zero in `scene_state` taken from the scene, so that the term passes of
/// makePasses(scene_state), which only zero colours, all get the scene's program.
LightingState glslProgramState(const LightingState& pass_state, const LightingState& scene_state);

}  // namespace glp
