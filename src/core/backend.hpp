// The evaluator interface. Every evaluator (the reference in some precision,
// fixed-function GL through OSMesa or EGL, the project's GLSL through EGL) takes
// the same scene, the same aligned samples and the same passes, and returns one
// RGBA value per sample per pass. An evaluator says what it is and what it can do
// through this interface (kind, per-fragment lighting, timeouts, how to replay a case
// on it); nobody above src/gl/ reads that from its id or its concrete type, so adding
// an evaluator touches src/gl/ and its registration only.
#pragma once
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>
#include "core/errors.hpp"
#include "reference/samples.hpp"
#include "core/scene.hpp"
#include "reference/terms.hpp"

namespace glp {

/// What an evaluator is.
enum class EvaluatorKind {
  Reference,      // the C++ reference in some precision (reference-*)
  FixedFunction,  // GL's legacy lighting (ff-*)
  Glsl,           // the project's GLSL twin of the reference (glsl-*)
  UserGlsl,       // a user's GLSL vertex shader (user-glsl:*, user-gles2:*)
};

/// "reference", "fixed-function", "glsl", "user-glsl".
std::string kindName(EvaluatorKind k);

/// The Mesa Gallium driver an evaluator renders on, where it asks for one.
enum class GalliumDriver {
  None,      // the reference, an EGL device, or whatever renderer an implementation's library gives
  Llvmpipe,
  Softpipe,
};

/// The GL client API an evaluator draws through.
enum class ClientApi { None, DesktopGl, Gles1, Gles2 };

/// What an evaluator declares about itself beyond its kind. The judge's known deviations,
/// timing, stability and the report read these; nobody above src/gl/ reads them from the
/// id (.ci/check-layers.py refuses a driver or family name searched for in a string there).
struct EvaluatorTraits {
  EvaluatorKind kind = EvaluatorKind::Reference;
  GalliumDriver driver = GalliumDriver::None;
  ClientApi api = ClientApi::None;
  /// GLES 1.1's fixed-point entry points and GL_FIXED arrays (glLightxv, glNormalPointer
  /// with GL_FIXED, ...): the ff-gles1-fixed family.
  bool fixed_point = false;
  /// Whether Mesa's software drivers render it (so Mesa's known deviations can apply).
  bool onMesaDriver() const { return driver != GalliumDriver::None; }
};

/// "llvmpipe", "softpipe", "" for None.
std::string galliumDriverName(GalliumDriver d);

/// What every render reports besides its pixels, in samples and mesh mode alike.
struct RenderStats {
  std::string renderer;      // GL_RENDERER (or "reference double" ...)
  std::string version;       // GL_VERSION / shading language version, if any
  double setup_ms = 0;       // context creation, state, shader compile
  double render_ms = 0;      // draw + finish, all passes
  double readback_ms = 0;    // glReadPixels, all passes
  // Timing mode (Backend::setTiming; empty / 0 otherwise):
  std::vector<double> frame_draw_ms;      // per repeated frame: every pass's state, clear, draw, finish
  std::vector<double> frame_readback_ms;  // per repeated frame: every pass's readback
  double context_ms = 0;     // context creation (part of setup_ms)
  double compile_ms = 0;     // shader compile and link (part of setup_ms; GLSL)
  int programs_compiled = 0; // programs compiled (GLSL: passes share one per state key)
};

/// Samples mode (Backend::render).
struct RenderOutput : RenderStats {
  /// passes[p] holds 4 floats (RGBA) per sample, in SampleSet order.
  std::vector<std::vector<float>> passes;
};

/// Mesh mode (see Backend::renderMesh): whole images of the scene's real triangles.
struct MeshRenderOutput : RenderStats {
  /// passes[p] holds 4 floats (RGBA) per pixel, width*height pixels, GL row order
  /// (row 0 = bottom), in the order of the passes given.
  std::vector<std::vector<float>> passes;
  /// width*height: 1 where the GL drew a fragment (depth readback: the depth buffer
  /// was cleared to 1 and GL_LESS passes only fragments in front of it), else 0.
  std::vector<uint8_t> coverage;
  int width = 0, height = 0;
  /// How the evaluator lights: false = per vertex, colours interpolated (Gouraud:
  /// fixed function, glsl-vertex); true = per fragment with interpolated position,
  /// normal and colour (glsl-fragment). Mesh mode judges it against the reference of
  /// the same kind.
  bool per_fragment = false;
};

class Backend {
 public:
  virtual ~Backend() = default;
  /// Stable id used on the command line and in reports, e.g. "ff-osmesa-llvmpipe".
  virtual std::string id() const = 0;
  /// Short human description.
  virtual std::string description() const = 0;
  /// What the evaluator is.
  virtual EvaluatorKind kind() const = 0;
  /// Its traits (driver, client API, fixed-point inputs); by default its kind alone.
  virtual EvaluatorTraits traits() const { return EvaluatorTraits{kind()}; }
  /// The group `glparity timing` reports the evaluator in: kindName(kind()), or a finer
  /// one ("glsl-uber" for the uber-shader variants).
  virtual std::string timingGroup() const { return kindName(kind()); }
  /// An evaluator that renders in a child process kills a render that runs longer than
  /// this; the others ignore it.
  virtual void setTimeout(double seconds) { (void)seconds; }
  /// Checks, before any case runs, that what the user gave can work at all (a user's
  /// shader compiles). Throws InputError naming what is wrong; the others do nothing.
  virtual void checkUsable(double timeout_s) { (void)timeout_s; }
  /// The command that replays the scene file `scene_file` on this evaluator alone.
  virtual std::string replayCommand(const std::string& scene_file) const;
  /// Bits per colour channel of what the evaluator reads back: 0 for a float read-back
  /// (the default), 8 for an RGBA8 buffer read as GL_UNSIGNED_BYTE. The judge rounds the
  /// reference as such a buffer would (judge/tolerance_profile.hpp).
  virtual int colorBits() const { return 0; }
  /// Whether the evaluator converts the scene's values on their way to GL (the GLES 1.1
  /// fixed-point entry points take 16.16 values; docs/gles1.md). The judge then has the
  /// reference light what GL receives: convertInputs() of the scene and the samples, which
  /// the evaluator also renders (converting them again changes nothing). Default: false, GL
  /// receives the scene's floats.
  virtual bool convertsInputs() const { return false; }
  /// Rewrites `scene` and `samples` into the values GL receives from this evaluator.
  virtual void convertInputs(Scene& scene, SampleSet& samples) const { (void)scene, (void)samples; }
  /// Why this backend cannot evaluate `scene` at all (e.g. the Phong model has no
  /// fixed-function counterpart), or nullopt. Reported as status "n/a".
  virtual std::optional<std::string> notApplicable(const Scene&) const { return std::nullopt; }
  /// Why this backend cannot run on this machine (library left out at configure
  /// time, no context), or nullopt. Cheap to call; may create a context once.
  virtual std::optional<std::string> unavailableReason() { return std::nullopt; }
  /// Renders every pass. Throws BackendUnavailable or BackendError.
  virtual RenderOutput render(const Scene& scene, const SampleSet& samples,
                              const std::vector<Pass>& passes) = 0;
  /// Mesh mode: draws the scene's real triangles (same projection and modelview,
  /// depth test GL_LESS, no culling, smooth shading) once per pass into a float
  /// target of scene.width x scene.height and reads back every pixel and the
  /// coverage. Throws BackendUnavailable (this default: the evaluator has no mesh
  /// mode; no context) or BackendError.
  virtual MeshRenderOutput renderMesh(const Scene& scene, const std::vector<Pass>& passes) {
    (void)scene;
    (void)passes;
    throw BackendUnavailable(id(), "mesh mode not supported");
  }
  /// Timing mode (`glparity timing`): render() and renderMesh() then draw every pass
  /// again `warmup` + `repeats` times in the same context (GL: in the same isolated
  /// child) and report the last `repeats` frames in frame_draw_ms / frame_readback_ms.
  /// The passes' results still come from the first frame. repeats 0 (the default) = off.
  void setTiming(int warmup, int repeats) {
    timing_warmup_ = warmup < 0 ? 0 : warmup;
    timing_repeats_ = repeats < 0 ? 0 : repeats;
  }

 protected:
  int timing_warmup_ = 0, timing_repeats_ = 0;
};

/// All backends compiled into this build, in report order.
std::vector<std::unique_ptr<Backend>> makeAllBackends();

}  // namespace glp
