// What both GL evaluators' one render path shares, in samples and mesh mode alike:
// the target each pass is drawn into and read back from, and the repeated frames of
// timing mode. The evaluator keeps what differs: its state calls or its programs.
#pragma once
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>
#include "core/backend.hpp"
#include "gl/common_isolate.hpp"
#include "gl/common_mesh.hpp"
#include "gl/gl_api.hpp"
#include "reference/samples.hpp"

namespace glp::gl {

/// A render's target. Samples mode (`samples` given): the context's own framebuffer,
/// depth test off; each pass is read back whole and the samples' pixels picked out.
/// Mesh mode (`samples` null): a MeshFramebuffer, depth test GL_LESS; each pass's
/// whole image, and the coverage. The constructor makes the framebuffer and the depth
/// state; read() reads back (the caller checks glGetError after it).
class PassTarget {
 public:
  /// `color_bits` 8: samples mode reads the context's 8-bit buffer back as
  /// GL_UNSIGNED_BYTE, each byte k handed on as the float k/255 (0: GL_FLOAT).
  PassTarget(const Api& g, const Scene& scene, const SampleSet* samples, const std::string& backend,
             int color_bits = 0);
  bool mesh() const { return samples_ == nullptr; }
  /// Floats of one pass in ChildOutput::data: 4 per sample, or 4 per pixel.
  size_t floatsPerPass() const;
  /// Floats a render of `pass_count` passes returns (mesh mode: then the coverage).
  static size_t floatCount(const Scene& scene, const SampleSet* samples, size_t pass_count);
  GLbitfield clearBits() const;
  /// "glDrawElements" (mesh) or "glDrawArrays", for error messages.
  std::string drawCall() const;
  /// "pass 2 (light 0 diffuse)" or "mesh pass 2 (...)", for error messages.
  std::string passLabel(size_t k, const Pass& pass) const;
  /// Reads the pass just drawn into `out` (floatsPerPass() floats); in mesh mode with
  /// `coverage` also the coverage (width*height floats).
  void read(float* out, float* coverage = nullptr);

 private:
  const Api& g_;
  const Scene& scene_;
  const SampleSet* samples_;
  std::optional<MeshFramebuffer> fb_;
  std::vector<float> rgba_;  // samples mode: the whole readback
  std::vector<unsigned char> bytes_;  // the same as bytes, for an 8-bit read-back
  int color_bits_ = 0;
};

/// Timing mode (Backend::setTiming): every pass again `warmup` + `repeats` times in the
/// same context, `draw(k)` (state, clear, draw, finish) and `read(k)` timed apart and
/// `check(r)` after each frame; the last `repeats` frames go to out.frame_draw_ms and
/// out.frame_readback_ms. Nothing when `repeats` is 0.
void timeFrames(ChildOutput& out, int warmup, int repeats, size_t pass_count,
                const std::function<void(size_t)>& draw, const std::function<void(size_t)>& read,
                const std::function<void(int)>& check);

}  // namespace glp::gl
