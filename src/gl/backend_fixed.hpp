// Real legacy GL lighting (glLight*, glMaterial*, glLightModel*, glColorMaterial)
// evaluated by Mesa through OSMesa or EGL, llvmpipe or softpipe. Each render runs
// in an isolated child process (common_isolate.hpp) that picks the driver through
// GALLIUM_DRIVER before making its context. Colours land in a float RGBA buffer,
// unclamped in the term passes (glClampColor FALSE), clamped in a clamping Sum pass.
#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>
#include "core/backend.hpp"
#include "gl/common_draw.hpp"
#include "gl/gl_calls.hpp"

namespace glp {
namespace gl {
struct Api;
struct ChildOutput;
struct Implementation;
struct IsolateOptions;
}

/// One legacy GL call (gl/gl_calls.hpp); the GL error parity check (`run --gl-errors`) probes with it.
using gl::GlCall;
/// The state query that shows what a GlCall changed: glGetLightfv(a, b), glGetMaterialfv(a, b)
/// or glGetIntegerv(a); the first component.
struct GlQuery {
  enum class Fn { GetLightfv, GetMaterialfv, GetIntegerv };
  Fn fn = Fn::GetIntegerv;
  unsigned a = 0, b = 0;
};
/// `setup` puts a known valid value in place, then `call` is made and `query` read before
/// and after it.
struct GlCallProbe {
  GlCall setup, call;
  GlQuery query;
};
struct GlCallObservation {
  unsigned setup_error = 0;    // glGetError after `setup` (GL_NO_ERROR expected)
  unsigned error = 0;          // the first glGetError after `call`
  unsigned further_errors = 0; // how many more errors were queued after it
  double before = 0, after = 0;
};

class FixedFunctionBackend : public Backend {
 public:
  enum class Platform { Osmesa, Egl };
  /// `driver` is the Gallium driver name: "llvmpipe" or "softpipe". With a `device`
  /// (Platform::Egl only; a name from eglDeviceList(), see common_devices.hpp) the
  /// context is made on that EGL device, whatever its driver, and `driver` is unused.
  /// `rgba8`: an 8-bit RGBA colour buffer (OSMesa GL_UNSIGNED_BYTE, an RGBA8
  /// renderbuffer on EGL) read back as GL_UNSIGNED_BYTE, instead of a float one; the id
  /// gets "-rgba8" (docs/tolerance-profiles.md).
  FixedFunctionBackend(Platform platform, std::string driver, std::string device = "", bool rgba8 = false);

  /// "ff-osmesa-llvmpipe", "ff-osmesa-softpipe", "ff-egl-llvmpipe", "ff-egl-softpipe";
  /// on an EGL device "ff-egl-device:<name>"; with an 8-bit buffer "ff-osmesa-llvmpipe-rgba8", ...
  std::string id() const override;
  std::string description() const override;
  EvaluatorKind kind() const override { return EvaluatorKind::FixedFunction; }
  /// Desktop GL on its Gallium driver (none on an EGL device, whatever its driver).
  EvaluatorTraits traits() const override;
  /// 8 with an RGBA8 buffer, else 0 (float).
  int colorBits() const override { return rgba8_ ? 8 : 0; }
  /// The article's Phong R·V specular has no fixed-function counterpart: n/a when the
  /// scene uses it and has a specular term.
  std::optional<std::string> notApplicable(const Scene& scene) const override;
  /// Probes once, in an isolated child, whether the context can be made with the
  /// requested driver; the answer is cached.
  std::optional<std::string> unavailableReason() override;
  /// Renders every pass in one isolated child (context of scene.width x height).
  /// Throws BackendUnavailable (no context, wrong driver) or BackendError (a GL
  /// error, naming the call site; a crash; the timeout).
  RenderOutput render(const Scene& scene, const SampleSet& samples,
                      const std::vector<Pass>& passes) override;

  /// Mesh mode: the scene's triangles with glDrawElements, lit per vertex and
  /// smooth shaded (Gouraud), depth-tested, into an RGBA32F + DEPTH32F framebuffer
  /// object, one pass each, in one isolated child. Throws as render() does; an 8-bit
  /// evaluator has no mesh mode (BackendUnavailable: its target would be float).
  MeshRenderOutput renderMesh(const Scene& scene, const std::vector<Pass>& passes) override;

  /// Makes each probe's calls in a fresh compatibility context of this backend, in one
  /// isolated child, and reports what GL said. Throws as render() does.
  /// `renderer`, when given, receives GL_RENDERER.
  std::vector<GlCallObservation> probeCalls(const std::vector<GlCallProbe>& probes, std::string* renderer = nullptr);

  /// Wall-clock limit for one render's child process (default 300 s).
  void setTimeout(double seconds) override { timeout_s_ = seconds; }

  /// Renders with another GL implementation, given by path (gl/implementations.hpp):
  /// its library is opened in the rendering child; the id gets "@<name>".
  void setImplementation(std::shared_ptr<const gl::Implementation> impl) { impl_ = std::move(impl); }

 protected:
  /// Called in the rendering process after each pass's legacy state and matrices are
  /// set, right before its draw (a user's GLSL binds its program here; see
  /// backend_user_glsl.hpp). Throws BackendError.
  virtual void beforeDraw(const gl::Api& g, const Scene& scene, const Pass& pass) const {
    (void)g, (void)scene, (void)pass;
  }
  /// How the samples are drawn (gl/common_draw.hpp): points where the face does not
  /// matter, triangles where it does. A user's shader always gets triangles (it may
  /// read the facing itself).
  virtual gl::SampleShape sampleShape(const Scene& scene, const SampleSet& samples) const {
    return gl::sampleShapeFor(scene, samples);
  }

 private:
  /// The one render path of both modes, run in the rendering process: the context, the
  /// fixed state, each pass's legacy lighting state and draw, the readback, and the
  /// timing frames. `samples` given: samples mode (the samples' tiny triangles, flat
  /// shaded, read back per sample); nullptr: mesh mode (the scene's triangles, smooth
  /// shaded, depth tested, whole images and the coverage read back).
  void drawPasses(gl::ChildOutput& out, const Scene& scene, const SampleSet* samples,
                  const std::vector<Pass>& passes) const;

  /// The child's options: driver environment, then the implementation's.
  gl::IsolateOptions isolation(double timeout_s) const;

  Platform platform_;
  std::string driver_;
  std::string device_;
  bool rgba8_ = false;
  std::shared_ptr<const gl::Implementation> impl_;  // null: the system's
  double timeout_s_ = 300;
  std::optional<std::optional<std::string>> unavailable_;  // cached probe
};

/// The fixed-function backends compiled into this build (OSMesa ones only with
/// OSMesa, EGL ones only with EGL), llvmpipe before softpipe.
std::vector<std::unique_ptr<Backend>> makeFixedFunctionBackends();

/// The same four with an 8-bit RGBA buffer read back as GL_UNSIGNED_BYTE
/// ("ff-osmesa-llvmpipe-rgba8", ...). Not part of makeAllBackends(): selected by an id
/// or a glob that names "rgba8" (gl/selection.hpp).
std::vector<std::unique_ptr<Backend>> makeRgba8FixedFunctionBackends();

namespace gl {
/// The evaluator's legacy GL state, for `run --gl-errors` to send it calls and read it
/// back: the fixed-function evaluators have one; any other evaluator gives nullptr.
FixedFunctionBackend* legacyStateProbe(Backend* b);
}  // namespace gl

}  // namespace glp
